#include "support/TestSupport.h"

#include "taws/core/Yaml.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace taws::test {

TempDir::TempDir() {
  const auto base = std::filesystem::temp_directory_path();
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto p = base / ("taws-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (std::filesystem::create_directory(p)) {
      path_ = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Value yaml_value(const std::string& text) {
  return value_from_yaml(YAML::Load(text));
}

std::filesystem::path factory_example_dir() {
  return std::filesystem::path(TAWS_SOURCE_DIR) / "examples" / "factory";
}

void write_pgm(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height,
               const std::vector<std::uint8_t>& pixels) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << width << " " << height << "\n255\n";
  out.write(reinterpret_cast<const char*>(pixels.data()), std::streamsize(pixels.size()));
}

std::filesystem::path robis_dir() {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("TAWS_DATASET_DIR")) candidates.emplace_back(env);
  candidates.emplace_back(TAWS_DATASET_DIR);
  for (const auto& c : candidates) {
    if (std::filesystem::exists(c / "robis" / "maps" / "simple_house.yaml")) return c / "robis";
    if (std::filesystem::exists(c / "maps" / "simple_house.yaml")) return c;
  }
  return {};
}

OccupancyGrid make_grid(std::uint32_t w, std::uint32_t h, double resolution, const std::vector<CellRect>& occupied,
                        Pose2 origin) {
  OccupancyGrid g(w, h, resolution, origin);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) g.set(x, y, CellState::free);
  for (const auto& r : occupied)
    for (std::uint32_t y = r.y0; y < r.y1; ++y)
      for (std::uint32_t x = r.x0; x < r.x1; ++x) g.set(x, y, CellState::occupied);
  return g;
}

std::filesystem::path taws_program() {
  return std::filesystem::path(TAWS_BINARY_DIR) / "engine" / "taws";
}

CommandResult run_command(const std::string& command_line) {
  TempDir dir;
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string full = command_line + " >" + out.string() + " 2>" + err.string();
  const int raw = std::system(full.c_str());
  CommandResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace taws::test
