// Reads Google Benchmark JSON files and writes a Markdown report: every issue
// target as a ratio against the anchor measured in the same run (OMPL PRM,
// Boost Graph, raw Embree, the core's register peak, the CPU path for the
// GPU), with pass / miss, and SVG scaling plots beside the report (roadmap
// size 1 k -> 100 k, threads 1 -> 2), drawn by the small writer below.
//
//   perf_report OUT.md bench1.json bench2.json ...
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Result {
  double real_ms = 0.0;
  std::map<std::string, double> counters;
};

std::map<std::string, Result> results;
std::set<std::string> medians;               // names whose median aggregate was read
std::map<std::string, std::string> skipped;  // name -> the benchmark's error message (e.g. no CUDA device)
std::string context_text;

// A benchmark's name without the "/min_time:..." and "/repeats:..." parts
// that per-benchmark settings add, so that lookups do not depend on them.
std::string plain_name(const std::string& name) {
  std::string out;
  std::size_t at = 0;
  while (at <= name.size()) {
    const std::size_t end = std::min(name.find('/', at), name.size());
    const std::string part = name.substr(at, end - at);
    if (part.rfind("min_time:", 0) != 0 && part.rfind("repeats:", 0) != 0) out += (out.empty() ? "" : "/") + part;
    at = end + 1;
  }
  return out;
}
std::string gpu_text;  // the GPU bench_cuda ran on (its peak benchmark's label)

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
    // A busy machine skews every ratio: say how busy it was.
    if (c.contains("load_avg") && c["load_avg"].is_array() && !c["load_avg"].empty()) {
      char load_text[32];
      std::snprintf(load_text, sizeof load_text, "%.2f", c["load_avg"][0].get<double>());
      s << ", load average " << load_text << " at the start";
    }
    context_text = s.str();
  }
  for (const auto& b : j.value("benchmarks", nlohmann::json::array())) {
    // Repeated benchmarks report their median; one repetition's own row never replaces it.
    const bool median = b.value("run_type", "") == "aggregate" && b.value("aggregate_name", "") == "median";
    if (b.value("run_type", "") == "aggregate" && !median) continue;
    std::string name = plain_name(b.value("run_name", b.value("name", "")));
    if (!median && medians.count(name)) continue;
    if (median) medians.insert(name);
    if (b.contains("error_occurred") && b["error_occurred"].get<bool>()) {
      skipped[name] = b.value("error_message", "");
      continue;
    }
    if (name.rfind("BM_CudaMinPlusPeak", 0) == 0 && gpu_text.empty()) gpu_text = b.value("label", "");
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

// A 1 -> 2 thread speed-up measured in pairs (bench_apsp's *ThreadPairs):
// the median 1-thread time on the faster of the two cores over the median
// 2-thread time.
const Result* thread_pairs(const std::string& name) {
  const Result* r = find(name);
  if (!r || !r->counters.count("one_thread_ms") || !r->counters.count("two_threads_ms")) return nullptr;
  return r;
}
void paired_speedup(const std::string& title, const std::string& name, double min_ratio) {
  const Result* r = thread_pairs(name);
  if (!r) {
    rows.push_back({title, "not run", "not run", "-", ">= " + num(min_ratio, 2) + "x", "not measured"});
    return;
  }
  const double one = r->counters.at("one_thread_ms"), two = r->counters.at("two_threads_ms");
  const double ratio = one / two;
  rows.push_back({title, num(two, 3) + " ms", num(one, 3) + " ms", num(ratio, 2) + "x", ">= " + num(min_ratio, 2) + "x",
                  ratio >= min_ratio ? "met" : "missed"});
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
  rows.push_back(
      {title, num(v * scale, 2) + unit, "-", "-", ">= " + num(min * scale, 2) + unit, v >= min ? "met" : "missed"});
}

void counter_at_most(const std::string& title, const std::string& engine, const std::string& counter, double max,
                     const std::string& unit) {
  const Result* e = find(engine);
  if (!e || !e->counters.count(counter)) {
    rows.push_back({title, "not run", "-", "-", "<= " + num(max, 1) + unit, "not measured"});
    return;
  }
  const double v = e->counters.at(counter);
  rows.push_back({title, num(v, 3) + unit, "-", "-", "<= " + num(max, 1) + unit, v <= max ? "met" : "missed"});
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

// ------------------------------------------------------------ SVG plots -- //

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), x ascending
  bool dashed = false;                            // a reference line (ideal scaling), drawn without markers
};

