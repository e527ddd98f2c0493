#include <gtest/gtest.h>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

using test::TempDir;
using test::write_pgm;
using test::write_text;

std::string yaml_for(const std::string& image, const std::string& extra = "") {
  return "image: " + image + "\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n" +
         "free_thresh: 0.196\n" + extra;
}

// A 3 x 2 image: top row black, white, grey(205); bottom row white, white, 100.
const std::vector<std::uint8_t> kPixels = {0, 254, 205, 254, 254, 100};

TEST(MapIO, ImageRowZeroIsTheTopOfTheMap) {
  TempDir dir;
  write_pgm(dir / "m.pgm", 3, 2, kPixels);
  write_text(dir / "m.yaml", yaml_for("m.pgm"));
  const RosMap m = load_ros_map(dir / "m.yaml");
  ASSERT_EQ(m.grid.width(), 3u);
  ASSERT_EQ(m.grid.height(), 2u);
  EXPECT_EQ(m.grid.state(0, 1), CellState::occupied);  // top-left pixel
  EXPECT_EQ(m.grid.state(1, 1), CellState::free);
  EXPECT_EQ(m.grid.state(2, 1), CellState::unknown);
  EXPECT_EQ(m.grid.state(0, 0), CellState::free);
  EXPECT_EQ(m.grid.state(2, 0), CellState::unknown);  // occ = 155/255 = 0.61: neither free nor occupied
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(m.grid.origin().x, 1.0);
  EXPECT_DOUBLE_EQ(m.grid.origin().y, 2.0);
}

TEST(MapIO, ThresholdsAreStrictAsInMapServer) {
  // occ = (255 - p) / 255: p = 89 gives 0.651 (occupied), p = 90 gives 0.647 (unknown),
  // p = 205 gives 0.196 (not below free_thresh 0.196 -> unknown), p = 206 gives 0.192 (free).
  TempDir dir;
  write_pgm(dir / "t.pgm", 4, 1, {89, 90, 205, 206});
  write_text(dir / "t.yaml", yaml_for("t.pgm"));
  const RosMap m = load_ros_map(dir / "t.yaml");
  EXPECT_EQ(m.grid.state(0, 0), CellState::occupied);
  EXPECT_EQ(m.grid.state(1, 0), CellState::unknown);
  EXPECT_EQ(m.grid.state(2, 0), CellState::unknown);
  EXPECT_EQ(m.grid.state(3, 0), CellState::free);
}

