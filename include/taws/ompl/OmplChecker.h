#pragma once
// The OMPL bridge, collision side: any ompl::base::SpaceInformation (its state
// space, distance, interpolation, StateValidityChecker and MotionValidator) as
// the configuration space and collision back end of the roadmap builders, so
// that robots already described for OMPL (MoveIt, OMPL.app) need no rewrite.
//
// A configuration is the flat vector of the state's reals, in the order of the
// space's copyToReals / copyFromReals (SE(2): x, y, yaw; compound spaces: their
// subspaces in order).
//
// Point validity: inside the space's bounds and si->isValid. Motion validity:
// both endpoints valid and si->checkMotion, i.e. the SpaceInformation's motion
// validator along the space's own interpolation (SO(2) takes the short way
// round), not along the straight line in coordinates. Distance: si->distance,
// so a roadmap built through this checker has OMPL distances as edge weights.
//
// What stays Euclidean in coordinates: the builders sample uniformly in the box
// from bounds(), steer straight in coordinates (expansion) and pick neighbours
// by Euclidean coordinate distance. Samples and steered points stay inside the
// box, so an SO(2) coordinate stays in [-pi, pi] as OMPL expects; neighbours
// across the +-pi seam are merely not found as near. Spaces whose reals are
// constrained (SO(3) quaternions) are not box-samplable (nearly every sample
// fails the bounds check); ompl_space_bounds refuses them.
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>

#include "taws/collision/CollisionChecker.h"

namespace taws {

struct OmplCheckerOptions {
  // Sampling box in the flat reals; left empty, taken from the space: the
  // RealVectorBounds of real-vector parts and [-pi, pi] for SO(2) parts.
  Bounds bounds;
  // OMPL validity checkers are not guaranteed thread-safe, so by default every
  // OMPL call is serialised under one mutex. Set this when the validity checker
  // and motion validator may run concurrently; batches are then split over TBB
  // threads. (OMPL's DiscreteMotionValidator then updates its valid/invalid
  // statistics counters without synchronisation; the answers are unaffected.)
  bool thread_safe = false;
};

class OmplCollisionChecker final : public CollisionChecker {
 public:
  // Batches smaller than this run on the calling thread (thread-safe mode only).
  static constexpr std::size_t kParallelPointGrain = 256;
  static constexpr std::size_t kParallelMotionGrain = 16;

  // Calls si->setup() when it has not been called yet. Throws Error when the
  // space has no reals, the explicit bounds do not match it, or bounds are not
  // given and cannot be derived from the space.
  explicit OmplCollisionChecker(ompl::base::SpaceInformationPtr si, OmplCheckerOptions options = {});

  std::size_t dimension() const override { return dim_; }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const override;
  void check_motions(std::span<const double> from, std::span<const double> to,
                     std::span<std::uint8_t> valid) const override;
  // si->distance of the two states.
  double distance(const double* a, const double* b) const override;
  std::string describe() const override;

  const ompl::base::SpaceInformationPtr& space_information() const { return si_; }
  bool thread_safe() const { return options_.thread_safe; }

 private:
  ompl::base::SpaceInformationPtr si_;
  OmplCheckerOptions options_;
  std::size_t dim_ = 0;
  Bounds bounds_;
  mutable std::mutex mutex_;  // serialises OMPL calls unless options_.thread_safe
};

// The sampling box the space itself defines (see OmplCheckerOptions::bounds);
// throws Error naming the first subspace it cannot bound. The space must be set up.
Bounds ompl_space_bounds(const ompl::base::StateSpace& space);

// Flat reals <-> OMPL state, through the space's copyToReals / copyFromReals.
void to_ompl_state(const ompl::base::StateSpace& space, std::span<const double> reals, ompl::base::State* out);
std::vector<double> from_ompl_state(const ompl::base::StateSpace& space, const ompl::base::State* state);

}  // namespace taws
