#include "taws/pddl/PddlExport.h"

#include <cmath>
#include <limits>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlModel.h"
#include "taws/pddl/PddlProblem.h"

namespace taws {

namespace {

constexpr const char* kFormat = "taws-task-model";
constexpr int kVersion = 1;
// A node at a fixed waypoint's position (metres) is that waypoint.
constexpr double kSameWaypoint = 1e-9;

template <typename T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) fail(where, key, "missing");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    fail(where, key, std::string("unexpected value: ") + e.what());
  }
}

}  // namespace

WaypointFile model_waypoints(const Roadmap& r, const std::vector<std::uint32_t>& nodes,
                             const std::vector<RosWaypoint>& given) {
  WaypointFile f;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    RosWaypoint w;
    w.name = "wp" + std::to_string(i);
    for (std::size_t d = 0; d < r.dimension(); ++d) w.pose.push_back(r.coord(nodes[i], d));
    if (w.pose.size() == 2) {
      double theta = 0.0;  // heading free: ROSPlan writes 0
      for (const RosWaypoint& g : given)
        if (g.pose.size() >= 3 && std::hypot(g.pose[0] - w.pose[0], g.pose[1] - w.pose[1]) < kSameWaypoint)
          theta = g.pose[2];
      w.pose.push_back(theta);
    }
    while (w.pose.size() < 2) w.pose.push_back(0.0);
    f.waypoints.push_back(std::move(w));
  }
  return f;
}

nlohmann::json task_model_json(const TaskModel& m) {
  using nlohmann::json;
  const std::size_t k = m.waypoint_count();
  json travel = json::array();
  for (std::size_t i = 0; i < k; ++i) {
    json row = json::array();
    for (std::size_t j = 0; j < k; ++j) {
      const float t = m.travel_time(WaypointId(i), WaypointId(j));
      row.push_back(std::isfinite(t) ? json(double(t)) : json(nullptr));  // null: unreachable
    }
    travel.push_back(std::move(row));
  }
  json acts = json::array();
  for (const auto& a : m.activities) acts.push_back({{"id", a.id}, {"name", a.name}, {"duration", a.duration}});
  json goal = json::array();
  for (const auto& g : m.goal)
    goal.push_back({{"name", g.name}, {"activities", g.activities}, {"at_least", g.at_least}});
  json prec = json::array();
  for (const auto& p : m.precedence) prec.push_back({p.before, p.after});
  return {{"travel", travel},
          {"activities", acts},
          {"enabled", m.enabled},
          {"may_dwell", m.may_dwell},
          {"penalty_rate", m.penalty_rate},
          {"goal", goal},
          {"precedence", prec},
          {"objective", m.objective == Objective::duration ? "duration" : "penalty_then_duration"}};
}

TaskModel task_model_from_json(const nlohmann::json& j, const std::string& where) {
  TaskModel m;
  const auto travel = field<nlohmann::json>(j, "travel", where);
  if (!travel.is_array()) fail(where, "travel", "expected rows of travel times");
  const std::size_t k = travel.size();
  m.travel.resize(k * k);
  for (std::size_t i = 0; i < k; ++i) {
    if (!travel[i].is_array() || travel[i].size() != k)
      fail(where, "travel", "expected " + std::to_string(k) + " x " + std::to_string(k) + " entries");
    for (std::size_t c = 0; c < k; ++c) {
      const auto& v = travel[i][c];
      if (v.is_null())
        m.travel[i * k + c] = std::numeric_limits<float>::infinity();
      else if (v.is_number())
        m.travel[i * k + c] = static_cast<float>(v.get<double>());
      else
        fail(where, "travel", "expected numbers or null");
    }
  }
  for (const auto& a : field<nlohmann::json>(j, "activities", where))
    m.activities.push_back({field<std::string>(a, "id", where), field<std::string>(a, "name", where),
                            field<double>(a, "duration", where)});
  m.enabled = field<std::vector<std::vector<ActivityId>>>(j, "enabled", where);
  m.may_dwell = field<std::vector<std::uint8_t>>(j, "may_dwell", where);
  m.penalty_rate = field<std::vector<double>>(j, "penalty_rate", where);
  for (const auto& g : field<nlohmann::json>(j, "goal", where))
    m.goal.push_back({field<std::string>(g, "name", where), field<std::vector<ActivityId>>(g, "activities", where),
                      field<std::uint32_t>(g, "at_least", where)});
  for (const auto& p : field<nlohmann::json>(j, "precedence", where)) {
    if (!p.is_array() || p.size() != 2) fail(where, "precedence", "expected [before, after] pairs");
    m.precedence.push_back({p[0].get<ActivityId>(), p[1].get<ActivityId>()});
  }
  const std::string objective = field<std::string>(j, "objective", where);
  if (objective == "duration")
    m.objective = Objective::duration;
  else if (objective == "penalty_then_duration")
    m.objective = Objective::penalty_then_duration;
  else
    fail(where, "objective", "expected duration or penalty_then_duration, got '" + objective + "'");
  try {
    validate_model(m);
  } catch (const Error& e) {
    fail(where, "model", e.what());
  }
  return m;
}

