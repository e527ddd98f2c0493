// ROSPlan waypoint files (YAML and the older text form).
#include "fuzz/FuzzSupport.h"
#include "taws/pddl/WaypointFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  fuzz::expect_clean([&] {
    const WaypointFile f = parse_waypoint_file(fuzz::bytes(data, size), "fuzz/waypoints.yaml");
    // What is accepted must write back and read back.
    parse_waypoint_file(write_waypoint_file(f, WaypointFormat::yaml), "fuzz/rewritten.yaml");
  });
  return 0;
}
