#include "PerfSupport.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace taws::perf {

std::filesystem::path house_map_path() {
  std::filesystem::path base = TAWS_DATASET_DIR;
  if (const char* env = std::getenv("TAWS_DATASET_DIR")) base = env;
  for (const auto& p : {base / "robis" / "maps" / "simple_house.yaml", base / "maps" / "simple_house.yaml"}) {
    if (std::filesystem::exists(p)) return p;
  }
  return {};
}

std::size_t peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream ss(line.substr(6));
      std::size_t kb = 0;
      ss >> kb;
      return kb * 1024;
    }
  }
  return 0;
}

}  // namespace taws::perf
