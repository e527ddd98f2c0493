#include "taws/plugins/PluginCheck.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <thread>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Random.h"
#include "taws/plugins/PluginHost.h"

namespace taws {

namespace {

using Outcome = PluginCheckResult::Outcome;

constexpr std::size_t kLatticeSteps = 40;  // per axis, 2-D spaces
constexpr double kMargin = 0.05;           // beyond the bounds, as a share of their extent
constexpr std::size_t kNanConfigurations = 4;

std::vector<std::uint32_t> bits(const std::vector<float>& v) {
  std::vector<std::uint32_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = std::bit_cast<std::uint32_t>(v[i]);
  return out;
}

std::string config_text(const std::vector<double>& q, std::size_t dim, std::size_t i) {
  std::string s = "(";
  for (std::size_t d = 0; d < dim; ++d) s += (d ? ", " : "") + format_double(q[i * dim + d]);
  return s + ")";
}

// Collects the results of one template.
struct Report {
  std::string subject;
  std::vector<PluginCheckResult>& out;
  void add(const std::string& check, Outcome outcome, const std::string& detail = {}) {
    out.push_back({subject, check, outcome, detail});
  }
  // Runs `body` (returns "" on success or the reason it failed); an Error is a failure.
  template <class Body>
  bool run(const std::string& check, Body&& body, const std::string& covered = {}) {
    std::string why;
    try {
      why = body();
    } catch (const Error& e) {
      why = e.what();
    }
    add(check, why.empty() ? Outcome::passed : Outcome::failed, why.empty() ? covered : why);
    return why.empty();
  }
};

class ScoringChecks {
 public:
  ScoringChecks(PluginTemplateRef ref, const Value& options, const PluginHost& host, const PluginCheckOptions& o,
                Report& report)
      : ref_(std::move(ref)), options_(options), host_(host), o_(o), report_(report) {
    const CollisionChecker* space = host.space();
    dim_ = space ? space->dimension() : 0;
    if (space) points_ = check_configurations(space->bounds().lower, space->bounds().upper, o.random_points, o.seed);
  }

  void run() {
    std::unique_ptr<ScoringPlugin> plugin;
    if (!report_.run("creates with the given options", [&] {
          plugin = make();
          return plugin->function_count() == 0 ? std::string("the instance has no functions") : std::string();
        })) {
      return skip_rest("it could not be created");
    }
    if (dim_ == 0 || points_.empty()) return skip_rest("the scene has no configuration space");
    const std::size_t n = points_.size() / dim_, f = plugin->function_count();
    std::vector<float> batch;
    if (!report_.run(
            "values in range",
            [&] {
              batch = evaluate_all(*plugin, points_);
              return std::string();
            },
            std::to_string(f) + " functions at " + std::to_string(n) + " configurations")) {
      return skip_rest("its values are out of range");
    }
    report_.run("batch equals one at a time", [&] { return one_at_a_time(*plugin, batch); });
    report_.run(
        "concurrent evaluation equals serial", [&] { return concurrent(*plugin); },
        std::to_string(o_.threads) + " threads");
    report_.run("deterministic across calls and instances", [&] {
      if (bits(evaluate_all(*plugin, points_)) != bits(batch)) return std::string("a second call gave other values");
      const auto again = make();
      if (again->function_count() != f) return std::string("a second instance has another number of functions");
      if (bits(evaluate_all(*again, points_)) != bits(batch)) return std::string("a second instance gave other values");
      return std::string();
    });
    nan_configurations(*plugin);
    if (!plugin->primitives() || !plugin->has_evaluate_callback()) {
      report_.add("declared primitives equal evaluate", Outcome::skipped,
                  plugin->primitives() ? "the template has no evaluate" : "declares no primitives");
    } else {
      report_.run("declared primitives equal evaluate", [&] {
        std::vector<float> own(f * n);
        plugin->evaluate_callback(points_, dim_, 0, f, own.data(), n);
        return first_difference(own, batch, n, "evaluate", "the primitives");
      });
    }
  }

 private:
  std::unique_ptr<ScoringPlugin> make() const {
    const std::string where = o_.where + ": " + ref_.name();
    if (ref_.kind == PluginKind::activity)
      return std::make_unique<ActivityPlugin>(ref_, ref_.name(), options_, host_, where);
    return std::make_unique<PreferencePlugin>(ref_, ref_.name(), options_, host_, where);
  }

