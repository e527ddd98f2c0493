#pragma once
// A planar serial arm of K revolute joints among circular obstacles, as an
// n-D configuration space (q = K relative joint angles, radians).
//
// Forward kinematics: joint 0 sits at the base; link k leaves joint k at the
// absolute angle theta_k = q_0 + ... + q_k (q = 0 points every link along +x)
// and has length l_k. Links are capsules of radius `link_radius`.
//
// A configuration is valid when it is inside the joint limits, no link is
// closer than obstacle radius + link_radius to an obstacle's centre, and (with
// self-collision) no two non-adjacent links are closer than 2 * link_radius
// (or cross). Distances are exact segment-circle / segment-segment distances.
//
// NOTE: motion validity is a discretised check: the straight joint-space
// motion is tested at both endpoints and at evenly spaced configurations no
// more than `resolution` radians apart in any joint (coarse to fine). A
// collision thinner than that can be missed, as in OMPL's discrete motion
// validator.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace taws_builtin {

struct Circle {
  double x = 0.0, y = 0.0, radius = 0.0;
};

struct PlanarArmParams {
  double base_x = 0.0, base_y = 0.0;
  std::vector<double> lengths;       // K links, each > 0
  std::vector<double> lower, upper;  // K joint limits
  std::vector<Circle> obstacles;
  bool self_collision = true;
  double link_radius = 0.02;
  double resolution = 0.02;  // radians, largest joint change between checked configurations
};

class PlanarArm {
 public:
  static constexpr std::size_t kMaxLinks = 32;

  // `params` must already be validated (sizes, positive lengths, lower < upper).
  explicit PlanarArm(PlanarArmParams params);

  std::size_t links() const { return p_.lengths.size(); }
  const PlanarArmParams& params() const { return p_; }

  // Joint positions: (px[0], py[0]) = base, (px[k+1], py[k+1]) = end of link k.
  void forward(const double* q, double* px, double* py) const;
  bool within_limits(const double* q) const;
  bool config_valid(const double* q) const;
  bool motion_valid(const double* from, const double* to) const;

 private:
  bool collides(const double* px, const double* py) const;

  PlanarArmParams p_;
  double self_clearance_sq_ = 0.0;
  std::vector<double> obstacle_clearance_sq_;  // (radius + link_radius)^2
};

}  // namespace taws_builtin