std::vector<std::string> task_export_file_names() {
  std::vector<std::string> names;
  for (PddlFlavour f : {PddlFlavour::temporal, PddlFlavour::classical, PddlFlavour::numeric}) {
    std::string suffix;
    if (f != PddlFlavour::temporal) suffix.append("_").append(to_string(f));
    names.push_back("domain" + suffix + ".pddl");
    names.push_back("problem" + suffix + ".pddl");
  }
  names.push_back("waypoints.yaml");
  names.push_back(kModelFile);
  return names;
}

std::vector<std::pair<std::string, std::uintmax_t>> write_task_export(const std::filesystem::path& dir,
                                                                      const TaskExport& task) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) fail(dir.string(), "", "cannot create the output directory");
  const PddlNames names = make_pddl_names(task.model, task.vocabulary);
  std::vector<std::pair<std::string, std::uintmax_t>> written;
  const auto put = [&](const std::string& name, const std::string& text) {
    write_file_atomic(dir / name, text);
    written.emplace_back(name, text.size());
  };
  for (PddlFlavour f : {PddlFlavour::temporal, PddlFlavour::classical, PddlFlavour::numeric}) {
    const PddlText text = write_pddl(task.model, names, f);
    std::string suffix;
    if (f != PddlFlavour::temporal) suffix.append("_").append(to_string(f));
    put("domain" + suffix + ".pddl", text.domain);
    put("problem" + suffix + ".pddl", text.problem);
  }
  put("waypoints.yaml", write_waypoint_file(task.waypoints));
  const nlohmann::json j = {{"format", kFormat},
                            {"version", kVersion},
                            {"robot", task.vocabulary.robot},
                            {"actions", task.vocabulary.actions},
                            {"domain_name", task.vocabulary.domain_name},
                            {"problem_name", task.vocabulary.problem_name},
                            {"classical_cost_scale", kClassicalCostScale},
                            {"model", task_model_json(task.model)},
                            {"meta", task.meta}};
  put(kModelFile, j.dump(1) + "\n");
  return written;
}

LoadedTask load_task_export(const std::filesystem::path& dir, const std::filesystem::path& domain,
                            const std::filesystem::path& problem) {
  LoadedTask out;
  const std::filesystem::path model_file = dir / kModelFile;
  if (domain.empty() && problem.empty() && std::filesystem::exists(model_file)) {
    const std::string where = model_file.string();
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_file(model_file));
    } catch (const nlohmann::json::parse_error& e) {
      fail(where, "", std::string("invalid JSON: ") + e.what());
    }
    if (!j.is_object() || j.value("format", "") != kFormat)
      fail(where, "format", std::string("expected \"") + kFormat + "\"");
    if (j.value("version", 0) != kVersion) fail(where, "version", "expected " + std::to_string(kVersion));
    PddlVocabulary v;
    v.robot = field<std::string>(j, "robot", where);
    v.actions = field<std::vector<std::string>>(j, "actions", where);
    v.domain_name = field<std::string>(j, "domain_name", where);
    v.problem_name = field<std::string>(j, "problem_name", where);
    out.model = task_model_from_json(field<nlohmann::json>(j, "model", where), where);
    out.names = make_pddl_names(out.model, v);
    out.source = where;
    return out;
  }
  const std::filesystem::path d = domain.empty() ? dir / "domain.pddl" : domain;
  const std::filesystem::path p = problem.empty() ? dir / "problem.pddl" : problem;
  PddlTask t = model_from_pddl(load_pddl_domain(d.string()), load_pddl_problem(p.string()), p.string());
  out.model = std::move(t.model);
  out.names = std::move(t.names);
  out.source = d.string() + " + " + p.string();
  return out;
}

}  // namespace taws