  std::vector<float> evaluate_all(const ScoringPlugin& p, const std::vector<double>& q) const {
    const std::size_t n = q.size() / dim_, f = p.function_count();
    std::vector<float> out(f * n);
    p.evaluate(q, dim_, 0, f, out.data(), n);
    return out;
  }

  std::string function_name(const ScoringPlugin& p, std::size_t j) const {
    if (const auto* a = dynamic_cast<const ActivityPlugin*>(&p)) return a->activities()[j].id;
    return static_cast<const PreferencePlugin&>(p).preferences()[j].id;
  }

  std::string first_difference(const std::vector<float>& got, const std::vector<float>& want, std::size_t n,
                               const std::string& got_name, const std::string& want_name) const {
    for (std::size_t k = 0; k < got.size(); ++k) {
      if (std::bit_cast<std::uint32_t>(got[k]) == std::bit_cast<std::uint32_t>(want[k])) continue;
      return "function " + std::to_string(k / n) + " at " + config_text(points_, dim_, k % n) + ": " +
             format_double(got[k]) + " from " + got_name + ", " + format_double(want[k]) + " from " + want_name;
    }
    return {};
  }

  std::string one_at_a_time(const ScoringPlugin& p, const std::vector<float>& batch) const {
    const std::size_t n = points_.size() / dim_, f = p.function_count();
    std::vector<float> single(f * n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<double> one(points_.begin() + std::ptrdiff_t(i * dim_),
                                    points_.begin() + std::ptrdiff_t((i + 1) * dim_));
      for (std::size_t j = 0; j < f; ++j) p.evaluate(one, dim_, j, 1, &single[j * n + i], 1);
    }
    const std::string diff = first_difference(single, batch, n, "one at a time", "the batch");
    return diff.empty() ? diff : diff + " ('" + function_name(p, 0) + "' is function 0)";
  }

  std::string concurrent(const ScoringPlugin& p) const {
    const std::size_t threads = std::max<std::size_t>(o_.threads, 2);
    const std::size_t n = points_.size() / dim_, chunk = std::max<std::size_t>(n / threads, 1);
    std::vector<std::string> why(threads);
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        const std::size_t b = std::min(t * chunk, n), e = std::min(b + chunk, n);
        const std::vector<double> q(points_.begin() + std::ptrdiff_t(b * dim_),
                                    points_.begin() + std::ptrdiff_t(e * dim_));
        try {
          const std::vector<std::uint32_t> want = bits(evaluate_all(p, q));
          for (int r = 0; r < o_.repeats && why[t].empty(); ++r) {
            if (bits(evaluate_all(p, q)) != want) why[t] = "thread " + std::to_string(t) + " got other values";
          }
        } catch (const Error& err) {
          why[t] = err.what();
        }
      });
    }
    for (auto& th : pool) th.join();
    for (const std::string& w : why)
      if (!w.empty()) return w;
    return {};
  }

  // NaN in any coordinate: in-range values, or a failure with the plugin's message.
  void nan_configurations(const ScoringPlugin& p) {
    if (points_.size() < kNanConfigurations * dim_) {
      report_.add("NaN configurations", Outcome::skipped, "too few configurations");
      return;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> q(points_.begin(), points_.begin() + std::ptrdiff_t(kNanConfigurations * dim_));
    for (std::size_t i = 0; i < kNanConfigurations; ++i) q[i * dim_ + i % dim_] = nan;
    try {
      evaluate_all(p, q);
      report_.add("NaN configurations", Outcome::passed, "answered in range");
    } catch (const Error& e) {
      const std::string msg = e.what();
      const bool refused = msg.find(": evaluate failed: ") != std::string::npos;
      report_.add("NaN configurations", refused ? Outcome::passed : Outcome::failed,
                  refused ? "refused with a message: " + msg : msg);
    }
  }

  void skip_rest(const std::string& why) {
    for (const char* c :
         {"values in range", "batch equals one at a time", "concurrent evaluation equals serial",
          "deterministic across calls and instances", "NaN configurations", "declared primitives equal evaluate"}) {
      bool done = false;
      for (const PluginCheckResult& r : report_.out) done = done || (r.subject == report_.subject && r.check == c);
      if (!done) report_.add(c, Outcome::skipped, why);
    }
  }

  PluginTemplateRef ref_;
  const Value& options_;
  const PluginHost& host_;
  const PluginCheckOptions& o_;
  Report& report_;
  std::size_t dim_ = 0;
  std::vector<double> points_;
};

