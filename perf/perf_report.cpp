// Reads Google Benchmark JSON files and writes a Markdown report: every issue
// target as a ratio against the anchor measured in the same run (OMPL PRM,
// Boost Graph, raw Embree, the core's register peak), with pass / miss.
//
//   perf_report OUT.md bench1.json bench2.json ...
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Result {
  double real_ms = 0.0;
  std::map<std::string, double> counters;
};

std::map<std::string, Result> results;
std::string context_text;

double to_ms(double t, const std::string& unit) {
  if (unit == "ns") return t * 1e-6;
  if (unit == "us") return t * 1e-3;
  if (unit == "s") return t * 1e3;
  return t;
}

void load(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "perf_report: %s: cannot read\n", path.c_str());
    return;
  }
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "perf_report: %s: not benchmark JSON (%s)\n", path.c_str(), e.what());
    return;
  }
  if (context_text.empty() && j.contains("context")) {
    const auto& c = j["context"];
    std::ostringstream s;
    s << c.value("date", "") << ", " << c.value("host_name", "") << ", " << c.value("num_cpus", 0) << " CPUs at "
      << c.value("mhz_per_cpu", 0) << " MHz";
    context_text = s.str();
  }
  for (const auto& b : j.value("benchmarks", nlohmann::json::array())) {
    if (b.value("run_type", "") == "aggregate" && b.value("aggregate_name", "") != "median") continue;
    if (b.contains("error_occurred") && b["error_occurred"].get<bool>()) continue;
    std::string name = b.value("run_name", b.value("name", ""));
    Result r;
    r.real_ms = to_ms(b.value("real_time", 0.0), b.value("time_unit", "ns"));
    for (const auto& [k, v] : b.items()) {
      if (v.is_number() && k != "real_time" && k != "cpu_time" && k != "iterations" && k != "repetitions" &&
          k != "repetition_index" && k != "threads" && k != "family_index" && k != "per_family_instance_index") {
        r.counters[k] = v.get<double>();
      }
    }
    results[name] = r;
  }
}

const Result* find(const std::string& name) {
  const auto it = results.find(name);
  return it == results.end() ? nullptr : &it->second;
}

struct Row {
  std::string target, measured, anchor, ratio, goal, verdict;
};
std::vector<Row> rows;