TEST(MapIO, NegateSwapsBlackAndWhite) {
  TempDir dir;
  write_pgm(dir / "n.pgm", 2, 1, {0, 255});
  write_text(dir / "n.yaml",
             "image: n.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RosMap m = load_ros_map(dir / "n.yaml");
  EXPECT_TRUE(m.negate);
  EXPECT_EQ(m.grid.state(0, 0), CellState::free);
  EXPECT_EQ(m.grid.state(1, 0), CellState::occupied);
}

TEST(MapIO, ScaleModeKeepsIntermediateValuesAsNotFree) {
  TempDir dir;
  write_pgm(dir / "s.pgm", 3, 1, {0, 150, 255});
  write_text(dir / "s.yaml", yaml_for("s.pgm", "mode: scale\n"));
  const RosMap m = load_ros_map(dir / "s.yaml");
  EXPECT_EQ(m.mode, MapMode::scale);
  EXPECT_EQ(m.grid.state(0, 0), CellState::occupied);
  EXPECT_EQ(m.grid.state(1, 0), CellState::unknown);
  // occ = 105/255 = 0.4118; value = 1 + 98 * (0.4118 - 0.196) / (0.65 - 0.196) = 47
  EXPECT_EQ(m.grid.value(1, 0), 47);
  EXPECT_EQ(m.grid.state(2, 0), CellState::free);
}

TEST(MapIO, RawModeStoresThePixelValue) {
  TempDir dir;
  write_pgm(dir / "r.pgm", 4, 1, {0, 50, 100, 255});
  write_text(dir / "r.yaml", yaml_for("r.pgm", "mode: raw\n"));
  const RosMap m = load_ros_map(dir / "r.yaml");
  EXPECT_EQ(m.grid.value(0, 0), 0);
  EXPECT_EQ(m.grid.value(1, 0), 50);
  EXPECT_EQ(m.grid.value(2, 0), 100);
  EXPECT_EQ(m.grid.value(3, 0), -1);
  EXPECT_EQ(m.grid.state(0, 0), CellState::free);
  EXPECT_EQ(m.grid.state(1, 0), CellState::unknown);
  EXPECT_EQ(m.grid.state(2, 0), CellState::occupied);
  EXPECT_EQ(m.grid.state(3, 0), CellState::unknown);
}

TEST(MapIO, ReadsTextPgmAndSixteenBitPgm) {
  TempDir dir;
  write_text(dir / "a.pgm", "P2\n# comment\n2 1\n255\n0 254\n");
  write_text(dir / "a.yaml", yaml_for("a.pgm"));
  const RosMap a = load_ros_map(dir / "a.yaml");
  EXPECT_EQ(a.grid.state(0, 0), CellState::occupied);
  EXPECT_EQ(a.grid.state(1, 0), CellState::free);
  std::string wide = "P5\n2 1\n65535\n";
  wide += std::string("\x00\x00\xff\xff", 4);
  write_text(dir / "w.pgm", wide);
  write_text(dir / "w.yaml", yaml_for("w.pgm"));
  const RosMap w = load_ros_map(dir / "w.yaml");
  EXPECT_EQ(w.grid.state(0, 0), CellState::occupied);
  EXPECT_EQ(w.grid.state(1, 0), CellState::free);
}

TEST(MapIO, ImagePathIsRelativeToTheYamlFile) {
  TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  write_pgm(dir / "sub" / "img.pgm", 1, 1, {254});
  write_text(dir / "sub" / "m.yaml", yaml_for("img.pgm"));
  EXPECT_EQ(load_ros_map(dir / "sub" / "m.yaml").grid.state(0, 0), CellState::free);
}

TEST(MapIO, SaveAndLoadRoundTrip) {
  TempDir dir;
  OccupancyGrid g = test::make_grid(7, 5, 0.05, {{1, 1, 3, 2}}, {-1.5, 2.25, 0.0});
  g.set(6, 4, CellState::unknown);
  save_ros_map(g, dir / "out.yaml");
  const RosMap m = load_ros_map(dir / "out.yaml");
  EXPECT_EQ(m.grid.states(), g.states());
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(m.grid.origin().x, -1.5);
  EXPECT_DOUBLE_EQ(m.grid.origin().y, 2.25);
}

void expect_error(const std::filesystem::path& yaml, const std::string& needle) {
  try {
    load_ros_map(yaml);
    FAIL() << "expected an error mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(MapIO, BadInputGivesOneLineErrorsNamingFileAndField) {
  TempDir dir;
  write_pgm(dir / "ok.pgm", 2, 2, {0, 0, 254, 254});
  expect_error(dir / "absent.yaml", "absent.yaml: file not found");
  write_text(dir / "noimage.yaml", "resolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error(dir / "noimage.yaml", "image");
  write_text(dir / "nores.yaml", "image: ok.pgm\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error(dir / "nores.yaml", "resolution");
  write_text(dir / "negres.yaml",
             "image: ok.pgm\nresolution: -0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error(dir / "negres.yaml", "resolution: expected a positive");
  write_text(dir / "zerores.yaml",
             "image: ok.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error(dir / "zerores.yaml", "resolution");
  write_text(dir / "origin.yaml",
             "image: ok.pgm\nresolution: 0.05\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  expect_error(dir / "origin.yaml", "origin");
  write_text(dir / "mode.yaml", yaml_for("ok.pgm", "mode: binary\n"));
  expect_error(dir / "mode.yaml", "mode");
  write_text(dir / "thresh.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: 0.196\n");
  expect_error(dir / "thresh.yaml", "occupied_thresh");
  write_text(dir / "bad.yaml", "image: [unclosed\n");
  expect_error(dir / "bad.yaml", "invalid YAML");
  write_text(dir / "missing.yaml", yaml_for("nothere.pgm"));
  expect_error(dir / "missing.yaml", "nothere.pgm: file not found");
  write_text(dir / "notpgm.png", "\x89PNG\r\n");
  write_text(dir / "notpgm.yaml", yaml_for("notpgm.png"));
  expect_error(dir / "notpgm.yaml", "not a PGM image");
  write_text(dir / "trunc.pgm", std::string("P5\n4 4\n255\n") + std::string(7, '\xfe'));
  write_text(dir / "trunc.yaml", yaml_for("trunc.pgm"));
  expect_error(dir / "trunc.yaml", "truncated PGM");
  write_text(dir / "hdr.pgm", "P5\n4");
  write_text(dir / "hdr.yaml", yaml_for("hdr.pgm"));
  expect_error(dir / "hdr.yaml", "hdr.pgm");
}

}  // namespace
}  // namespace taws
