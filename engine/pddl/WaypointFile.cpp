#include "taws/pddl/WaypointFile.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <set>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Parse.h"

namespace taws {

namespace {

constexpr const char* kFrameKey = "waypoint_frameid";
constexpr std::size_t kMinPose = 2;

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

// "name [a, b, c]" (the older text form); false when the line is not one.
bool text_line(std::string_view line, RosWaypoint& out, std::string& error) {
  std::string_view s = trim(line);
  std::size_t i = 0;
  while (i < s.size() && is_name_char(s[i])) ++i;
  if (i == 0) return false;
  std::string_view rest = trim(s.substr(i));
  if (rest.size() < 2 || rest.front() != '[' || rest.back() != ']') return false;
  out.name = std::string(s.substr(0, i));
  out.pose.clear();
  std::string_view inside = rest.substr(1, rest.size() - 2);
  while (!trim(inside).empty()) {
    const std::size_t comma = inside.find(',');
    const std::string part(trim(inside.substr(0, comma)));
    const std::optional<double> v = parse_finite(part);
    if (!v) {
      error = "expected numbers [x, y, theta], got '" + part + "'";
      return true;
    }
    out.pose.push_back(*v);
    if (comma == std::string_view::npos) break;
    inside.remove_prefix(comma + 1);
  }
  return true;
}

std::string number(double v) {
  std::string s = format_double(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // "0.0", as ROSPlan writes it
  return s;
}

void check_pose(const RosWaypoint& w, const std::string& name, std::set<std::string>& seen) {
  if (w.pose.size() < kMinPose)
    fail(name, w.name, "expected [x, y, theta], got " + std::to_string(w.pose.size()) + " numbers");
  if (!seen.insert(w.name).second) fail(name, w.name, "waypoint listed twice");
}

}  // namespace

WaypointFile parse_waypoint_file(const std::string& text, const std::string& name) {
  WaypointFile out;
  std::set<std::string> seen;
  // The text form when every meaningful line is "name [...]".
  bool any = false, all_text = true;
  std::vector<RosWaypoint> lines;
  std::size_t pos = 0, line_no = 0;
  while (pos <= text.size() && all_text) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
    ++line_no;
    pos = end + 1;
    if (line.empty() || line.front() == '#') continue;
    any = true;
    RosWaypoint w;
    std::string error;
    if (!text_line(line, w, error)) {
      all_text = false;
      break;
    }
    if (!error.empty()) fail(name, "line " + std::to_string(line_no), error);
    lines.push_back(std::move(w));
  }
  if (!any) fail(name, "", "no waypoints (expected 'wp0: [x, y, theta]' lines)");
  if (all_text) {
    for (auto& w : lines) check_pose(w, name, seen);
    out.waypoints = std::move(lines);
    return out;
  }

  YAML::Node root;
  try {
    root = YAML::Load(text);  // a repeated waypoint is refused below, by name ("waypoint listed twice")
  } catch (const YAML::Exception& e) {
    fail(name, "", "invalid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) fail(name, "", "expected a mapping of waypoints (wp0: [x, y, theta])");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == kFrameKey) {
      if (!kv.second.IsScalar()) fail(name, key, "expected a frame name (e.g. map)");
      out.frame_id = kv.second.Scalar();
      continue;
    }
    if (!kv.second.IsSequence()) fail(name, key, "expected [x, y, theta]");
    RosWaypoint w;
    w.name = key;
    for (std::size_t i = 0; i < kv.second.size(); ++i) {
      const YAML::Node n = kv.second[i];
      const std::string s = n.IsScalar() ? n.Scalar() : "";
      const std::optional<double> v = parse_finite(s);
      if (!v) fail(name, key, "expected numbers [x, y, theta], got '" + s + "'");
      w.pose.push_back(*v);
    }
    check_pose(w, name, seen);
    out.waypoints.push_back(std::move(w));
  }
  if (out.waypoints.empty()) fail(name, "", "no waypoints (expected 'wp0: [x, y, theta]' entries)");
  return out;
}

WaypointFile load_waypoint_file(const std::filesystem::path& path) {
  return parse_waypoint_file(read_file(path, input_limit::yaml), path.string());
}

std::string write_waypoint_file(const WaypointFile& file, WaypointFormat format) {
  std::string out;
  for (const RosWaypoint& w : file.waypoints) {
    out += w.name + (format == WaypointFormat::yaml ? ": [" : " [");
    for (std::size_t i = 0; i < w.pose.size(); ++i) out += (i ? ", " : "") + number(w.pose[i]);
    out += "]\n";
  }
  if (format == WaypointFormat::yaml) out += std::string(kFrameKey) + ": " + file.frame_id + "\n";
  return out;
}

}  // namespace taws
