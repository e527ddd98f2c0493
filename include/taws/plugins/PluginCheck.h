#pragma once
// Conformance checks of one plugin library, as `taws plugins check` runs
// them: the contract checks of the in-tree conformance suite (plugin.h) on
// any library's templates, in a given scene. Each check passes, fails with
// a one-line reason, or is skipped with one.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "taws/core/Value.h"
#include "taws/plugins/PluginLoader.h"

namespace taws {

class PluginHost;

struct PluginCheckResult {
  enum class Outcome { passed, failed, skipped };
  std::string subject;  // "preference 'quiet_zone'"
  std::string check;    // "batch equals one at a time"
  Outcome outcome = Outcome::passed;
  std::string detail;  // why it failed or was skipped; what was covered when it passed
};
const char* to_string(PluginCheckResult::Outcome outcome);

struct PluginCheckOptions {
  // {TEMPLATE: {option: value, ...}, ...}: the options of each template
  // checked; a template not named is created with its defaults.
  Value options;
  std::string where = "options";  // names the options in messages (e.g. the file)
  std::size_t threads = 4;        // for the concurrency check
  int repeats = 3;                // evaluations per thread
  std::uint64_t seed = 7;         // of the random configurations
  std::size_t random_points = 500;
};

// Checks every activity and preference template of `library` with instances
// created in the scene of `host`, and every collision back end with
// instances of its own (relative files against host.base_dir()). For
// scoring templates: creation; values in range for the family and kind over
// a lattice of the scene's bounds and random configurations; batch equals
// one at a time bit for bit; concurrent evaluation equals serial;
// determinism across calls and instances; NaN configurations refused with a
// message or answered in range; declared primitives equal evaluate. For
// collision back ends: creation; check_points and check_motions batches
// equal one at a time. Plugin errors become failed checks; nothing throws
// but std::bad_alloc.
std::vector<PluginCheckResult> check_plugin_library(const std::shared_ptr<PluginLibrary>& library,
                                                    const PluginHost& host, const PluginCheckOptions& options = {});

// The configurations the checks use: a lattice over `lower`..`upper` (and a
// margin beyond), then `random` uniform ones; configuration-major.
std::vector<double> check_configurations(const std::vector<double>& lower, const std::vector<double>& upper,
                                         std::size_t random, std::uint64_t seed);

}  // namespace taws
