#include "taws/report/PlanReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "taws/collision/GridCollisionChecker.h"
#include "taws/plugins/PluginHost.h"
#include "taws/report/MapDrawing.h"

namespace taws {

namespace {

constexpr const char* kActivityShapeColour = "#1f6fc0";
constexpr const char* kPreferenceShapeColour = "#c0501f";
constexpr double kShapeFillOpacity = 0.2;
constexpr double kShapeLinePx = 2.0;
constexpr double kShapePointPx = 3.5;
constexpr double kShapeLabelPx = 10.0;
constexpr int kDiscSides = 48;

// 0xRRGGBBAA as an SVG colour and opacity; 0 = the family's colour.
std::pair<std::string, double> shape_colour(std::uint32_t rgba, bool activity) {
  if (rgba == 0) return {activity ? kActivityShapeColour : kPreferenceShapeColour, 1.0};
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%06x", unsigned(rgba >> 8));
  return {buf, double(rgba & 0xffu) / 255.0};
}

// The shapes plugin instances handed over (plugin.h, taws_shapes): outlines
// and labels of what their functions are about.
void draw_plugin_shapes(Svg& svg, const ScoringPlugin& plugin, bool activity) {
  for (const PluginShape& shape : plugin.shapes()) {
    const auto [colour, opacity] = shape_colour(shape.rgba, activity);
    const std::vector<double>& p = shape.points;
    switch (shape.kind) {
      case TAWS_SHAPE_POINT:
        svg.circle(p[0], p[1], kShapePointPx, colour, "white", 1.0, opacity);
        break;
      case TAWS_SHAPE_SEGMENT:
        svg.line(p[0], p[1], p[2], p[3], colour, kShapeLinePx, opacity);
        break;
      case TAWS_SHAPE_POLYGON:
      case TAWS_SHAPE_DISC: {
        std::vector<std::pair<double, double>> outline;
        if (shape.kind == TAWS_SHAPE_POLYGON) {
          for (std::size_t k = 0; k + 1 < p.size(); k += 2) outline.emplace_back(p[k], p[k + 1]);
        } else {
          for (int k = 0; k < kDiscSides; ++k) {
            const double a = 2.0 * std::numbers::pi * k / kDiscSides;
            outline.emplace_back(p[0] + shape.radius * std::cos(a), p[1] + shape.radius * std::sin(a));
          }
        }
        svg.polygon(outline, colour, kShapeFillOpacity * opacity);
        outline.push_back(outline.front());
        svg.polyline(outline, colour, kShapeLinePx / 2, opacity);
        break;
      }
      case TAWS_SHAPE_LABEL:
        svg.text(p[0], p[1], shape.text, kShapeLabelPx, colour);
        break;
    }
  }
}

std::string wp(std::size_t i) {
  return "wp" + std::to_string(i);
}

std::string fixed3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// The PDDL action and arguments of an activity step (ROSPlan style).
std::string action_text(const Workspace& ws, std::size_t relevant_index, std::size_t waypoint) {
  const std::size_t a = ws.task().relevant[relevant_index];
  const ScoredActivity& act = ws.scores().activities()[a];
  const PluginSpec& use = ws.options().activities[act.plugin];
  std::string group;
  for (const auto& g : ws.task().groups)
    if (std::find(g.activities.begin(), g.activities.end(), a) != g.activities.end()) group = " " + g.name;
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "(" + a temporary.
  std::string text = "(";
  text += use.action();
  text += " " + ws.options().robot.name + " " + wp(waypoint) + " " + act.info.id + group + ")";
  return text;
}

double coord(const Workspace& ws, NodeId n, std::size_t d) {
  return d < ws.roadmap().dimension() ? ws.roadmap().coord(n, d) : 0.0;
}

// Waypoints of a solution: roadmap nodes, or configurations of their own (refined plans, baselines).
std::size_t waypoint_count(const Workspace& ws, const Solution& s) {
  return s.configs.empty() ? s.nodes.size() : s.configs.size() / ws.roadmap().dimension();
}

double waypoint_coord(const Workspace& ws, const Solution& s, std::size_t w, std::size_t d) {
  const std::size_t dim = ws.roadmap().dimension();
  if (s.configs.empty()) return coord(ws, s.nodes[w], d);
  return d < dim ? s.configs[w * dim + d] : 0.0;
}

// The configurations along the `g`-th goto step (configuration-major).
std::vector<double> go_route(const Workspace& ws, const Solution& s, std::size_t g, const PlanStep& step) {
  if (!s.routes.empty()) return s.routes[g];
  const std::size_t dim = ws.roadmap().dimension();
  if (!s.configs.empty()) {  // legs of another roadmap (baselines): their ends
    std::vector<double> out(s.configs.begin() + std::ptrdiff_t(step.from * dim),
                            s.configs.begin() + std::ptrdiff_t((step.from + 1) * dim));
    out.insert(out.end(), s.configs.begin() + std::ptrdiff_t(step.to * dim),
               s.configs.begin() + std::ptrdiff_t((step.to + 1) * dim));
    return out;
  }
  std::vector<double> out;
  for (NodeId n : ws.costs().path(s.nodes[step.from], s.nodes[step.to])) {
    const auto c = ws.roadmap().config(n);
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

}  // namespace

double plan_distance(const Workspace& ws, const Solution& s) {
  double total = 0.0;
  const std::size_t dim = ws.roadmap().dimension();
  std::size_t g = 0;
  for (const PlanStep& step : s.plan.steps) {
    if (step.kind != PlanStep::Kind::go) continue;
    if (s.routes.empty() && !s.configs.empty()) {
      total += step.duration * ws.options().robot.speed;  // legs of another roadmap (baselines)
    } else if (s.routes.empty()) {
      total += ws.costs().cost(s.nodes[step.from], s.nodes[step.to]);
    } else {
      const std::vector<double>& r = s.routes[g];
      for (std::size_t i = dim; i < r.size(); i += dim)
        total += ws.checker().distance(r.data() + i - dim, r.data() + i);
    }
    ++g;
  }
  return total;
}

nlohmann::json plan_steps_json(const Workspace& ws, const Solution& s) {
  nlohmann::json steps = nlohmann::json::array();
  const std::size_t dim = ws.roadmap().dimension();
  std::size_t g = 0;
  for (const PlanStep& step : s.plan.steps) {
    nlohmann::json j = {{"start", step.start}, {"duration", step.duration}};
    if (step.kind == PlanStep::Kind::go) {
      nlohmann::json route = nlohmann::json::array();
      const std::vector<double> points = go_route(ws, s, g++, step);
      for (std::size_t i = 0; i < points.size(); i += dim) {
        nlohmann::json p = nlohmann::json::array();
        for (std::size_t d = 0; d < dim; ++d) p.push_back(points[i + d]);
        route.push_back(std::move(p));
      }
      j["action"] = "goto";
      j["from"] = wp(step.from);
      j["to"] = wp(step.to);
      j["route"] = std::move(route);
    } else {
      const std::size_t a = ws.task().relevant[step.activity];
      j["action"] = "do";
      j["waypoint"] = wp(step.to);
      j["activity"] = ws.scores().activities()[a].info.name;
      j["activity_id"] = ws.scores().activities()[a].info.id;
      j["x"] = waypoint_coord(ws, s, step.to, 0);
      j["y"] = waypoint_coord(ws, s, step.to, 1);
    }
    steps.push_back(std::move(j));
  }
  return steps;
}

nlohmann::json run_json(const Workspace& ws, const AnytimeResult& r, const std::string& mode) {
  nlohmann::json out;
  out["status"] = to_string(r.status);
  out["mode"] = mode;
  if (!r.message.empty()) out["message"] = r.message;
  const Solution* best = r.best_solution();
  out["duration"] = best ? nlohmann::json(best->plan.duration) : nlohmann::json(nullptr);
  out["distance"] = best ? nlohmann::json(plan_distance(ws, *best)) : nlohmann::json(nullptr);
  out["penalty"] = best ? nlohmann::json(best->plan.penalty) : nlohmann::json(nullptr);
  out["first_solution_seconds"] =
      r.solutions.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.solutions.front().seconds);
  out["best_solution_seconds"] = best ? nlohmann::json(best->seconds) : nlohmann::json(nullptr);
  out["planner_calls"] = r.calls.size();
  double waypoints = 0.0;
  for (const auto& c : r.calls) waypoints += double(c.waypoints);
  out["mean_waypoints_per_call"] = r.calls.empty() ? 0.0 : waypoints / double(r.calls.size());
  out["proven_optimal"] = r.proven_optimal;
  out["refined"] = r.refined;
  out["stop_reason"] = to_string(r.stop_reason);
  nlohmann::json sols = nlohmann::json::array();
  for (const Solution& s : r.solutions) {
    sols.push_back({{"seconds", s.seconds},
                    {"duration", s.plan.duration},
                    {"penalty", s.plan.penalty},
                    {"waypoints", waypoint_count(ws, s)}});
  }
  out["solutions"] = std::move(sols);
  // The workspace's build phases, the run's sampling and planning.
  PhaseTimes p = ws.phases();
  p.sampling = r.phases.sampling;
  p.planning = r.phases.planning;
  out["phases"] = {{"roadmap", p.roadmap},
                   {"apsp", p.apsp},
                   {"scoring", p.scoring},
                   {"sampling", p.sampling},
                   {"planning", p.planning}};
  out["roadmap"] = {{"nodes", ws.roadmap().size()},
                    {"edges", ws.roadmap().edge_count()},
                    {"strategy", ws.roadmap().provenance.strategy},
                    {"from_cache", ws.roadmap_from_cache()},
                    {"densified_nodes", ws.densified_nodes()},
                    {"apsp_method", to_string(ws.costs().method())}};
  out["plan"] = best ? plan_steps_json(ws, *best) : nlohmann::json::array();
  return out;
}

std::string plan_popf_text(const Workspace& ws, const Solution& s) {
  std::string out = "; taws plan: duration " + fixed3(s.plan.duration) + " s, penalty " + fixed3(s.plan.penalty) + "\n";
  for (const PlanStep& step : s.plan.steps) {
    std::string action = step.kind == PlanStep::Kind::go ? "(goto_waypoint " + ws.options().robot.name + " " +
                                                               wp(step.from) + " " + wp(step.to) + ")"
                                                         : action_text(ws, step.activity, step.to);
    out += fixed3(step.start) + ": " + action + "  [" + fixed3(step.duration) + "]\n";
  }
  return out;
}

std::string plan_svg(const Workspace& ws, const AnytimeResult& r) {
  const Roadmap& rm = ws.roadmap();
  double lo[2] = {0, 0}, hi[2] = {1, 1};
  if (ws.map()) {
    ws.map()->grid.world_bounds(lo, hi);
  } else {
    for (int d = 0; d < 2 && d < int(rm.dimension()); ++d) {
      lo[d] = ws.checker().bounds().lower[std::size_t(d)];
      hi[d] = ws.checker().bounds().upper[std::size_t(d)];
    }
  }
  const double longest = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  Svg svg(lo[0], lo[1], hi[0], hi[1], 1200.0 / std::max(longest, 1e-9));
  if (ws.map()) {
    const auto* grid = dynamic_cast<const GridCollisionChecker*>(&ws.checker());
    draw_map(svg, ws.map()->grid, grid ? &grid->inflated_mask() : nullptr);
  }
  const auto x = [&](NodeId n) { return coord(ws, n, 0); };
  const auto y = [&](NodeId n) { return coord(ws, n, 1); };
  svg.begin_group("roadmap");
  for (const Edge& e : rm.edges()) svg.line(x(e.a), y(e.a), x(e.b), y(e.b), "#8090b0", 0.5, 0.35);
  svg.end_group();
  // Score heat map: white (low) to red (high); forbidden nodes as small crosses.
  const auto& cs = ws.space().combined_score();
  const double top = cs.empty() ? 1.0 : std::max(1e-12, *std::max_element(cs.begin(), cs.end()));
  svg.begin_group("scores");
  for (NodeId i = 0; i < rm.size(); ++i) {
    if (!ws.scores().may_dwell(i)) {
      svg.line(x(i) - 0.06, y(i) - 0.06, x(i) + 0.06, y(i) + 0.06, "#202020", 1.0);
      svg.line(x(i) - 0.06, y(i) + 0.06, x(i) + 0.06, y(i) - 0.06, "#202020", 1.0);
      continue;
    }
    const double t = cs[i] / top;
    if (t <= 0.0) {
      svg.circle(x(i), y(i), 1.5, "#b0b0b0");
      continue;
    }
    const int g = static_cast<int>(std::lround(230 * (1.0 - t)));
    char fill[16];
    std::snprintf(fill, sizeof fill, "#ff%02x%02x", g, g);
    svg.circle(x(i), y(i), 3.5, fill, "#a04040", 0.5);
  }
  svg.end_group();
  // What the plugins handed over to draw (only when some did).
  const auto activities = ws.plugins().activity_views();
  const auto preferences = ws.plugins().preference_views();
  const bool any_shapes =
      std::any_of(activities.begin(), activities.end(), [](const auto* p) { return !p->shapes().empty(); }) ||
      std::any_of(preferences.begin(), preferences.end(), [](const auto* p) { return !p->shapes().empty(); });
  if (any_shapes) {
    svg.begin_group("plugin-shapes");
    for (const PreferencePlugin* p : preferences) draw_plugin_shapes(svg, *p, false);
    for (const ActivityPlugin* a : activities) draw_plugin_shapes(svg, *a, true);
    svg.end_group();
  }
  // Activity anchors (e.g. the objects to inspect).
  svg.begin_group("activities");
  for (std::size_t a : ws.task().relevant) {
    const auto& act = ws.scores().activities()[a];
    if (act.info.anchor.size() >= 2) {
      svg.circle(act.info.anchor[0], act.info.anchor[1], 4.0, "#20a040", "white", 1.0);
      svg.text(act.info.anchor[0] + 0.08, act.info.anchor[1] + 0.08, act.info.id, 10.0, "#106020");
    }
  }
  svg.end_group();
  if (const Solution* best = r.best_solution()) {
    svg.begin_group("waypoints");
    const std::size_t count = waypoint_count(ws, *best);
    // Lines to what each waypoint enables (sampled nodes) or does (a refined plan's stops).
    std::vector<std::vector<std::size_t>> shows(count);
    if (best->configs.empty()) {
      for (std::size_t w = 0; w < count; ++w)
        for (std::uint32_t rel : ws.space().enabled_at(best->nodes[w])) shows[w].push_back(rel);
    } else {
      for (const PlanStep& step : best->plan.steps)
        if (step.kind == PlanStep::Kind::act) shows[step.to].push_back(step.activity);
    }
    for (std::size_t w = 0; w < count; ++w) {
      const double px = waypoint_coord(ws, *best, w, 0), py = waypoint_coord(ws, *best, w, 1);
      for (std::size_t rel : shows[w]) {
        const auto& anchor = ws.scores().activities()[ws.task().relevant[rel]].info.anchor;
        if (anchor.size() >= 2) svg.line(px, py, anchor[0], anchor[1], "#30a050", 0.8, 0.6);
      }
      const double h = 0.09;
      svg.polygon({{px - h, py - h}, {px + h, py - h}, {px + h, py + h}, {px - h, py + h}}, "#d02020");
      svg.text(px + 0.1, py - 0.1, wp(w), 9.0, "#801010");
    }
    svg.end_group();
    svg.begin_group("route");
    std::vector<std::pair<double, double>> pts;
    const std::size_t dim = rm.dimension();
    std::size_t g = 0;
    for (const PlanStep& step : best->plan.steps) {
      if (step.kind != PlanStep::Kind::go) continue;
      const std::vector<double> route = go_route(ws, *best, g++, step);
      for (std::size_t i = 0; i < route.size(); i += dim) pts.emplace_back(route[i], dim > 1 ? route[i + 1] : 0.0);
    }
    if (pts.size() >= 2) svg.polyline(pts, "#1040e0", 3.0, 0.85);
    svg.end_group();
    char caption[160];
    std::snprintf(caption, sizeof caption, "duration %.2f s  penalty %.3f  waypoints %zu", best->plan.duration,
                  best->plan.penalty, waypoint_count(ws, *best));
    svg.text(lo[0] + 0.4, hi[1] - 0.4, caption, 16.0, "#101010");
  }
  svg.circle(x(rm.start()), y(rm.start()), 6.0, "#20a040", "white", 1.5);
  return svg.str();
}

}  // namespace taws