void check_backend(const PluginTemplateRef& ref, const Value& options, const PluginHost& host,
                   const PluginCheckOptions& o, Report& report) {
  std::unique_ptr<PluginCollisionChecker> c;
  if (!report.run("creates with the given options", [&] {
        c = std::make_unique<PluginCollisionChecker>(ref, ref.name(), options, host.base_dir(),
                                                     o.where + ": " + ref.name());
        return std::string();
      })) {
    report.add("batch equals one at a time", Outcome::skipped, "it could not be created");
    return;
  }
  const std::size_t dim = c->dimension();
  const std::vector<double> q = check_configurations(c->bounds().lower, c->bounds().upper, o.random_points, o.seed);
  const std::size_t n = q.size() / dim;
  report.run(
      "batch equals one at a time",
      [&] {
        std::vector<std::uint8_t> batch(n), single(1);
        c->check_points(q, batch);
        for (std::size_t i = 0; i < n; ++i) {
          c->check_points({q.data() + i * dim, dim}, single);
          if (single[0] != batch[i]) return "check_points at " + config_text(q, dim, i) + " differs alone";
        }
        // Motions from each configuration to the next.
        const std::size_t m = n - 1;
        std::vector<std::uint8_t> motions(m);
        c->check_motions({q.data(), m * dim}, {q.data() + dim, m * dim}, motions);
        for (std::size_t i = 0; i < m; ++i) {
          c->check_motions({q.data() + i * dim, dim}, {q.data() + (i + 1) * dim, dim}, single);
          if (single[0] != motions[i]) return "check_motions from " + config_text(q, dim, i) + " differs alone";
        }
        return std::string();
      },
      std::to_string(n) + " configurations and " + std::to_string(n - 1) + " motions");
}

}  // namespace

const char* to_string(PluginCheckResult::Outcome outcome) {
  switch (outcome) {
    case Outcome::passed:
      return "ok";
    case Outcome::failed:
      return "FAILED";
    case Outcome::skipped:
      return "skipped";
  }
  return "?";
}

std::vector<double> check_configurations(const std::vector<double>& lower, const std::vector<double>& upper,
                                         std::size_t random, std::uint64_t seed) {
  const std::size_t dim = lower.size();
  std::vector<double> q;
  if (dim == 0 || upper.size() != dim) return q;
  std::vector<double> lo(dim), hi(dim);
  for (std::size_t d = 0; d < dim; ++d) {
    const double margin = kMargin * (upper[d] - lower[d]);
    lo[d] = lower[d] - margin;
    hi[d] = upper[d] + margin;
  }
  if (dim == 2) {
    for (std::size_t a = 0; a <= kLatticeSteps; ++a)
      for (std::size_t b = 0; b <= kLatticeSteps; ++b)
        q.insert(q.end(), {lo[0] + (hi[0] - lo[0]) * double(a) / kLatticeSteps,
                           lo[1] + (hi[1] - lo[1]) * double(b) / kLatticeSteps});
  }
  Rng rng(seed);
  for (std::size_t i = 0; i < random; ++i)
    for (std::size_t d = 0; d < dim; ++d) q.push_back(rng.uniform(lo[d], hi[d]));
  return q;
}

std::vector<PluginCheckResult> check_plugin_library(const std::shared_ptr<PluginLibrary>& library,
                                                    const PluginHost& host, const PluginCheckOptions& o) {
  std::vector<PluginCheckResult> out;
  const taws_plugin_library& t = library->table();
  std::vector<PluginTemplateRef> refs;
  for (std::uint32_t i = 0; i < t.activity_template_count; ++i)
    refs.push_back({library, PluginKind::activity, t.activity_templates[i]});
  for (std::uint32_t i = 0; i < t.preference_template_count; ++i)
    refs.push_back({library, PluginKind::preference, t.preference_templates[i]});
  for (std::uint32_t i = 0; i < t.collision_backend_count; ++i)
    refs.push_back({library, PluginKind::collision, t.collision_backends[i]});
  for (const PluginTemplateRef& ref : refs) {
    Report report{std::string(to_string(ref.kind)) + " '" + ref.name() + "'", out};
    const Value* given = o.options.is_map() ? o.options.find(ref.name()) : nullptr;
    const Value options = given ? *given : Value();
    if (ref.kind == PluginKind::collision) {
      check_backend(ref, options, host, o, report);
    } else {
      ScoringChecks(ref, options, host, o, report).run();
    }
  }
  return out;
}

}  // namespace taws
