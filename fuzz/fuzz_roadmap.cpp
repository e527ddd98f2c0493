// The roadmap file loader (taws roadmap --load, roadmap caches).
// Checksums guard the file, so random bytes rarely get past the header: every
// input is parsed as it is, and once more "resealed" the way the writer would
// have sealed it (small node / edge counts, sizes made consistent, both CRCs
// recomputed), which takes the structural checks behind the checksums.
#include <algorithm>
#include <cstring>

#include "fuzz/FuzzSupport.h"
#include "taws/core/Checksum.h"
#include "taws/roadmap/RoadmapIO.h"

namespace {

// The file header as engine/roadmap/RoadmapIO.cpp writes it (64 bytes, little-endian).
constexpr std::size_t kHeaderSize = 64;
constexpr std::size_t kVersionAt = 8, kHeaderSizeAt = 12, kDimensionAt = 16, kNodesAt = 24, kEdgesAt = 32,
                      kProvenanceAt = 44, kPayloadCrcAt = 48, kHeaderCrcAt = 52;
constexpr char kMagic[8] = {'T', 'A', 'W', 'S', 'R', 'M', 'A', 'P'};
// Keeps resealed inputs small enough for many executions a second.
constexpr std::uint64_t kMaxNodes = 64, kMaxDimension = 4, kMaxEdges = 512;

template <class T>
T get(const std::string& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}
template <class T>
void put(std::string& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof v);
}

std::string reseal(std::string b) {
  if (b.size() < kHeaderSize) b.resize(kHeaderSize, '\0');
  std::memcpy(b.data(), kMagic, sizeof kMagic);
  put<std::uint32_t>(b, kVersionAt, taws::kRoadmapFileVersion);
  put<std::uint32_t>(b, kHeaderSizeAt, kHeaderSize);
  const std::uint64_t dim = 1 + get<std::uint32_t>(b, kDimensionAt) % kMaxDimension;
  const std::uint64_t nodes = 1 + get<std::uint64_t>(b, kNodesAt) % kMaxNodes;
  const std::uint64_t edges = get<std::uint64_t>(b, kEdgesAt) % kMaxEdges;
  put<std::uint32_t>(b, kDimensionAt, static_cast<std::uint32_t>(dim));
  put<std::uint64_t>(b, kNodesAt, nodes);
  put<std::uint64_t>(b, kEdgesAt, edges);
  const std::size_t arrays = nodes * dim * 8 + (nodes + 1) * 8 + edges * 8;
  if (b.size() < kHeaderSize + arrays) b.resize(kHeaderSize + arrays, '\0');
  put<std::uint32_t>(b, kProvenanceAt, static_cast<std::uint32_t>(b.size() - kHeaderSize - arrays));
  put<std::uint32_t>(b, kPayloadCrcAt, taws::crc32(b.data() + kHeaderSize, b.size() - kHeaderSize));
  put<std::uint32_t>(b, kHeaderCrcAt, 0);
  put<std::uint32_t>(b, kHeaderCrcAt, taws::crc32(b.data(), kHeaderSize));
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  const std::string raw = fuzz::bytes(data, size);
  fuzz::expect_clean([&] { parse_roadmap(raw, "fuzz/raw.taws"); });
  fuzz::expect_clean([&] {
    const Roadmap r = parse_roadmap(reseal(raw), "fuzz/resealed.taws");
    // What the loader accepts must be safe to use.
    for (NodeId i = 0; i < r.size(); ++i) r.neighbors(i);
    r.connected();
    r.edges();
  });
  return 0;
}
