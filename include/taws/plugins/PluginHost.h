#pragma once
// The engine side of the plugin boundary: the host handle and API table given
// to plugins, and C++ wrappers around plugin instances that check everything
// a plugin returns.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/StopToken.h"
#include "taws/core/Value.h"
#include "taws/plugin.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/PluginOptions.h"

namespace taws {

class GridCollisionChecker;
class OccupancyGrid;
class PluginWatchdog;

inline constexpr double kDefaultPluginCallLimit = 60.0;  // seconds (scenario plugins.call_limit)

// How long one plugin callback may run, and what happens when one runs longer.
// Plugins are native code in this process and cannot be stopped from outside:
// on an overrun the host trips its overrun stop source (stop_token(), which a
// run joins to its own, so the run stops at its next check) and calls
// `on_overrun` with a message naming the plugin, the instance and the library,
// from the host's watchdog thread while the call still runs. When the call
// returns, its result is refused with an Error naming the plugin. Without a
// handler the message is logged as a warning; the command line prints it and
// ends the process instead, since a call that never returns would hang it.
struct PluginCallPolicy {
  double call_limit = kDefaultPluginCallLimit;  // seconds; 0 = no limit
  std::function<void(const std::string& message)> on_overrun;
};
class ScorePrimitives;

// What plugins may query: the map, the collision scene, line of sight.
class PluginHost {
 public:
  // Either a 2-D grid scene or a bare configuration space (bounds only).
  PluginHost(const GridCollisionChecker* grid_scene, std::filesystem::path base_dir, PluginCallPolicy policy = {});
  PluginHost(const CollisionChecker* space, std::filesystem::path base_dir, PluginCallPolicy policy = {});
  ~PluginHost();
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;

  // Stops once a plugin call of this host overran its limit.
  StopToken stop_token() const { return overrun_.token(); }
  // Watches the calls of plugins created with this host (null without a limit).
  PluginWatchdog* watchdog() const { return watchdog_.get(); }

  const taws_host* handle() const { return reinterpret_cast<const taws_host*>(this); }
  static const PluginHost* from_handle(const taws_host* h) { return reinterpret_cast<const PluginHost*>(h); }
  static const taws_host_api* api();

  const std::filesystem::path& base_dir() const { return base_dir_; }
  const GridCollisionChecker* grid_scene() const { return grid_; }
  const CollisionChecker* space() const { return space_; }
  // The occupied-cells mask used for line of sight (2-D scenes).
  const std::vector<std::uint8_t>& sight_mask() const { return sight_; }
  // Line of sight between two world points: no occupied cell on the segment
  // (unknown cells do not block); with `exempt_target`, the cell holding `to`
  // does not count. Exact grid traversal, sped up by stepping through free
  // space with the distance field where it is open.
  bool sight_clear(double x0, double y0, double x1, double y1, bool exempt_target) const;

  // Grids read for plugins (read_grid) live as long as the host.
  struct LoadedGrid;
  const LoadedGrid& keep_grid(std::unique_ptr<LoadedGrid> grid) const;

 private:
  const GridCollisionChecker* grid_ = nullptr;
  const CollisionChecker* space_ = nullptr;
  std::filesystem::path base_dir_;
  std::vector<std::uint8_t> sight_;
  std::vector<float> sight_clearance_;  // per cell, cells of free space around any point of it
  std::vector<double> lower_, upper_;
  StopSource overrun_;
  std::unique_ptr<PluginWatchdog> watchdog_;
  mutable std::mutex grids_mutex_;
  mutable std::vector<std::unique_ptr<LoadedGrid>> grids_;
  friend struct HostApiImpl;
};

// Collects the message a plugin writes through set_error.
class PluginError {
 public:
  taws_error* handle() { return reinterpret_cast<taws_error*>(this); }
  static PluginError* from_handle(taws_error* e) { return reinterpret_cast<PluginError*>(e); }
  void set(std::string message) { message_ = std::move(message); }
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

struct ActivityInstance {
  std::string id;
  std::string name;
  double duration = 0.0;
  std::vector<double> anchor;  // empty when the plugin gives none
};

struct PreferenceInstance {
  std::string id;
  std::string name;
  bool hard = false;
};

// A shape an instance handed over for drawing (plugin.h, taws_shape), as the host keeps it.
struct PluginShape {
  static constexpr std::size_t kNoFunction = static_cast<std::size_t>(-1);
  taws_shape_kind kind = TAWS_SHAPE_POINT;
  std::size_t function = kNoFunction;  // the activity / preference it shows
  // x, y pairs: POINT, LABEL and DISC one, SEGMENT two, POLYGON its vertices.
  std::vector<double> points;
  double radius = 0.0;     // DISC
  std::string text;        // LABEL
  std::uint32_t rgba = 0;  // 0xRRGGBBAA; 0 = the host's colour
};

// Shared parts of an activity or preference plugin instance.
class ScoringPlugin {
 public:
  virtual ~ScoringPlugin();
  const std::string& instance_name() const { return instance_name_; }
  const std::string& template_name() const { return template_name_; }
  std::string library_path() const { return ref_.library->path().string(); }
  // The library's own name (e.g. taws-builtin-ring) and the validated options.
  std::string library_name() const { return ref_.library->name(); }
  const PluginOptions& options() const { return options_; }
  std::size_t function_count() const { return functions_; }
  // out[j * stride + i] for functions [first, first + count) at configuration i
  // of `configs` (configuration-major, `dimension` per configuration): the
  // host's evaluation of the declared primitives when the instance declared
  // them (the same values as its evaluate), else the plugin's evaluate, whose
  // every value is checked. Throws Error naming the library, the instance and
  // the problem.
  void evaluate(std::span<const double> configs, std::size_t dimension, std::size_t first, std::size_t count,
                float* out, std::size_t stride) const;
  // The same through the plugin's own evaluate callback, whether or not it
  // declared primitives (Error when the template has none).
  void evaluate_callback(std::span<const double> configs, std::size_t dimension, std::size_t first, std::size_t count,
                         float* out, std::size_t stride) const;
  bool has_evaluate_callback() const;
  // The host-evaluated primitives the instance declared (plugin.h,
  // taws_score_primitives), checked at creation; null when it declared none.
  const ScorePrimitives* primitives() const { return primitives_.get(); }
  // Seconds spent evaluating this instance's functions so far (all threads).
  double evaluate_seconds() const;
  // What the instance handed over to draw (plugin.h, taws_shapes); empty when nothing.
  const std::vector<PluginShape>& shapes() const { return shapes_; }

