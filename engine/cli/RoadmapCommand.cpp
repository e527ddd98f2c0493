// taws roadmap: build (or load) a dense roadmap on a ROS map, compute its
// all-pairs travel costs, print a JSON summary and write the requested files.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "cli/Commands.h"
#include "cli/Signals.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Device.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/MemoryBudget.h"
#include "taws/kernels/MinPlus.h"
#include "taws/map/MapIO.h"
#include "taws/paths/TravelCosts.h"
#include "taws/report/MapDrawing.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/RoadmapIO.h"

namespace taws::cli {

namespace {

struct RoadmapOptions {
  std::string map, strategy = "expansion", start, out, load, graphml, json, svg;
  std::string sampler = "uniform", connect = "knn", apsp = "auto", device = "auto";
  std::size_t nodes = 1000, k = 10, threads = 0;
  std::uint64_t seed = 1, attempts = 200000;
  double robot_radius = 0.0, connect_radius = 2.0, min_separation = 0.8, casting_distance = 1.6;
  double memory_budget_mib = 4096;
  bool unknown_free = false;
};

// --start, or the free cell nearest the map centre.
std::vector<double> roadmap_start(const RoadmapOptions& o, const RosMap& map, const GridCollisionChecker& checker) {
  std::vector<double> start;
  if (!o.start.empty()) {
    start = parse_point(o.start, "--start");
    if (start.size() != 2) throw Error("--start: expected X,Y");
  } else {
    double lo[2], hi[2], x, y;
    map.grid.world_bounds(lo, hi);
    if (!checker.nearest_free_point(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), x, y)) {
      throw Error(map.yaml_path.string() + ": no free cell in the map (after inflating by the robot radius)");
    }
    start = {x, y};
    log_info("start not given; using the free cell nearest the map centre (" + format_double(x) + ", " +
             format_double(y) + ")");
  }
  return start;
}

// The roadmap --load names, or one built by --strategy.
Roadmap make_roadmap(const RoadmapOptions& o, const CLI::App& sub, const GridCollisionChecker& checker,
                     const std::vector<double>& start, const StopToken& stop) {
  Roadmap roadmap;
  if (!o.load.empty()) {
    roadmap = load_roadmap(o.load);
    if (roadmap.dimension() != 2)
      throw Error(o.load + ": roadmap is " + std::to_string(roadmap.dimension()) + "-D, the map is 2-D");
    if (roadmap.provenance.source != checker.source_key()) {
      log_warning(o.load + ": roadmap was built on another map or robot radius than " + o.map);
    }
  } else if (o.strategy == "expansion") {
    ExpansionParams p;
    p.nodes = o.nodes;
    p.casting_distance = o.casting_distance;
    p.min_separation = o.min_separation;
    p.connect_radius = o.connect_radius;
    p.attempts = o.attempts;
    p.seed = o.seed;
    roadmap = build_expansion_roadmap(checker, start, p, stop);
  } else if (o.strategy == "batch") {
    BatchParams p;
    p.nodes = o.nodes;
    p.seed = o.seed;
    p.k = o.k;
    p.radius = o.connect_radius;
    const auto sampler = parse_sample_sequence(o.sampler);
    if (!sampler) throw Error("--sampler: expected uniform or halton, got '" + o.sampler + "'");
    p.sampler = *sampler;
    const auto connect = parse_connect_rule(o.connect);
    if (!connect) throw Error("--connect: expected knn or radius, got '" + o.connect + "'");
    p.connect = *connect;
    if (sub.count("--connect-radius") && !sub.count("--connect")) p.connect = ConnectRule::radius;
    roadmap = build_batch_roadmap(checker, start, p, stop);
  } else {
    throw Error("--strategy: expected expansion or batch, got '" + o.strategy + "'");
  }
  if (o.load.empty()) roadmap.provenance.source = checker.source_key();
  return roadmap;
}

// The files asked for: only written once everything is computed.
void write_roadmap_outputs(const RoadmapOptions& o, const Roadmap& roadmap, const RosMap& map,
                           const GridCollisionChecker& checker) {
  if (!o.out.empty()) save_roadmap(roadmap, o.out);
  if (!o.graphml.empty()) write_graphml(roadmap, o.graphml);
  if (!o.json.empty()) write_roadmap_json(roadmap, o.json);
  if (!o.svg.empty()) {
    Svg svg = make_map_canvas(map.grid);
    draw_map(svg, map.grid, &checker.inflated_mask());
    draw_roadmap(svg, roadmap);
    write_file_atomic(o.svg, svg.str());
  }
}

nlohmann::json roadmap_summary(const RoadmapOptions& o, const Roadmap& roadmap, const TravelCosts& costs,
                               const GridCollisionChecker& checker, DeviceKind device) {
  const bool loaded = !o.load.empty();
  return {
      {"map", o.map},
      {"strategy", loaded ? std::string("loaded") : roadmap.provenance.strategy},
      {"parameters", roadmap.provenance.parameters},
      {"nodes", roadmap.size()},
      {"edges", roadmap.edge_count()},
      {"connected", roadmap.connected()},
      {"start", {roadmap.coord(roadmap.start(), 0), roadmap.coord(roadmap.start(), 1)}},
      {"stop_reason", roadmap.provenance.stop_reason},
      {"attempts", roadmap.provenance.attempts},
      {"motion_checks", roadmap.provenance.motion_checks},
      {"build_seconds", loaded ? 0.0 : roadmap.provenance.build_seconds},
      {"apsp_seconds", costs.seconds()},
      {"apsp_method", to_string(costs.method())},
      {"apsp_dense", costs.dense()},
      {"isa", kernels::to_string(kernels::best_isa())},
      {"device", kernels::to_string(device)},
      {"apsp_device", kernels::to_string(costs.device())},
      {"robot_radius", o.robot_radius},
      {"wall_primitives", checker.wall_count()},
      {"memory_bytes", roadmap.memory_bytes() + costs.memory_bytes()},
  };
}

int run_roadmap(const RoadmapOptions& o, const CLI::App& sub) {
  set_thread_limit(o.threads);
  for (const auto& [path, option] :
       {std::pair{o.out, "--out"}, {o.graphml, "--graphml"}, {o.json, "--json"}, {o.svg, "--svg"}}) {
    require_output_dir(path, option);
  }
  {
    // No output may be written over an input of this run, nor over another output.
    RunFiles files;
    files.add_input(o.map, "--map");
    try {
      files.add_input(parse_ros_map_yaml(read_file(o.map, input_limit::yaml), o.map).image_path, "the map image");
    } catch (const Error&) {
      // A map that does not parse is reported when it is loaded.
    }
    files.add_input(o.load, "--load");
    for (const auto& [path, option] :
         {std::pair{o.out, "--out"}, {o.graphml, "--graphml"}, {o.json, "--json"}, {o.svg, "--svg"}}) {
      files.add_output(path, option);
    }
  }
  const DeviceKind device = resolve_device(o.device, "--device");
  if (o.load.empty()) {
    // Refuse a roadmap that cannot fit before reading the map.
    const std::uint64_t degree =
        o.strategy == "batch" && o.connect == "knn" && !sub.count("--connect-radius") ? o.k : kRadiusDegreeEstimate;
    if (const std::string why = roadmap_size_problem(o.nodes, 2, degree); !why.empty()) throw Error("--nodes: " + why);
  }
  install_stop_signals();  // builds and all-pairs costs stop at the next check; nothing is written
  const StopToken stop = process_stop().token();
  const RosMap map = load_ros_map(o.map);
  GridCollisionChecker checker(map.grid, {o.robot_radius, o.unknown_free, device});
  const std::vector<double> start = roadmap_start(o, map, checker);

  Progress progress("roadmap", 2);
  const Roadmap roadmap = make_roadmap(o, sub, checker, start, stop);
  progress.update(1);

  TravelCostOptions topt;
  topt.method = parse_apsp_method(o.apsp);
  if (!(o.memory_budget_mib > 0)) throw Error("--memory-budget: expected a positive number of MiB");
  topt.memory_budget_bytes = static_cast<std::size_t>(o.memory_budget_mib * 1024.0 * 1024.0);
  topt.device = device;
  const TravelCosts costs(roadmap, topt, stop);
  progress.update(2);
  progress.finish();

  write_roadmap_outputs(o, roadmap, map, checker);
  std::cout << roadmap_summary(o, roadmap, costs, checker, device).dump() << std::endl;
  return kExitOk;
}

}  // namespace

