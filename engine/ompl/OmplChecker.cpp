#include "taws/ompl/OmplChecker.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>

#include "taws/core/Error.h"

namespace taws {

namespace ob = ompl::base;

namespace {

void append_bounds(const ob::StateSpace& space, Bounds& out) {
  if (space.isCompound()) {
    const auto& compound = static_cast<const ob::CompoundStateSpace&>(space);
    for (unsigned i = 0; i < compound.getSubspaceCount(); ++i) append_bounds(*compound.getSubspace(i), out);
    return;
  }
  if (const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(&space)) {
    const ob::RealVectorBounds& b = rv->getBounds();
    out.lower.insert(out.lower.end(), b.low.begin(), b.low.end());
    out.upper.insert(out.upper.end(), b.high.begin(), b.high.end());
    return;
  }
  if (dynamic_cast<const ob::SO2StateSpace*>(&space)) {
    // SO2StateSpace::satisfiesBounds accepts exactly [-pi, pi].
    out.lower.push_back(-std::numbers::pi);
    out.upper.push_back(std::numbers::pi);
    return;
  }
  throw Error("ompl bounds: subspace '" + space.getName() +
              "' is neither real-vector nor SO(2); pass explicit sampling bounds");
}

// One batch's scratch: two states and a reals buffer (copyFromReals takes a vector).
class Scratch {
 public:
  explicit Scratch(const ob::SpaceInformation& si, std::size_t dim)
      : si_(si), a_(si.allocState()), b_(si.allocState()), reals_(dim) {}
  ~Scratch() {
    si_.freeState(a_);
    si_.freeState(b_);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  ob::State* load_a(const double* q) { return load(q, a_); }
  ob::State* load_b(const double* q) { return load(q, b_); }

 private:
  ob::State* load(const double* q, ob::State* s) {
    std::copy_n(q, reals_.size(), reals_.begin());
    si_.getStateSpace()->copyFromReals(s, reals_);
    return s;
  }
  const ob::SpaceInformation& si_;
  ob::State* a_;
  ob::State* b_;
  std::vector<double> reals_;
};

// Out-of-bounds states are invalid, as for OMPL's own planners (and SO(2)
// values outside [-pi, pi] would break its distance and interpolation).
bool state_valid(const ob::SpaceInformation& si, const ob::State* s) {
  return si.satisfiesBounds(s) && si.isValid(s);
}

}  // namespace

Bounds ompl_space_bounds(const ob::StateSpace& space) {
  Bounds b;
  append_bounds(space, b);
  if (b.dimension() != space.getValueLocations().size()) {
    throw Error("ompl bounds: space '" + space.getName() + "' has " + std::to_string(space.getValueLocations().size()) +
                " reals but its subspaces bound " + std::to_string(b.dimension()));
  }
  return b;
}

void to_ompl_state(const ob::StateSpace& space, std::span<const double> reals, ob::State* out) {
  space.copyFromReals(out, std::vector<double>(reals.begin(), reals.end()));
}

std::vector<double> from_ompl_state(const ob::StateSpace& space, const ob::State* state) {
  std::vector<double> reals;
  space.copyToReals(reals, state);
  return reals;
}

OmplCollisionChecker::OmplCollisionChecker(ob::SpaceInformationPtr si, OmplCheckerOptions options)
    : si_(std::move(si)), options_(std::move(options)) {
  if (!si_) throw Error("ompl checker: space information is null");
  // The value locations behind copyToReals and the motion validator exist only after setup.
  if (!si_->isSetup()) si_->setup();
  dim_ = si_->getStateSpace()->getValueLocations().size();
  if (dim_ == 0) throw Error("ompl checker: space '" + si_->getStateSpace()->getName() + "' has no real values");
  if (options_.bounds.lower.empty() && options_.bounds.upper.empty()) {
    bounds_ = ompl_space_bounds(*si_->getStateSpace());
  } else {
    bounds_ = options_.bounds;
    if (bounds_.lower.size() != dim_ || bounds_.upper.size() != dim_) {
      throw Error("ompl checker: bounds: expected " + std::to_string(dim_) + " lower and upper values");
    }
  }
  for (std::size_t d = 0; d < dim_; ++d) {
    if (!std::isfinite(bounds_.lower[d]) || !std::isfinite(bounds_.upper[d]) || bounds_.lower[d] > bounds_.upper[d]) {
      throw Error("ompl checker: bounds: coordinate " + std::to_string(d) + " needs finite lower <= upper");
    }
  }
}

void OmplCollisionChecker::check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (configs.size() != n * dim_) throw Error("ompl checker: check_points: configs and valid sizes disagree");
  const auto run = [&](std::size_t begin, std::size_t end) {
    Scratch scratch(*si_, dim_);
    for (std::size_t i = begin; i < end; ++i) valid[i] = state_valid(*si_, scratch.load_a(configs.data() + i * dim_));
  };
  if (!options_.thread_safe) {
    std::lock_guard lock(mutex_);
    return run(0, n);
  }
  if (n < kParallelPointGrain) return run(0, n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParallelPointGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { run(r.begin(), r.end()); });
}

void OmplCollisionChecker::check_motions(std::span<const double> from, std::span<const double> to,
                                         std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (from.size() != n * dim_ || to.size() != n * dim_) {
    throw Error("ompl checker: check_motions: from, to and valid sizes disagree");
  }
  const auto run = [&](std::size_t begin, std::size_t end) {
    Scratch scratch(*si_, dim_);
    for (std::size_t i = begin; i < end; ++i) {
      const ob::State* a = scratch.load_a(from.data() + i * dim_);
      const ob::State* b = scratch.load_b(to.data() + i * dim_);
      // DiscreteMotionValidator assumes the first state valid; the interface includes it.
      valid[i] = state_valid(*si_, a) && si_->satisfiesBounds(b) && si_->checkMotion(a, b);
    }
  };
  if (!options_.thread_safe) {
    std::lock_guard lock(mutex_);
    return run(0, n);
  }
  if (n < kParallelMotionGrain) return run(0, n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParallelMotionGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { run(r.begin(), r.end()); });
}

double OmplCollisionChecker::distance(const double* a, const double* b) const {
  // State-space distances are pure functions of the states: no lock needed.
  Scratch scratch(*si_, dim_);
  return si_->distance(scratch.load_a(a), scratch.load_b(b));
}

std::string OmplCollisionChecker::describe() const {
  return "ompl space '" + si_->getStateSpace()->getName() + "' (" + std::to_string(dim_) + " reals, " +
         (options_.thread_safe ? "parallel" : "serial") + " validity)";
}

}  // namespace taws