 protected:
  ScoringPlugin(PluginTemplateRef ref, std::string instance_name, PluginOptions options);
  void create(const PluginHost& host);
  PluginWatchdog* watchdog() const { return host_ ? host_->watchdog() : nullptr; }
  // After the entries are read: the instance's score_primitives, if the
  // template has the entry. On failure the instance is destroyed and Error
  // names the plugin.
  void read_primitives(const PluginHost& host, taws_score_primitives_fn declare, void (*destroy)(void*),
                       std::vector<std::string> ids, std::vector<bool> hard = {});
  // After read_primitives: the instance's shapes, if the template has the
  // entry. On failure the instance is destroyed and Error names the plugin.
  void read_shapes(taws_shapes_fn declare, void (*destroy)(void*));
  std::string context() const;  // "plugin 'ring' (instance 'doughnuts', /path/libtaws_ring.so)"

  PluginTemplateRef ref_;
  std::string instance_name_;
  std::string template_name_;
  PluginOptions options_;
  const PluginHost* host_ = nullptr;  // the host it was created with, which outlives it
  void* instance_ = nullptr;
  std::size_t functions_ = 0;
  bool activity_ = true;
  mutable std::mutex serial_;  // held around evaluate when the plugin sets TAWS_FLAG_SERIAL
  mutable std::atomic<std::uint64_t> evaluate_ns_{0};
  std::unique_ptr<ScorePrimitives> primitives_;
  std::vector<PluginShape> shapes_;
};

class ActivityPlugin final : public ScoringPlugin {
 public:
  // Validates `options` against the template and creates the instance.
  // `host` must outlive the instance.
  ActivityPlugin(PluginTemplateRef ref, const std::string& instance_name, const Value& options, const PluginHost& host,
                 const std::string& where);
  ~ActivityPlugin() override;
  const std::vector<ActivityInstance>& activities() const { return activities_; }

 private:
  std::vector<ActivityInstance> activities_;
};

class PreferencePlugin final : public ScoringPlugin {
 public:
  PreferencePlugin(PluginTemplateRef ref, const std::string& instance_name, const Value& options,
                   const PluginHost& host, const std::string& where);
  ~PreferencePlugin() override;
  const std::vector<PreferenceInstance>& preferences() const { return preferences_; }

 private:
  std::vector<PreferenceInstance> preferences_;
};

// A collision back end plugin as the engine's CollisionChecker.
class PluginCollisionChecker final : public CollisionChecker {
 public:
  PluginCollisionChecker(PluginTemplateRef ref, const std::string& instance_name, const Value& options,
                         const std::filesystem::path& base_dir, const std::string& where, PluginCallPolicy policy = {});
  // Stops once one of its calls overran the limit.
  StopToken stop_token() const { return host_->stop_token(); }
  ~PluginCollisionChecker() override;

  std::size_t dimension() const override { return bounds_.dimension(); }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const override;
  void check_motions(std::span<const double> from, std::span<const double> to,
                     std::span<std::uint8_t> valid) const override;
  double distance(const double* a, const double* b) const override;
  // The plugin's distances callback over whole batches (Euclidean without one).
  void motion_costs(std::span<const double> from, std::span<const double> to, std::span<const std::uint8_t> valid,
                    std::span<float> cost) const override;
  std::string describe() const override;

 private:
  std::string context() const;
  // One validity callback over `valid.size()` items, in parallel chunks
  // unless the plugin is serial: `prepare(b, e, error)` lays out items
  // b .. e - 1 and returns the call that asks the plugin about them (writing
  // valid[b .. e)); answers other than 0 or 1, a failed status and exceptions
  // escaping the plugin become Errors naming the callback.
  template <class Prepare>
  void run_validity(const char* callback, std::span<std::uint8_t> valid, Prepare&& prepare) const;
  // out[i] = the plugin's cost of from[i] -> to[i] (struct-of-arrays batches
  // of one size): one distances call under the watchdog (and the serial lock
  // when the plugin sets TAWS_FLAG_SERIAL); Error unless every cost is finite
  // and >= 0.
  void call_distances(const taws_batch& from, const taws_batch& to, double* out) const;
  PluginTemplateRef ref_;
  std::string instance_name_;
  PluginOptions options_;
  std::unique_ptr<PluginHost> host_;
  void* instance_ = nullptr;
  Bounds bounds_;
  mutable std::mutex serial_;
};

}  // namespace taws
