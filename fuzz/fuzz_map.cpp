// The ROS map reader: map_server YAML metadata and the PGM image it names.
// Input: YAML text, a NUL byte, then the PGM bytes.
#include "fuzz/FuzzSupport.h"
#include "taws/map/MapIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  const std::vector<std::string> parts = fuzz::split_parts(data, size, 2);
  fuzz::expect_clean([&] {
    RosMap map = parse_ros_map_yaml(parts[0], "fuzz/map.yaml");
    apply_map_image(map, parse_pgm(parts[1], "fuzz/map.pgm"));
  });
  // The image reader on its own sees every input, not just those after valid YAML.
  fuzz::expect_clean([&] { parse_pgm(parts[1].empty() ? parts[0] : parts[1], "fuzz/map.pgm"); });
  return 0;
}