// A line chart with log or linear axes, ticks at decades (log) or five steps (linear), and a legend.
class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label, bool log_x, bool log_y)
      : title_(std::move(title)),
        x_label_(std::move(x_label)),
        y_label_(std::move(y_label)),
        log_x_(log_x),
        log_y_(log_y) {}
  void add(Series s) {
    if (!s.points.empty()) series_.push_back(std::move(s));
  }
  // True when there is nothing measured to draw (reference lines alone do not count).
  bool empty() const {
    return std::none_of(series_.begin(), series_.end(), [](const Series& s) { return !s.dashed; });
  }

  std::string str() const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    std::size_t longest = 0;
    for (const auto& s : series_) {
      longest = std::max(longest, s.name.size());
      for (const auto& [x, y] : s.points) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
    // Whole-number x (thread counts) gets whole-number ticks.
    bool whole_x = !log_x_;
    for (const auto& s : series_)
      for (const auto& p : s.points) whole_x = whole_x && p.first == std::floor(p.first);
    Axis ax = axis(x0, x1, log_x_, whole_x), ay = axis(log_y_ ? y0 : 0.0, y1, log_y_, false);
    // The legend sits right of the plot, so that it never hides a line.
    const double legend_w = kLegendSwatch + kCharWidth * double(longest) + 2 * kLegendPad;
    const double width = kLeft + kPlotWidth + kGap + legend_w + kGap;
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << kHeight
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    o << "<text x=\"" << kLeft + kPlotWidth / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << title_
      << "</text>\n";
    o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << kPlotWidth << "\" height=\"" << plot_h()
      << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (double t : ax.ticks) {
      const double px = kLeft + ax.at(t) * kPlotWidth;
      o << "<line x1=\"" << px << "\" y1=\"" << kTop << "\" x2=\"" << px << "\" y2=\"" << kTop + plot_h()
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << px << "\" y=\"" << kTop + plot_h() + 16 << "\" text-anchor=\"middle\">"
        << label(t) << "</text>\n";
    }
    for (double t : ay.ticks) {
      const double py = kTop + (1.0 - ay.at(t)) * plot_h();
      o << "<line x1=\"" << kLeft << "\" y1=\"" << py << "\" x2=\"" << kLeft + kPlotWidth << "\" y2=\"" << py
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << kLeft - 6 << "\" y=\"" << py + 4 << "\" text-anchor=\"end\">"
        << label(t) << "</text>\n";
    }
    o << "<text x=\"" << kLeft + kPlotWidth / 2 << "\" y=\"" << kHeight - 8 << "\" text-anchor=\"middle\">" << x_label_
      << "</text>\n<text transform=\"translate(16," << kTop + plot_h() / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
      << y_label_ << "</text>\n";
    const double legend_x = kLeft + kPlotWidth + kGap;
    o << "<rect x=\"" << legend_x << "\" y=\"" << kTop << "\" width=\"" << legend_w << "\" height=\""
      << kLegendRow * double(series_.size()) + kLegendPad << "\" fill=\"none\" stroke=\"#999\"/>\n";
    std::size_t measured = 0;
    for (std::size_t k = 0; k < series_.size(); ++k) {
      const char* colour =
          series_[k].dashed ? kReferenceColour : kColours[measured++ % (sizeof kColours / sizeof kColours[0])];
      const char* dash = series_[k].dashed ? " stroke-dasharray=\"6,4\"" : "";
      std::string path;
      for (const auto& [x, y] : series_[k].points) {
        const double px = kLeft + ax.at(x) * kPlotWidth, py = kTop + (1.0 - ay.at(y)) * plot_h();
        if (!path.empty()) path += ' ';
        path += num(px, 1);
        path += ',';
        path += num(py, 1);
        if (!series_[k].dashed) {
          o << "<circle cx=\"" << px << "\" cy=\"" << py << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
        }
      }
      o << "<polyline points=\"" << path << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\"" << dash
        << "/>\n";
      const double ly = kTop + kLegendPad + kLegendRow * (double(k) + 0.5);
      o << "<line x1=\"" << legend_x + kLegendPad << "\" y1=\"" << ly << "\" x2=\"" << legend_x + kLegendPad + 14
        << "\" y2=\"" << ly << "\" stroke=\"" << colour << "\" stroke-width=\"3\"" << dash << "/>\n<text x=\""
        << legend_x + kLegendPad + kLegendSwatch << "\" y=\"" << ly + 4 << "\">" << series_[k].name << "</text>\n";
    }
    o << "</svg>\n";
    return o.str();
  }

 private:
  static constexpr int kPlotWidth = 520, kHeight = 400, kLeft = 70, kTop = 34, kBottom = 46, kGap = 16;
  // Legend geometry; kCharWidth is a generous average for 12 px sans-serif.
  static constexpr double kLegendRow = 18, kLegendPad = 6, kLegendSwatch = 22, kCharWidth = 7.0;
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                             "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  static constexpr const char* kReferenceColour = "#999999";
  static double plot_h() { return kHeight - kTop - kBottom; }

  struct Axis {
    double lo, hi;
    bool log;
    std::vector<double> ticks;
    double at(double v) const {  // 0..1 along the axis
      const double a = log ? std::log10(v) : v, b = log ? std::log10(lo) : lo, c = log ? std::log10(hi) : hi;
      return c > b ? (a - b) / (c - b) : 0.5;
    }
  };
  static Axis axis(double lo, double hi, bool log, bool whole) {
    Axis a{lo, hi, log, {}};
    if (log) {
      a.lo = std::pow(10.0, std::floor(std::log10(lo)));
      a.hi = std::pow(10.0, std::ceil(std::log10(hi)));
      if (a.hi <= a.lo) a.hi = a.lo * 10.0;
      for (double t = a.lo; t <= a.hi * 1.0001; t *= 10.0) a.ticks.push_back(t);
    } else {
      constexpr int kSteps = 5;
      const double raw = (hi - lo) / kSteps;
      const double mag = std::pow(10.0, std::floor(std::log10(raw > 0 ? raw : 1.0)));
      double step = raw / mag > 5 ? 10 * mag : raw / mag > 2 ? 5 * mag : raw / mag > 1 ? 2 * mag : mag;
      if (whole) step = std::max(1.0, std::round(step));
      a.lo = std::floor(lo / step) * step;
      a.hi = std::ceil(hi / step) * step;
      if (a.hi <= a.lo) a.hi = a.lo + step;
      for (double t = a.lo; t <= a.hi + step * 1e-6; t += step) a.ticks.push_back(t);
    }
    return a;
  }
  // 1 k, 2.5 M, 0.25: no trailing zeros.
  static std::string label(double v) {
    const auto trim = [](double x) {
      std::string t = num(x, 3);
      while (t.back() == '0') t.pop_back();
      if (t.back() == '.') t.pop_back();
      return t;
    };
    const double m = std::abs(v);
    if (m >= 1e9) return trim(v / 1e9) + " G";
    if (m >= 1e6) return trim(v / 1e6) + " M";
    if (m >= 1e3) return trim(v / 1e3) + " k";
    return trim(v);
  }

  std::string title_, x_label_, y_label_;
  bool log_x_, log_y_;
  std::vector<Series> series_;
};

