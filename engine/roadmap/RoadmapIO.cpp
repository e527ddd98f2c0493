#include "taws/roadmap/RoadmapIO.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "taws/core/AtomicFile.h"
#include "taws/core/Checksum.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"

namespace taws {

namespace {

static_assert(std::endian::native == std::endian::little, "the roadmap file format is little-endian");

constexpr char kMagic[8] = {'T', 'A', 'W', 'S', 'R', 'M', 'A', 'P'};
// Nodes above this are refused by the loader before it allocates anything.
constexpr std::uint64_t kMaxFileNodes = 1ULL << 31;

#pragma pack(push, 1)
struct FileHeader {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_size;
  std::uint32_t dimension;
  std::uint32_t flags;
  std::uint64_t nodes;
  std::uint64_t directed_edges;
  std::uint32_t start;
  std::uint32_t provenance_bytes;
  std::uint32_t payload_crc;
  std::uint32_t header_crc;  // of the header with this field zero
  std::uint8_t reserved[8];
};
#pragma pack(pop)
static_assert(sizeof(FileHeader) == 64);

// What the roadmap is, not how long it took: the file stays byte-identical for
// the same inputs and seed whatever the machine or thread count.
nlohmann::json provenance_json(const RoadmapProvenance& p) {
  return {{"strategy", p.strategy},
          {"parameters", p.parameters},
          {"attempts", p.attempts},
          {"motion_checks", p.motion_checks},
          {"point_checks", p.point_checks},
          {"stop_reason", p.stop_reason},
          {"source", p.source}};
}

// A float as the shortest decimal that reads back as the same float.
double float_for_text(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double out = 0.0;
  std::from_chars(buf, r.ptr, out);
  return out;
}

template <class T>
void append(std::string& out, const std::vector<T>& v) {
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

}  // namespace

void save_roadmap(const Roadmap& r, const std::filesystem::path& path) {
  std::string payload;
  append(payload, r.coords());
  append(payload, r.offsets());
  append(payload, r.targets());
  append(payload, r.weights());
  const std::string prov = provenance_json(r.provenance).dump();
  payload += prov;

  FileHeader h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.version = kRoadmapFileVersion;
  h.header_size = sizeof(FileHeader);
  h.dimension = static_cast<std::uint32_t>(r.dimension());
  h.nodes = r.size();
  h.directed_edges = r.targets().size();
  h.start = r.start();
  h.provenance_bytes = static_cast<std::uint32_t>(prov.size());
  h.payload_crc = crc32(payload.data(), payload.size());
  h.header_crc = 0;
  h.header_crc = crc32(&h, sizeof h);

  AtomicFile file(path);
  file.write(&h, sizeof h);
  file.write(payload);
  file.commit();
}

Roadmap parse_roadmap(const std::string& bytes, const std::string& name) {
  const auto refuse = [&](const std::string& why) -> Roadmap { fail(name, "", why); };
  if (bytes.size() < sizeof(FileHeader) || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return refuse("not a taws roadmap file (bad magic)");
  }
  FileHeader h;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (h.version != kRoadmapFileVersion) {
    return refuse("roadmap file version " + std::to_string(h.version) + " is not supported (expected " +
                  std::to_string(kRoadmapFileVersion) + ")");
  }
  const std::uint32_t stored_header_crc = h.header_crc;
  h.header_crc = 0;
  if (h.header_size != sizeof(FileHeader) || crc32(&h, sizeof h) != stored_header_crc) {
    return refuse("corrupt roadmap file (header checksum mismatch)");
  }
  if (h.dimension == 0 || h.dimension > 1024) return refuse("corrupt roadmap file (dimension)");
  if (h.nodes == 0 || h.nodes > kMaxFileNodes) return refuse("corrupt roadmap file (node count)");
  __extension__ const unsigned __int128 need = static_cast<unsigned __int128>(h.nodes) * h.dimension * 8 +
                                               (h.nodes + 1) * 8 + static_cast<std::uint64_t>(h.directed_edges) * 8 +
                                               h.provenance_bytes;
  const std::size_t have = bytes.size() - sizeof(FileHeader);
  if (need != have) {
    return refuse(need > have ? "truncated roadmap file" : "corrupt roadmap file (trailing bytes)");
  }
  const char* p = bytes.data() + sizeof(FileHeader);
  if (crc32(p, have) != h.payload_crc) return refuse("corrupt roadmap file (payload checksum mismatch)");

  const std::size_t n = h.nodes, m = h.directed_edges, dim = h.dimension;
  std::vector<double> coords(n * dim);
  std::vector<std::uint64_t> offsets(n + 1);
  std::vector<NodeId> targets(m);
  std::vector<float> weights(m);
  // An empty vector's data() may be null, which memcpy must not get even for
  // zero bytes (a roadmap without edges: found by fuzz/fuzz_roadmap).
  const auto take = [&p](void* to, std::size_t size) {
    if (size > 0) std::memcpy(to, p, size);
    p += size;
  };
  take(coords.data(), coords.size() * 8);
  take(offsets.data(), offsets.size() * 8);
  take(targets.data(), m * 4);
  take(weights.data(), m * 4);
  const std::string prov(p, h.provenance_bytes);

  // Structural checks: a checksum proves integrity, not that the writer was sane.
  if (h.start >= n) return refuse("invalid roadmap (start node out of range)");
  if (offsets[0] != 0 || offsets[n] != m) return refuse("invalid roadmap (adjacency offsets)");
  for (std::size_t i = 0; i < n; ++i) {
    // Bounded by m here, not only at the end: the edges of node i are read next
    // (an offset past m read out of bounds: found by fuzz/fuzz_roadmap).
    if (offsets[i + 1] < offsets[i] || offsets[i + 1] > m) return refuse("invalid roadmap (adjacency offsets)");
    for (std::uint64_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      if (targets[k] >= n || targets[k] == i) return refuse("invalid roadmap (edge target)");
      if (!(weights[k] >= 0.0f) || !std::isfinite(weights[k])) return refuse("invalid roadmap (edge weight)");
    }
  }
  for (double c : coords) {
    if (!std::isfinite(c)) return refuse("invalid roadmap (node coordinates)");
  }
  Roadmap r =
      Roadmap::from_csr(dim, std::move(coords), std::move(offsets), std::move(targets), std::move(weights), h.start);
  try {
    const auto j = nlohmann::json::parse(prov);
    r.provenance.strategy = j.value("strategy", "");
    r.provenance.parameters = j.value("parameters", "");
    r.provenance.attempts = j.value("attempts", std::uint64_t(0));
    r.provenance.motion_checks = j.value("motion_checks", std::uint64_t(0));
    r.provenance.point_checks = j.value("point_checks", std::uint64_t(0));
    r.provenance.stop_reason = j.value("stop_reason", "");
    r.provenance.source = j.value("source", "");
  } catch (const nlohmann::json::exception&) {
    return refuse("invalid roadmap (provenance record)");
  }
  return r;
}

Roadmap load_roadmap(const std::filesystem::path& path) {
  return parse_roadmap(read_file(path, input_limit::roadmap), path.string());
}

void write_graphml(const Roadmap& r, const std::filesystem::path& path) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\" "
         "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns "
         "http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">\n"
         "  <key id=\"key0\" for=\"node\" attr.name=\"coords\" attr.type=\"string\" />\n"
         "  <key id=\"key1\" for=\"edge\" attr.name=\"weight\" attr.type=\"double\" />\n"
         "  <graph id=\"G\" edgedefault=\"undirected\" parse.nodeids=\"canonical\" parse.edgeids=\"canonical\" "
         "parse.order=\"nodesfirst\">\n";
  for (NodeId i = 0; i < r.size(); ++i) {
    out << "    <node id=\"n" << i << "\">\n      <data key=\"key0\">";
    for (std::size_t d = 0; d < r.dimension(); ++d) out << (d ? "," : "") << format_double(r.coord(i, d));
    out << "</data>\n    </node>\n";
  }
  std::size_t e = 0;
  for (const Edge& edge : r.edges()) {
    out << "    <edge id=\"e" << e++ << "\" source=\"n" << edge.a << "\" target=\"n" << edge.b
        << "\">\n      <data key=\"key1\">" << format_double(float_for_text(edge.weight)) << "</data>\n    </edge>\n";
  }
  out << "  </graph>\n</graphml>\n";
  write_file_atomic(path, out.str());
}

void write_roadmap_json(const Roadmap& r, const std::filesystem::path& path) {
  nlohmann::json nodes = nlohmann::json::array();
  for (NodeId i = 0; i < r.size(); ++i) {
    nlohmann::json c = nlohmann::json::array();
    for (std::size_t d = 0; d < r.dimension(); ++d) c.push_back(r.coord(i, d));
    nodes.push_back(std::move(c));
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const Edge& e : r.edges()) edges.push_back({e.a, e.b, float_for_text(e.weight)});
  const nlohmann::json j = {{"start", r.start()}, {"nodes", std::move(nodes)}, {"edges", std::move(edges)}};
  write_file_atomic(path, j.dump() + "\n");
}

}  // namespace taws