Command add_roadmap_command(CLI::App& app) {
  auto o = std::make_shared<RoadmapOptions>();
  CLI::App* sub = app.add_subcommand("roadmap", "Build a dense roadmap on a ROS map and its all-pairs travel costs");
  sub->add_option("--map", o->map, "ROS map_server YAML file")->required();
  sub->add_option("--strategy", o->strategy, "expansion (the paper's) or batch")->capture_default_str();
  sub->add_option("--nodes", o->nodes, "Node target")->capture_default_str();
  sub->add_option("--start", o->start, "Robot start X,Y in metres (default: the free cell nearest the map centre)");
  sub->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  sub->add_option("--robot-radius", o->robot_radius, "Robot radius in metres; inflates obstacles")
      ->capture_default_str();
  sub->add_flag("--unknown-free", o->unknown_free, "Treat unknown map cells as free");
  sub->add_option("--connect-radius", o->connect_radius, "Connection radius in metres")->capture_default_str();
  sub->add_option("--min-separation", o->min_separation, "Expansion: minimum distance between nodes")
      ->capture_default_str();
  sub->add_option("--casting-distance", o->casting_distance, "Expansion: longest cast from a node")
      ->capture_default_str();
  sub->add_option("--attempts", o->attempts, "Expansion: candidates drawn before stopping")->capture_default_str();
  sub->add_option("--k", o->k, "Batch: neighbours per node")->capture_default_str();
  sub->add_option("--connect", o->connect, "Batch: knn or radius")->capture_default_str();
  sub->add_option("--sampler", o->sampler, "Batch: uniform or halton")->capture_default_str();
  sub->add_option("--apsp", o->apsp, "All-pairs method: auto, dijkstra or floyd-warshall")->capture_default_str();
  sub->add_option("--memory-budget", o->memory_budget_mib,
                  "MiB for the all-pairs matrix before rows are computed on demand")
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str();
  sub->add_option("--device", o->device,
                  "Where segment checks and all-pairs costs run: cpu, cuda or auto (cuda when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}))
      ->capture_default_str();
  sub->add_option("--out", o->out, "Save the roadmap (binary, checksummed)");
  sub->add_option("--load", o->load, "Use a saved roadmap instead of building one");
  sub->add_option("--graphml", o->graphml, "Export GraphML (OMPL PlannerData style)");
  sub->add_option("--json", o->json, "Export JSON {start, nodes, edges}");
  sub->add_option("--svg", o->svg, "Draw the map and roadmap");
  return {sub, [o, sub] { return run_roadmap(*o, *sub); }};
}

}  // namespace taws::cli