// Sizes of bench_large's batch roadmaps (200 m x 200 m factory, 2 threads).
const int kLargeSizes[] = {1000, 3000, 10000, 30000, 100000};
std::string large_name(int nodes) {
  return "BM_LargeBatchRoadmap/nodes:" + std::to_string(nodes) + "/iterations:3/real_time";
}

// Writes the plots beside the report; returns the Markdown that shows them (and their numbers).
std::string write_plots(const std::filesystem::path& dir) {
  std::ostringstream md;
  md << "\n## Scaling\n\n";
  const auto save = [&](const SvgPlot& plot, const std::string& file, const std::string& caption) {
    if (plot.empty()) {
      md << "- " << caption << ": not measured\n";
      return;
    }
    std::ofstream(dir / file) << plot.str();
    md << "![" << caption << "](" << file << ")\n\n";
  };

  SvgPlot build("Batch roadmap, 200 m x 200 m factory, 2 threads", "roadmap nodes", "build time (ms)", true, true);
  SvgPlot rate("Batch roadmap throughput, 2 threads", "roadmap nodes", "per second", true, true);
  Series times{"build time", {}}, nodes_per_s{"nodes/s", {}}, checks{"segment checks/s", {}};
  md << "| roadmap nodes | build time | nodes/s | segment checks/s |\n|---|---|---|---|\n";
  for (int n : kLargeSizes) {
    const Result* r = find(large_name(n));
    if (!r) continue;
    const double nodes = r->counters.count("nodes") ? r->counters.at("nodes") : n;
    times.points.push_back({nodes, r->real_ms});
    const double nps = r->counters.count("nodes_per_s") ? r->counters.at("nodes_per_s") : 0.0;
    const double cps = r->counters.count("segment_checks_per_s") ? r->counters.at("segment_checks_per_s") : 0.0;
    if (nps > 0) nodes_per_s.points.push_back({nodes, nps});
    if (cps > 0) checks.points.push_back({nodes, cps});
    md << "| " << num(nodes, 0) << " | " << num(r->real_ms, 1) << " ms | " << num(nps, 0) << " | " << num(cps, 0)
       << " |\n";
  }
  md << "\n";
  build.add(times);
  rate.add(nodes_per_s);
  rate.add(checks);
  save(build, "scaling_roadmap_time.svg", "roadmap build time vs size");
  save(rate, "scaling_roadmap_rate.svg", "roadmap throughput vs size");

  SvgPlot threads("Thread scaling: speed-up over 1 thread", "threads", "speed-up", false, false);
  md << "| benchmark | 1 thread | 2 threads | speed-up |\n|---|---|---|---|\n";
  std::string core_lines;  // the paired benchmarks' core speeds, printed below the table
  threads.add(Series{"ideal", {{1.0, 1.0}, {2.0, 2.0}}, true});
  const auto thread_series = [&](const std::string& title, const std::string& prefix) {
    const Result* one = find(prefix + "/threads:1/real_time");
    const Result* two = find(prefix + "/threads:2/real_time");
    if (!one || !two) return;
    const double speedup = one->real_ms / two->real_ms;
    md << "| " << title << " | " << num(one->real_ms, 2) << " ms | " << num(two->real_ms, 2) << " ms | "
       << num(speedup, 2) << "x |\n";
    threads.add(Series{title, {{1.0, 1.0}, {2.0, speedup}}});
  };
  // The same rows for a speed-up measured in pairs (1 thread, then 2, in every iteration).
  const auto paired_series = [&](const std::string& title, const std::string& name) {
    const Result* r = thread_pairs(name);
    if (!r) return;
    const double one = r->counters.at("one_thread_ms"), two = r->counters.at("two_threads_ms");
    md << "| " << title << " (in pairs, 1 thread on the faster core) | " << num(one, 2) << " ms | " << num(two, 2)
       << " ms | " << num(one / two, 2) << "x |\n";
    threads.add(Series{title, {{1.0, 1.0}, {2.0, one / two}}});
    // How far apart the cores were, and what share of their combined speed the 2-thread run reached.
    if (r->counters.count("core_a_ms") && r->counters.count("ceiling") && r->counters.count("efficiency")) {
      char line[512];
      std::snprintf(line, sizeof line,
                    "%s: 1 thread %.2f ms on one core and %.2f ms on the other, so at most %.2fx from the second "
                    "core; the 2-thread run reached %.0f %% of the two cores' combined speed.\n",
                    title.c_str(), r->counters.at("core_a_ms"), r->counters.at("core_b_ms"), r->counters.at("ceiling"),
                    100.0 * r->counters.at("efficiency"));
      core_lines += line;
    }
  };
  paired_series("all-pairs 1000 nodes", "BM_TawsAllPairsThreadPairs/nodes:1000/iterations:40/manual_time");
  paired_series("all-pairs 5000 nodes", "BM_TawsAllPairsThreadPairs/nodes:5000/iterations:7/manual_time");
  for (const char* n : {"1000", "5000"})
    thread_series(std::string("batch roadmap ") + n + " nodes", std::string("BM_TawsBatchRoadmap/nodes:") + n);
  // The same step for the library a user would pick instead, in the same run.
  paired_series("Boost n x Dijkstra, all-pairs 1000 nodes",
                "BM_BoostDijkstraThreadPairs/nodes:1000/iterations:9/manual_time");
  thread_series("Floyd–Warshall 1000 nodes", "BM_TawsFloydWarshall/nodes:1000");
  thread_series("segment checks, house", "BM_EngineCheckMotions");
  thread_series("scoring 10 000 nodes", "BM_ScoreRoadmap/nodes:10000");
  md << "\n";
  if (!core_lines.empty()) md << core_lines << "\n";
  // A fixed cost of every parallel call (bench_apsp): how late the second thread starts.
  const Result* join_now = find("BM_SecondThreadJoin/idle_ms:0/iterations:100/manual_time");
  const Result* join_idle = find("BM_SecondThreadJoin/idle_ms:20/iterations:100/manual_time");
  if (join_now && join_idle) {
    md << "The second thread joins a fresh parallel region " << num(1e3 * join_now->real_ms, 0)
       << " us after it opens when the previous region just ended, " << num(1e3 * join_idle->real_ms, 0)
       << " us after 20 ms of idling (mean of 100).\n\n";
  }
  // What the all-pairs speed-up cannot beat: the fresh matrix, and lines moving between the cores.
  for (const char* n : {"1000", "5000"}) {
    const Result* one = find(std::string("BM_MatrixFirstWrite/nodes:") + n + "/threads:1/real_time");
    const Result* two = find(std::string("BM_MatrixFirstWrite/nodes:") + n + "/threads:2/real_time");
    if (one && two)
      md << "A fresh " << n << " x " << n
         << " matrix written once and unmapped (the memory floor of all-pairs costs): " << num(one->real_ms, 3)
         << " ms on 1 thread, " << num(two->real_ms, 3) << " ms on 2.\n";
  }
  if (const Result* trip = find("BM_CacheLineRoundTrip/iterations:20/manual_time"))
    md << "A cache line goes from one thread to the other and back in " << num(1e6 * trip->real_ms, 0) << " ns.\n";
  md << "\n";
  save(threads, "scaling_threads.svg", "speed-up from 1 to 2 threads");
  return md.str();
}

