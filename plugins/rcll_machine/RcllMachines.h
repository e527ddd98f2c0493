#pragma once
// RoboCup Logistics League machines: rectangles with an input side and an
// output side (the two long sides), and the small area in front of each side
// from which the robot can put a work-piece (input) or pick one (output).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace taws_builtin {

struct RcllMachine {
  std::string name;
  std::string type;  // BS, CS, RS, DS, SS (informational)
  double x = 0.0, y = 0.0, yaw = 0.0;
  double width = 0.7;   // long side, along the machine's x axis
  double depth = 0.35;  // short side, along its y axis
  int input_sign = +1;  // input on the machine's +y (1) or -y (-1) side; output opposite
};

// Where the robot's centre may stand in front of one side.
struct DockingArea {
  double reach = 0.5;              // furthest distance from the side's face
  double standoff_min = 0.15;      // nearest distance from the side's face
  double lateral_tolerance = 0.2;  // off the side's centre line, either way
};

// One side of one machine in world coordinates.
struct MachineSide {
  double cx = 0.0, cy = 0.0;  // centre point of the side's face
  double nx = 0.0, ny = 0.0;  // outward unit normal
  double tx = 0.0, ty = 0.0;  // unit tangent along the face

  static MachineSide of(const RcllMachine& m, bool input) {
    const double c = std::cos(m.yaw), s = std::sin(m.yaw);
    const int sign = input ? m.input_sign : -m.input_sign;
    MachineSide side;
    // The machine's +y axis in the world is (-s, c).
    side.nx = -s * sign;
    side.ny = c * sign;
    side.tx = c;
    side.ty = s;
    side.cx = m.x + 0.5 * m.depth * side.nx;
    side.cy = m.y + 0.5 * m.depth * side.ny;
    return side;
  }

  // True when the robot at (x, y) stands in `area` in front of this side.
  bool in_front(double x, double y, const DockingArea& area) const {
    const double dx = x - cx, dy = y - cy;
    const double ahead = nx * dx + ny * dy;
    const double lateral = tx * dx + ty * dy;
    return ahead >= area.standoff_min && ahead <= area.reach && std::abs(lateral) <= area.lateral_tolerance;
  }
};

}  // namespace taws_builtin