std::string num(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// ratio = anchor time / engine time (how many times faster); goal: ratio >= min_ratio.
void speedup(const std::string& title, const std::string& engine, const std::string& anchor, double min_ratio) {
  const Result* e = find(engine);
  const Result* a = find(anchor);
  if (!e || !a) {
    rows.push_back({title, e ? num(e->real_ms) + " ms" : "not run", a ? num(a->real_ms) + " ms" : "not run", "-",
                    ">= " + num(min_ratio, 2) + "x", "not measured"});
    return;
  }
  const double ratio = a->real_ms / e->real_ms;
  rows.push_back({title, num(e->real_ms, 3) + " ms", num(a->real_ms, 3) + " ms", num(ratio, 2) + "x",
                  ">= " + num(min_ratio, 2) + "x", ratio >= min_ratio ? "met" : "missed"});
}

// ratio = engine counter / anchor counter (e.g. throughput share).
void share(const std::string& title, const std::string& engine, const std::string& anchor, const std::string& counter,
           double min_ratio, const std::string& unit, double scale) {
  const Result* e = find(engine);
  const Result* a = find(anchor);
  if (!e || !a || !e->counters.count(counter) || !a->counters.count(counter)) {
    rows.push_back({title, "not run", "not run", "-", ">= " + num(min_ratio * 100, 0) + " %", "not measured"});
    return;
  }
  const double ev = e->counters.at(counter), av = a->counters.at(counter);
  const double ratio = ev / av;
  rows.push_back({title, num(ev * scale, 2) + unit, num(av * scale, 2) + unit, num(ratio * 100, 1) + " %",
                  ">= " + num(min_ratio * 100, 0) + " %", ratio >= min_ratio ? "met" : "missed"});
}

void absolute(const std::string& title, const std::string& engine, double max_ms) {
  const Result* e = find(engine);
  if (!e) {
    rows.push_back({title, "not run", "-", "-", "<= " + num(max_ms, 1) + " ms", "not measured"});
    return;
  }
  rows.push_back({title, num(e->real_ms, 3) + " ms", "-", "-", "<= " + num(max_ms, 1) + " ms",
                  e->real_ms <= max_ms ? "met" : "missed"});
}

void counter_at_least(const std::string& title, const std::string& engine, const std::string& counter, double min,
                      const std::string& unit, double scale) {
  const Result* e = find(engine);
  if (!e || !e->counters.count(counter)) {
    rows.push_back({title, "not run", "-", "-", ">= " + num(min * scale, 2) + unit, "not measured"});
    return;
  }
  const double v = e->counters.at(counter);
  rows.push_back({title, num(v * scale, 2) + unit, "-", "-", ">= " + num(min * scale, 2) + unit,
                  v >= min ? "met" : "missed"});
}

void report_only(const std::string& title, const std::string& engine, const std::vector<std::string>& counters) {
  const Result* e = find(engine);
  if (!e) {
    rows.push_back({title, "not run", "-", "-", "report", "not measured"});
    return;
  }
  std::string text = num(e->real_ms, 1) + " ms";
  for (const auto& c : counters) {
    if (e->counters.count(c)) text += ", " + c + " " + num(e->counters.at(c), 0);
  }
  rows.push_back({title, text, "-", "-", "report", "reported"});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: perf_report OUT.md BENCH.json...\n");
    return 2;
  }
  for (int i = 2; i < argc; ++i) load(argv[i]);

  // Foundation (issue: engine foundation).
  absolute("reference expansion DPRM + all-pairs costs, house, 1 thread", "BM_ExpansionReferencePlusAllPairs/threads:1/real_time", 30.0);
  absolute("reference expansion DPRM + all-pairs costs, house, 2 threads", "BM_ExpansionReferencePlusAllPairs/threads:2/real_time", 30.0);
  for (const char* n : {"1000", "5000"}) {
    for (const char* t : {"1", "2"}) {
      speedup(std::string("batch roadmap ") + n + " nodes k=10 vs OMPL PRM, " + t + " thread(s)",
              std::string("BM_TawsBatchRoadmap/nodes:") + n + "/threads:" + t + "/real_time",
              std::string("BM_OmplPrmRoadmap/nodes:") + n + "/real_time", 10.0);
    }
  }
  for (const char* t : {"1", "2"}) {
    share(std::string("batched segment checks vs raw rtcOccluded1, house, ") + t + " thread(s)",
          std::string("BM_EngineCheckMotions/threads:") + t + "/real_time",
          std::string("BM_RawEmbreeOccluded1/threads:") + t + "/real_time", "segments_per_s", 0.85, " M/s", 1e-6);
  }
  for (const char* n : {"1000", "5000"}) {
    speedup(std::string("all-pairs costs ") + n + " nodes vs Boost n x Dijkstra, 1 thread each",
            std::string("BM_TawsAllPairs/nodes:") + n + "/threads:1/real_time",
            std::string("BM_BoostDijkstraAllSources/nodes:") + n + "/threads:1/real_time", 3.0);
    speedup(std::string("all-pairs costs ") + n + " nodes, 1 -> 2 threads",
            std::string("BM_TawsAllPairs/nodes:") + n + "/threads:2/real_time",
            std::string("BM_TawsAllPairs/nodes:") + n + "/threads:1/real_time", 1.8);
  }
  speedup("all-pairs costs 1000 nodes vs Boost Johnson, 1 thread", "BM_TawsAllPairs/nodes:1000/threads:1/real_time",
          "BM_BoostJohnson/nodes:1000/real_time", 3.0);
  for (const char* isa : {"avx512", "avx2"}) {
    const std::string kernel = std::string("MinPlusUpdate/") + isa;
    counter_at_least(std::string("min-plus kernel 2048^3, 1 thread, ") + isa + ": share of the register peak measured in the same run",
                     kernel, "peak_fraction", 0.5, "", 1.0);
  }
  report_only("batch roadmap 100 000 nodes, 200 m x 200 m generated factory, 2 threads",
              "BM_LargeBatchRoadmap/nodes:100000/iterations:3/real_time",
              {"nodes_per_s", "segment_checks_per_s", "peak_rss_mib", "edges"});
  // Plugins (issue: plugin SDK).
  absolute("scoring 40 rings (line of sight) + 12 zones over 10 000 nodes, 2 threads",
           "BM_ScoreRoadmap/nodes:10000/threads:2/real_time", 5.0);

  std::ofstream out(argv[1]);
  out << "| target | taws | anchor | ratio | goal | verdict |\n|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    out << "| " << r.target << " | " << r.measured << " | " << r.anchor << " | " << r.ratio << " | " << r.goal << " | "
        << r.verdict << " |\n";
  }
  out << "\nMeasured " << context_text << ".\n";
  std::printf("perf_report: wrote %s (%zu targets)\n", argv[1], rows.size());
  return 0;
}