// The GPU back end (bench_cuda): its targets and the CPU path measured beside it.
bool gpu_results_present() {
  for (const auto& [name, r] : results)
    if (name.rfind("BM_Cuda", 0) == 0 || name.rfind("BM_Cpu", 0) == 0) return true;
  for (const auto& [name, why] : skipped)
    if (name.rfind("BM_Cuda", 0) == 0) return true;
  return false;
}

std::string gpu_skip_reason() {
  for (const auto& [name, why] : skipped)
    if (name.rfind("BM_Cuda", 0) == 0 && !why.empty()) return why;
  return "";
}

void gpu_rows() {
  const std::string fw = "BM_CudaFloydWarshall/";
  for (const char* form : {"float", "dpx"}) {
    counter_at_least(std::string("GPU Floyd–Warshall 8192 nodes, ") + form +
                         ": share of the GPU min-plus register peak measured in the same run",
                     fw + form + "/nodes:8192/iterations:3/real_time", "peak_fraction", 0.5, "", 1.0);
  }
  absolute("GPU all-pairs costs 10 000 nodes (batched rows), end to end",
           "BM_CudaAllPairs/dijkstra/nodes:10000/iterations:3/real_time", 500.0);
  absolute("GPU all-pairs costs 10 000 nodes (Floyd–Warshall), end to end",
           "BM_CudaAllPairs/floyd_warshall/nodes:10000/iterations:3/real_time", 500.0);
  counter_at_least("GPU segment checks, 200 m factory, 2 m segments, kernels (device-resident)",
                   "BM_CudaSegments/iterations:10/real_time", "kernel_segments_per_s", 1e9, " G/s", 1e-9);
  counter_at_least("GPU segment checks with host transfers", "BM_CudaSegments/iterations:10/real_time",
                   "segments_per_s", 1e9, " G/s", 1e-9);
  counter_at_most("GPU scoring 100 000 nodes, 40 rings (line of sight) + 12 zones, kernels",
                  "BM_CudaScoring/iterations:20/real_time", "kernel_ms", 1.0, " ms");
  absolute("GPU scoring 100 000 nodes, with host transfers", "BM_CudaScoring/iterations:20/real_time", 1.0);
  // CPU vs GPU, same inputs, same run: ratio = CPU time / GPU time.
  speedup("Floyd–Warshall 2048 nodes: GPU (float) vs CPU kernel, all cores",
          fw + "float/nodes:2048/iterations:3/real_time", "BM_CpuFloydWarshall/nodes:2048/iterations:1/real_time", 1.0);
  speedup("all-pairs costs 10 000 nodes: GPU (batched rows) vs CPU (row-reusing Dijkstra, all cores)",
          "BM_CudaAllPairs/dijkstra/nodes:10000/iterations:3/real_time",
          "BM_CpuAllPairs/nodes:10000/iterations:1/real_time", 1.0);
  speedup("segment checks 4 M: GPU (with transfers) vs CPU traversal, all cores",
          "BM_CudaSegments/iterations:10/real_time", "BM_CpuSegmentsTraversal/iterations:2/real_time", 1.0);
  speedup("segment checks 4 M: GPU (with transfers) vs the engine's Embree path, all cores",
          "BM_CudaSegments/iterations:10/real_time", "BM_CpuSegmentsEngine/iterations:2/real_time", 1.0);
  speedup("scoring 100 000 nodes: GPU (with transfers) vs the plugins on the CPU, all cores",
          "BM_CudaScoring/iterations:20/real_time", "BM_CpuScoringPlugins/iterations:3/real_time", 1.0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: perf_report OUT.md BENCH.json...\n");
    return 2;
  }
  for (int i = 2; i < argc; ++i) load(argv[i]);

  // Foundation (issue: engine foundation).
  absolute("reference expansion DPRM + all-pairs costs, house, 1 thread",
           "BM_ExpansionReferencePlusAllPairs/threads:1/real_time", 30.0);
  absolute("reference expansion DPRM + all-pairs costs, house, 2 threads",
           "BM_ExpansionReferencePlusAllPairs/threads:2/real_time", 30.0);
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
  }
  paired_speedup("all-pairs costs 1000 nodes, 1 -> 2 threads (in pairs, over the faster core)",
                 "BM_TawsAllPairsThreadPairs/nodes:1000/iterations:40/manual_time", 1.8);
  paired_speedup("all-pairs costs 5000 nodes, 1 -> 2 threads (in pairs, over the faster core)",
                 "BM_TawsAllPairsThreadPairs/nodes:5000/iterations:7/manual_time", 1.8);
  speedup("all-pairs costs 1000 nodes vs Boost Johnson, 1 thread", "BM_TawsAllPairs/nodes:1000/threads:1/real_time",
          "BM_BoostJohnson/nodes:1000/real_time", 3.0);
  for (const char* isa : {"avx512", "avx2"}) {
    const std::string kernel = std::string("MinPlusUpdate/") + isa;
    counter_at_least(std::string("min-plus kernel 2048^3, 1 thread, ") + isa +
                         ": share of the register peak measured in the same run",
                     kernel, "peak_fraction", 0.5, "", 1.0);
  }
  report_only("batch roadmap 100 000 nodes, 200 m x 200 m generated factory, 2 threads",
              "BM_LargeBatchRoadmap/nodes:100000/iterations:3/real_time",
              {"nodes_per_s", "segment_checks_per_s", "peak_rss_mib", "edges"});
  // Plugins (issue: plugin SDK).
  absolute("scoring 40 rings (line of sight) + 12 zones over 10 000 nodes, 2 threads",
           "BM_ScoreRoadmap/nodes:10000/threads:2/real_time", 5.0);

  const std::size_t cpu_rows = rows.size();
  const bool gpu = gpu_results_present();
  if (gpu) gpu_rows();

  std::ofstream out(argv[1]);
  const auto table = [&](std::size_t first, std::size_t last) {
    out << "| target | taws | anchor | ratio | goal | verdict |\n|---|---|---|---|---|---|\n";
    for (std::size_t i = first; i < last; ++i) {
      const Row& r = rows[i];
      out << "| " << r.target << " | " << r.measured << " | " << r.anchor << " | " << r.ratio << " | " << r.goal
          << " | " << r.verdict << " |\n";
    }
  };
  table(0, cpu_rows);
  if (gpu) {
    out << "\n## GPU back end (bench_cuda)\n\n";
    const std::string why = gpu_skip_reason();
    if (!why.empty()) out << "GPU benchmarks skipped: " << why << ".\n\n";
    if (!gpu_text.empty()) out << "GPU: " << gpu_text << ".\n\n";
    table(cpu_rows, rows.size());
  }
  const std::filesystem::path out_path(argv[1]);
  out << write_plots(out_path.has_parent_path() ? out_path.parent_path() : std::filesystem::path("."));
  out << "\nMeasured " << context_text << ".\n";
  std::printf("perf_report: wrote %s (%zu targets)\n", argv[1], rows.size());
  return 0;
}
