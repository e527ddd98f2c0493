#pragma once
// The one collision interface: validity of batches of configurations and of
// straight motions between them, in any dimension. The roadmap builders only
// ever see this interface; Embree 2-D / 3-D scenes, plugins and the OMPL bridge
// implement it.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace taws {

struct Bounds {
  std::vector<double> lower;
  std::vector<double> upper;
  std::size_t dimension() const { return lower.size(); }
  bool contains(const double* q) const;
};

class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;

  virtual std::size_t dimension() const = 0;
  // Box from which configurations are sampled.
  virtual const Bounds& bounds() const = 0;

  // Configurations are stored configuration-major: configs[i * dimension() + d].
  // valid.size() is the batch size. Implementations are thread-safe and may
  // parallelise large batches internally.
  virtual void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const = 0;
  // A motion is valid when the straight path from `from[i]` to `to[i]`,
  // endpoints included, is valid.
  virtual void check_motions(std::span<const double> from, std::span<const double> to,
                             std::span<std::uint8_t> valid) const = 0;

  // Motions per check_motions call this back end handles best; 0: any (the
  // caller picks). A GPU back end asks for large batches: every call pays a
  // transfer and a launch.
  virtual std::size_t preferred_motion_batch() const { return 0; }

  // Cost of the straight motion (Euclidean unless a back end says otherwise).
  virtual double distance(const double* a, const double* b) const;
  // cost[i] = distance(from[i], to[i]) for every motion with valid[i] set (the
  // others are left as they are). Batched like the checks: a back end with a
  // fixed metric computes it without a call per motion.
  virtual void motion_costs(std::span<const double> from, std::span<const double> to,
                            std::span<const std::uint8_t> valid, std::span<float> cost) const;

  virtual std::string describe() const = 0;

  bool point_valid(const double* q) const;
  bool motion_valid(const double* a, const double* b) const;
};

// Inline: the batched motion costs of the back ends call it for every motion.
inline double euclidean_distance(const double* a, const double* b, std::size_t dim) {
  double s = 0.0;
  for (std::size_t d = 0; d < dim; ++d) {
    const double t = a[d] - b[d];
    s += t * t;
  }
  return std::sqrt(s);
}

}  // namespace taws
