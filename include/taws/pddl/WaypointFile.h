#pragma once
// ROSPlan waypoint files, both forms:
//  - YAML (rosplan_demos, ROSPlan's roadmap server):  wp0: [6.61, 5.41, 0.0]
//    with an optional `waypoint_frameid: map`;
//  - the older text form, one per line:                wp0 [6.61, 5.41, 0.0]
// Each waypoint is a name and a pose [x, y, theta] (more numbers are kept for
// n-D configuration spaces).
#include <filesystem>
#include <string>
#include <vector>

namespace taws {

struct RosWaypoint {
  std::string name;
  std::vector<double> pose;  // x, y, theta (at least x, y)
};

struct WaypointFile {
  std::string frame_id = "map";
  std::vector<RosWaypoint> waypoints;  // in file order
};

enum class WaypointFormat { yaml, text };

// Detects the form; throws Error("NAME: FIELD: ...") naming the waypoint or line.
WaypointFile parse_waypoint_file(const std::string& text, const std::string& name);
WaypointFile load_waypoint_file(const std::filesystem::path& path);

// The text of a waypoint file; shortest numbers that read back the same.
std::string write_waypoint_file(const WaypointFile& file, WaypointFormat format = WaypointFormat::yaml);

}  // namespace taws
