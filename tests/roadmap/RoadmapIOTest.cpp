#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Checksum.h"
#include "taws/core/Error.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/RoadmapIO.h"

namespace taws {
namespace {

Roadmap sample_roadmap() {
  const OccupancyGrid g = test::make_grid(100, 80, 0.05, {{40, 0, 44, 60}});
  GridCollisionChecker cc(g, {});
  const double start[2] = {0.5, 0.5};
  BatchParams p;
  p.nodes = 300;
  Roadmap r = build_batch_roadmap(cc, start, p);
  r.provenance.source = cc.source_key();
  return r;
}

void expect_refused(const std::filesystem::path& path, const std::string& needle) {
  try {
    load_roadmap(path);
    FAIL() << "expected refusal: " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.filename().string()), std::string::npos) << e.what();
  }
}

TEST(RoadmapFile, SaveAndLoadRoundTripExactly) {
  test::TempDir dir;
  const Roadmap r = sample_roadmap();
  save_roadmap(r, dir / "r.taws");
  const Roadmap l = load_roadmap(dir / "r.taws");
  EXPECT_EQ(l.coords(), r.coords());
  EXPECT_EQ(l.offsets(), r.offsets());
  EXPECT_EQ(l.targets(), r.targets());
  EXPECT_EQ(l.weights(), r.weights());
  EXPECT_EQ(l.start(), r.start());
  EXPECT_EQ(l.provenance.parameters, r.provenance.parameters);
  EXPECT_EQ(l.provenance.source, r.provenance.source);
  EXPECT_EQ(l.provenance.strategy, "batch");
}

// Found by fuzz/fuzz_roadmap (fuzz/regressions/roadmap/): loading a roadmap
// without edges passed a null pointer to memcpy (undefined behaviour, reported
// by the UBSan build).
TEST(RoadmapFile, ARoadmapWithoutEdgesRoundTrips) {
  test::TempDir dir;
  const Roadmap lone(2, {1.5, 2.5}, {}, 0);
  save_roadmap(lone, dir / "lone.taws");
  const Roadmap l = load_roadmap(dir / "lone.taws");
  EXPECT_EQ(l.size(), 1u);
  EXPECT_EQ(l.coords(), lone.coords());
  EXPECT_TRUE(l.targets().empty());
  EXPECT_EQ(l.start(), 0u);
}

// Found by fuzz/fuzz_roadmap (fuzz/regressions/roadmap/): a file with valid
// checksums whose adjacency offsets rise past the edge count and fall back at
// the end made the loader read edges out of bounds.
TEST(RoadmapFile, RefusesOffsetsPastTheEdgesEvenWithValidChecksums) {
  test::TempDir dir;
  save_roadmap(Roadmap(2, {0.0, 0.0, 1.0, 0.0}, {}, 0), dir / "two.taws");
  std::string b = read_file(dir / "two.taws");
  constexpr std::size_t kHeader = 64, kPayloadCrcAt = 48, kHeaderCrcAt = 52;
  const std::uint64_t past = 1;  // offsets {0, 1, 0} with no edges
  std::memcpy(b.data() + kHeader + 4 * 8 + 8, &past, sizeof past);
  const std::uint32_t payload_crc = crc32(b.data() + kHeader, b.size() - kHeader);
  std::memcpy(b.data() + kPayloadCrcAt, &payload_crc, 4);
  std::memset(b.data() + kHeaderCrcAt, 0, 4);
  const std::uint32_t header_crc = crc32(b.data(), kHeader);
  std::memcpy(b.data() + kHeaderCrcAt, &header_crc, 4);
  try {
    parse_roadmap(b, "crafted.taws");
    FAIL() << "a crafted file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("invalid roadmap (adjacency offsets)"), std::string::npos) << e.what();
  }
}

TEST(RoadmapFile, RefusesCorruptTruncatedAndForeignFiles) {
  test::TempDir dir;
  const Roadmap r = sample_roadmap();
  save_roadmap(r, dir / "good.taws");
  const std::string bytes = read_file(dir / "good.taws");

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  test::write_text(dir / "flipped.taws", flipped);
  expect_refused(dir / "flipped.taws", "checksum");

  std::string header = bytes;
  header[20] ^= 0x01;  // inside the header
  test::write_text(dir / "header.taws", header);
  expect_refused(dir / "header.taws", "corrupt");

  test::write_text(dir / "short.taws", bytes.substr(0, bytes.size() - 10));
  expect_refused(dir / "short.taws", "truncated");

  test::write_text(dir / "tiny.taws", bytes.substr(0, 30));
  expect_refused(dir / "tiny.taws", "not a taws roadmap file");

  test::write_text(dir / "foreign.taws", "<?xml version=\"1.0\"?><graphml/>");
  expect_refused(dir / "foreign.taws", "not a taws roadmap file");

  std::string future = bytes;
  future[8] = 7;  // version field
  test::write_text(dir / "future.taws", future);
  expect_refused(dir / "future.taws", "version 7 is not supported");

  expect_refused(dir / "absent.taws", "file not found");
}

TEST(RoadmapFile, SavingIsAtomicAndLeavesNoTemporaryFile) {
  test::TempDir dir;
  save_roadmap(sample_roadmap(), dir / "r.taws");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(save_roadmap(sample_roadmap(), dir / "no-such-dir" / "r.taws"), Error);
}

TEST(RoadmapExport, JsonHasStartNodesAndEdges) {
  test::TempDir dir;
  const Roadmap r = sample_roadmap();
  write_roadmap_json(r, dir / "r.json");
  const auto j = nlohmann::json::parse(read_file(dir / "r.json"));
  EXPECT_EQ(j["start"], r.start());
  ASSERT_EQ(j["nodes"].size(), r.size());
  EXPECT_DOUBLE_EQ(j["nodes"][1][0].get<double>(), r.coord(1, 0));
  ASSERT_EQ(j["edges"].size(), r.edge_count());
  const auto e = r.edges()[0];
  EXPECT_EQ(j["edges"][0][0], e.a);
  EXPECT_EQ(j["edges"][0][1], e.b);
  EXPECT_FLOAT_EQ(j["edges"][0][2].get<float>(), e.weight);
}

TEST(RoadmapExport, GraphMLUsesOmplPlannerDataKeys) {
  test::TempDir dir;
  const Roadmap r = sample_roadmap();
  write_graphml(r, dir / "r.graphml");
  const std::string text = read_file(dir / "r.graphml");
  EXPECT_NE(text.find("attr.name=\"coords\""), std::string::npos);
  EXPECT_NE(text.find("attr.name=\"weight\""), std::string::npos);
  std::size_t nodes = 0, edges = 0;
  for (std::size_t p = text.find("<node "); p != std::string::npos; p = text.find("<node ", p + 1)) ++nodes;
  for (std::size_t p = text.find("<edge "); p != std::string::npos; p = text.find("<edge ", p + 1)) ++edges;
  EXPECT_EQ(nodes, r.size());
  EXPECT_EQ(edges, r.edge_count());
}

}  // namespace
}  // namespace taws
