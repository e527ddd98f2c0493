#include "bench/TinyDataset.h"

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "support/TestSupport.h"
#include "taws/bench/BenchReport.h"

namespace taws::test {

namespace {

constexpr double kResolution = 0.05;
constexpr std::uint32_t kWidth = 180, kHeight = 140;  // 9 m x 7 m
constexpr std::uint8_t kFree = 254, kOccupied = 0;

struct Doughnut {
  double x, y;
};

// Per variant, four doughnuts; a problem with NN doughnuts uses the first NN.
const Doughnut kDoughnuts[kTinyVariants][4] = {
    {{2.0, 2.0}, {7.5, 1.5}, {2.5, 5.4}, {7.4, 4.0}},
    {{1.8, 5.0}, {6.0, 1.6}, {3.0, 1.5}, {7.8, 5.8}},
};

std::string objects_yaml(int nn, int variant) {
  std::string y = "bananas: []\ndoughnuts:\n";
  for (int i = 0; i < nn; ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "- name: dougnut_%d\n  radius: 1.3\n  std_dev: 0.3\n  type: doughnut\n  x: %.2f\n  y: %.2f\n", i + 1,
                  kDoughnuts[variant][i].x, kDoughnuts[variant][i].y);
    y += buf;
  }
  return y;
}

// The ROB-IS problem shape: NN <= 3 one order of all; NN >= 4 four orders of NN/4.
std::string problem_pddl(int nn) {
  const int orders = nn <= 3 ? 1 : 4;
  const int per = nn <= 3 ? nn : nn / 4;
  std::string p = "(define (problem task)\n(:domain turtlebot_demo)\n(:objects\n    kenny - robot\n   ";
  for (int o = 0; o < orders; ++o) p += " order_" + std::to_string(o);
  p += " - order\n)\n(:init\n";
  int d = 1;
  for (int o = 0; o < orders; ++o) {
    p += "    (= (order_complete order_" + std::to_string(o) + ") 0)\n";
    for (int i = 0; i < per; ++i, ++d)
      p += "    (part_of dougnut_" + std::to_string(d) + " order_" + std::to_string(o) + ")\n";
  }
  for (int i = 1; i <= nn; ++i) p += "    (not_inspected dougnut_" + std::to_string(i) + ")\n";
  p += ")\n(:goal (and\n    (>= (order_complete order_0) " + std::to_string(per) + ")\n))\n)\n";
  return p;
}

}  // namespace

void write_tiny_dataset(const std::filesystem::path& dir) {
  for (const char* sub : {"maps", "object_config", "pddl_problems", "prefs"})
    std::filesystem::create_directories(dir / sub);
  // Rows top first: row r holds cells with y = (kHeight - 1 - r) * resolution.
  std::vector<std::uint8_t> pixels(std::size_t(kWidth) * kHeight, kFree);
  const auto set = [&](std::uint32_t x, std::uint32_t y) {
    pixels[std::size_t(kHeight - 1 - y) * kWidth + x] = kOccupied;
  };
  for (std::uint32_t y = 0; y < kHeight; ++y)
    for (std::uint32_t x = 0; x < kWidth; ++x) {
      const bool border = x < 2 || y < 2 || x >= kWidth - 2 || y >= kHeight - 2;
      // The dividing wall at x = 4.5 m with a doorway for 3.0 m < y < 4.2 m.
      const bool wall = x >= 89 && x <= 91 && !(y >= 60 && y < 84);
      if (border || wall) set(x, y);
    }
  write_pgm(dir / "maps" / "simple_house.pgm", kWidth, kHeight, pixels);
  write_text(dir / "maps" / "simple_house.yaml",
             "image: simple_house.pgm\nresolution: 0.050000\norigin: [0.000000, 0.000000, 0.000000]\nnegate: 0\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  for (int variant = 0; variant < kTinyVariants; ++variant) {
    for (int nn : {1, 2, 4}) {
      char stem[64];
      std::snprintf(stem, sizeof stem, "simple_house_%02ddoughnuts_variant%02d", nn, variant);
      write_text(dir / "object_config" / (std::string(stem) + ".yaml"), objects_yaml(nn, variant));
      write_text(dir / "pddl_problems" / ("problem_1goal_" + std::string(stem) + ".yaml.pddl"), problem_pddl(nn));
    }
  }
  // A hard region over the top of dougnut_1's ring (variant 0) and a soft one
  // over the ring of dougnut_2, next to the start.
  write_text(dir / "prefs" / "prefs_test.yaml",
             "hard_prefs:\n- name: first_aid\n  radius: 0.3\n  std_dev: 0.25\n  type: doughnut\n  x: 2.0\n  y: 3.3\n"
             "soft_prefs:\n- name: desk\n  radius: 0.5\n  std_dev: 0.35\n  type: doughnut\n  x: 7.5\n  y: 2.8\n");
  write_text(dir / "prefs" / "prefs_test_hard.yaml",
             "hard_prefs:\n- name: first_aid\n  radius: 0.3\n  std_dev: 0.25\n  type: doughnut\n  x: 2.0\n  y: 3.3\n");
}

std::string timeless_tables(const std::filesystem::path& db) {
  const Tables t = build_tables({load_sweep(db)}, {});
  const std::string name = db.filename().string();
  std::string out;
  for (const std::string* csv : {&t.table1_csv, &t.table2_csv, &t.gap_csv}) {
    std::istringstream in(*csv);
    for (std::string line; std::getline(in, line);) {
      if (line.find(",time,") != std::string::npos || line.find(",time_first,") != std::string::npos ||
          line.find(",time_best,") != std::string::npos)
        continue;
      if (line.rfind(name + ",", 0) == 0) line = "DB" + line.substr(name.size());
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace taws::test
