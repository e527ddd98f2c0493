#include "taws/collision/MeshIO.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"

namespace taws {

namespace {

// Vertex indices are stored as uint32 (what Embree takes).
constexpr std::uint64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max();

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// Splits `line` at blanks into `tokens` (reused to avoid allocations per line).
void split_blanks(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

// The whole token must be a number; a leading '+' is accepted (from_chars rejects it).
bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), out);
  if (r.ec == std::errc::result_out_of_range) {
    out = std::numeric_limits<double>::infinity();  // reported as non-finite by the caller
    return r.ptr == token.data() + token.size();
  }
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

bool parse_integer(std::string_view token, long long& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto r = std::from_chars(token.data(), token.data() + token.size(), out);
  return r.ec == std::errc() && r.ptr == token.data() + token.size();
}

std::string quote_text(std::string_view s) {
  constexpr std::size_t kMaxShown = 40;  // keep messages on one short line
  std::string out = "'";
  out.append(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out.append("...");
  out.append("'");
  return out;
}

// Appends a vertex after checking that it is finite in single precision.
bool push_vertex(TriangleMesh& mesh, double x, double y, double z) {
  const float v[3] = {float(x), float(y), float(z)};
  for (float c : v) {
    if (!std::isfinite(c)) return false;
  }
  mesh.vertices.insert(mesh.vertices.end(), v, v + 3);
  return true;
}

// Fan triangulation of a convex (or at least star-shaped from its first corner) polygon.
void push_polygon(TriangleMesh& mesh, const std::vector<std::uint32_t>& corners) {
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    mesh.triangles.push_back(corners[0]);
    mesh.triangles.push_back(corners[k]);
    mesh.triangles.push_back(corners[k + 1]);
  }
}

// ---------------------------------------------------------------- OBJ

TriangleMesh parse_obj(const std::string& text, const std::string& file) {
  TriangleMesh mesh;
  std::vector<std::string_view> tokens;
  std::vector<std::uint32_t> corners;
  std::size_t line_number = 0;
  std::size_t pos = 0;
  const std::string_view all(text);
  while (pos < all.size()) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    split_blanks(line, tokens);
    if (tokens.empty()) continue;
    const auto where = [&] { return "line " + std::to_string(line_number); };
    if (tokens[0] == "v") {
      if (tokens.size() < 4) fail(file, where(), "vertex: expected 3 coordinates 'v x y z'");
      double c[3];
      for (int d = 0; d < 3; ++d) {
        if (!parse_double(tokens[1 + d], c[d])) fail(file, where(), "vertex: bad number " + quote_text(tokens[1 + d]));
      }
      if (mesh.vertex_count() >= kMaxVertices) fail(file, where(), "too many vertices (at most 2^32 - 1)");
      if (!push_vertex(mesh, c[0], c[1], c[2])) {
        fail(file, where(), "vertex: coordinates must be finite single-precision numbers");
      }
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4) fail(file, where(), "face: expected at least 3 vertex indices");
      corners.clear();
      const auto count = static_cast<long long>(mesh.vertex_count());
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        // `a`, `a/b`, `a//c` and `a/b/c`: only the vertex index `a` matters here.
        const std::string_view index_text = tokens[k].substr(0, tokens[k].find('/'));
        long long index = 0;
        if (!parse_integer(index_text, index) || index == 0) {
          fail(file, where(), "face: bad vertex index " + quote_text(tokens[k]) + " (expected a non-zero integer)");
        }
        // Positive indices count from 1; negative ones back from the latest vertex.
        const long long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0 || resolved >= count) {
          fail(file, where(),
               "face: vertex index " + std::to_string(index) + " out of range (" + std::to_string(count) +
                   " vertices defined so far)");
        }
        corners.push_back(static_cast<std::uint32_t>(resolved));
      }
      push_polygon(mesh, corners);
    }
    // vt, vn, vp, o, g, s, l, usemtl, mtllib and anything else: not geometry we use.
  }
  if (mesh.triangles.empty()) fail(file, "", "no faces (expected at least one 'f' record)");
  return mesh;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };
enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

bool parse_ply_type(std::string_view name, PlyType& type) {
  struct Alias {
    std::string_view name;
    PlyType type;
  };
  static constexpr Alias kAliases[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& alias : kAliases) {
    if (alias.name == name) {
      type = alias.type;
      return true;
    }
  }
  return false;
}

bool is_integer_type(PlyType t) {
  return t != PlyType::float32 && t != PlyType::float64;
}

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // the item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
};

PlyHeader parse_ply_header(std::string_view data, const std::string& file) {
  PlyHeader header;
  bool have_format = false;
  std::vector<std::string_view> tokens;
  std::size_t pos = 0;
  std::size_t line_number = 0;
  while (true) {
    if (pos >= data.size()) fail(file, "header", "missing 'end_header'");
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    const std::string_view line = data.substr(pos, end - pos);
    pos = std::min(end + 1, data.size());
    ++line_number;
    const std::string where = "header line " + std::to_string(line_number);
    split_blanks(line, tokens);
    if (line_number == 1) {
      if (tokens.size() != 1 || tokens[0] != "ply") fail(file, where, "expected the magic line 'ply'");
      continue;
    }
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      if (!have_format) fail(file, "header", "missing 'format' line");
      header.data_offset = pos;
      return header;
    }
    if (key == "format") {
      if (tokens.size() != 3) fail(file, where, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (tokens[1] == "ascii") {
        header.format = PlyFormat::ascii;
      } else if (tokens[1] == "binary_little_endian") {
        header.format = PlyFormat::binary_little_endian;
      } else if (tokens[1] == "binary_big_endian") {
        header.format = PlyFormat::binary_big_endian;
      } else {
        fail(file, where,
             "unknown PLY format " + quote_text(tokens[1]) +
                 " (expected ascii, binary_little_endian or binary_big_endian)");
      }
      have_format = true;
    } else if (key == "element") {
      long long count = 0;
      if (tokens.size() != 3 || !parse_integer(tokens[2], count) || count < 0) {
        fail(file, where, "expected 'element <name> <count>' with a non-negative count");
      }
      header.elements.push_back({std::string(tokens[1]), static_cast<std::uint64_t>(count), {}});
    } else if (key == "property") {
      if (header.elements.empty()) fail(file, where, "property before any element");
      PlyProperty property;
      if (tokens.size() == 5 && tokens[1] == "list") {
        property.is_list = true;
        if (!parse_ply_type(tokens[2], property.count_type) || !is_integer_type(property.count_type)) {
          fail(file, where, "list count type " + quote_text(tokens[2]) + ": expected an integer type");
        }
        if (!parse_ply_type(tokens[3], property.type)) fail(file, where, "unknown type " + quote_text(tokens[3]));
        property.name = std::string(tokens[4]);
      } else if (tokens.size() == 3) {
        if (!parse_ply_type(tokens[1], property.type)) fail(file, where, "unknown type " + quote_text(tokens[1]));
        property.name = std::string(tokens[2]);
      } else {
        fail(file, where, "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      header.elements.back().properties.push_back(std::move(property));
    } else {
      fail(file, where, "unexpected header line " + quote_text(line));
    }
  }
}

// Reads the values of the body one at a time, ascii or binary.
class PlyBody {
 public:
  PlyBody(std::string_view data, PlyFormat format, const std::string& file)
      : data_(data), format_(format), file_(file) {}

  void set_context(const PlyElement& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
  }

  [[noreturn]] void error(const std::string& message) const {
    fail(file_, "element " + element_->name + " " + std::to_string(index_), message);
  }

  std::size_t remaining() const { return data_.size() - pos_; }

  double read(PlyType type) {
    if (format_ == PlyFormat::ascii) return read_ascii(type);
    const std::size_t size = type_size(type);
    if (remaining() < size) error("truncated binary data");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    const bool file_little = format_ == PlyFormat::binary_little_endian;
    if (file_little != (std::endian::native == std::endian::little)) std::reverse(bytes, bytes + size);
    return decode(type, bytes);
  }

 private:
  static double decode(PlyType type, const unsigned char* bytes) {
    const auto as = [bytes](auto value) {
      std::memcpy(&value, bytes, sizeof value);
      return static_cast<double>(value);
    };
    switch (type) {
      case PlyType::int8:
        return as(std::int8_t{});
      case PlyType::uint8:
        return as(std::uint8_t{});
      case PlyType::int16:
        return as(std::int16_t{});
      case PlyType::uint16:
        return as(std::uint16_t{});
      case PlyType::int32:
        return as(std::int32_t{});
      case PlyType::uint32:
        return as(std::uint32_t{});
      case PlyType::float32:
        return as(float{});
      case PlyType::float64:
        return as(double{});
    }
    return 0.0;
  }

  double read_ascii(PlyType type) {
    while (pos_ < data_.size() && is_space(data_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
    const std::string_view token = data_.substr(start, pos_ - start);
    if (token.empty()) error("truncated data (ran out of values)");
    if (is_integer_type(type)) {
      long long value = 0;
      if (!parse_integer(token, value)) error("bad integer " + quote_text(token));
      return static_cast<double>(value);
    }
    double value = 0.0;
    if (!parse_double(token, value)) error("bad number " + quote_text(token));
    return value;
  }

  std::string_view data_;
  PlyFormat format_;
  const std::string& file_;
  std::size_t pos_ = 0;
  const PlyElement* element_ = nullptr;
  std::uint64_t index_ = 0;
};

std::size_t find_property(const PlyElement& element, std::string_view name) {
  for (std::size_t i = 0; i < element.properties.size(); ++i) {
    if (element.properties[i].name == name) return i;
  }
  return element.properties.size();
}

TriangleMesh parse_ply(std::string_view data, const std::string& file) {
  const PlyHeader header = parse_ply_header(data, file);
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const auto& element : header.elements) {
    if (element.name == "vertex" && !vertex) vertex = &element;
    if (element.name == "face" && !face) face = &element;
  }
  if (!vertex) fail(file, "header", "missing header element 'element vertex'");
  if (!face) fail(file, "header", "missing header element 'element face'");
  if (vertex->count > kMaxVertices) fail(file, "element vertex", "too many vertices (at most 2^32 - 1)");
  std::size_t coordinate[3];
  for (int d = 0; d < 3; ++d) {
    const char* name = d == 0 ? "x" : d == 1 ? "y" : "z";
    coordinate[d] = find_property(*vertex, name);
    if (coordinate[d] == vertex->properties.size() || vertex->properties[coordinate[d]].is_list) {
      fail(file, "element vertex", std::string("missing scalar property '") + name + "'");
    }
  }
  std::size_t indices = find_property(*face, "vertex_indices");
  if (indices == face->properties.size()) indices = find_property(*face, "vertex_index");  // common alias
  if (indices == face->properties.size() || !face->properties[indices].is_list) {
    fail(file, "element face", "missing list property 'vertex_indices'");
  }
  if (!is_integer_type(face->properties[indices].type)) {
    fail(file, "element face", "vertex_indices: expected an integer item type");
  }

  PlyBody body(data.substr(header.data_offset), header.format, file);
  TriangleMesh mesh;
  std::vector<std::uint32_t> corners;
  const auto vertex_count = static_cast<double>(vertex->count);
  for (const auto& element : header.elements) {
    // Every value takes at least one byte, so this never reserves more than the file holds.
    if (&element == vertex) mesh.vertices.reserve(3 * std::min<std::uint64_t>(element.count, body.remaining()));
    for (std::uint64_t i = 0; i < element.count; ++i) {
      body.set_context(element, i);
      double xyz[3] = {0.0, 0.0, 0.0};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          const double value = body.read(property.type);
          if (&element == vertex) {
            for (int d = 0; d < 3; ++d) {
              if (p == coordinate[d]) xyz[d] = value;
            }
          }
          continue;
        }
        const double count = body.read(property.count_type);
        if (count < 0) body.error(property.name + ": negative list length");
        const bool corner_list = &element == face && p == indices;
        if (corner_list) {
          if (count < 3) body.error("face has " + std::to_string(long(count)) + " vertices, expected at least 3");
          corners.clear();
        }
        for (double k = 0; k < count; ++k) {
          const double value = body.read(property.type);
          if (!corner_list) continue;
          if (value < 0 || value >= vertex_count) {
            body.error("vertex index " + std::to_string(static_cast<long long>(value)) + " out of range (" +
                       std::to_string(vertex->count) + " vertices)");
          }
          corners.push_back(static_cast<std::uint32_t>(value));
        }
        if (corner_list) push_polygon(mesh, corners);
      }
      if (&element == vertex && !push_vertex(mesh, xyz[0], xyz[1], xyz[2])) {
        body.error("coordinates must be finite single-precision numbers");
      }
    }
  }
  if (mesh.triangles.empty()) fail(file, "element face", "no faces (expected at least one)");
  return mesh;
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

void append_float(std::string& out, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply") {
    fail(file, "", "unknown mesh format " + quote_text(ext) + " (expected a .obj or .ply file)");
  }
  return parse_mesh(read_file(path, input_limit::mesh), ext, file);
}

TriangleMesh parse_mesh(const std::string& data, const std::string& extension, const std::string& file) {
  if (extension == ".obj") return parse_obj(data, file);
  if (extension == ".ply") return parse_ply(data, file);
  fail(file, "", "unknown mesh format " + quote_text(extension) + " (expected a .obj or .ply file)");
}

void save_obj(const TriangleMesh& mesh, const std::filesystem::path& path) {
  if (mesh.vertices.size() % 3 != 0 || mesh.triangles.size() % 3 != 0) {
    fail(path.string(), "", "mesh arrays must hold 3 values per vertex and per triangle");
  }
  std::string out = "# taws triangle mesh: " + std::to_string(mesh.vertex_count()) + " vertices, " +
                    std::to_string(mesh.triangle_count()) + " triangles\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out += "v";
    for (int d = 0; d < 3; ++d) {
      out += ' ';
      append_float(out, mesh.vertices[3 * v + d]);
    }
    out += '\n';
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    out += "f";
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t index = mesh.triangles[3 * t + k];
      if (index >= mesh.vertex_count())
        fail(path.string(), "triangle " + std::to_string(t), "vertex index out of range");
      out += ' ';
      out += std::to_string(std::uint64_t(index) + 1);
    }
    out += '\n';
  }
  write_file_atomic(path, out);
}

void append_box(TriangleMesh& mesh, const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  for (int d = 0; d < 3; ++d) {
    if (!std::isfinite(lo[d]) || !std::isfinite(hi[d]) || !(lo[d] <= hi[d])) {
      throw Error("append_box: expected finite corners with lo <= hi on every axis");
    }
  }
  if (mesh.vertex_count() + 8 > kMaxVertices) throw Error("append_box: too many vertices");
  const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
  // Corner i has x = hi when bit 0 is set, y = hi for bit 1, z = hi for bit 2.
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(float((i & 1) ? hi[0] : lo[0]));
    mesh.vertices.push_back(float((i & 2) ? hi[1] : lo[1]));
    mesh.vertices.push_back(float((i & 4) ? hi[2] : lo[2]));
  }
  static constexpr std::uint32_t kFaces[36] = {
      0, 4, 6, 0, 6, 2,  // -x
      1, 3, 7, 1, 7, 5,  // +x
      0, 1, 5, 0, 5, 4,  // -y
      2, 6, 7, 2, 7, 3,  // +y
      0, 2, 3, 0, 3, 1,  // -z
      4, 5, 7, 4, 7, 6,  // +z
  };
  for (std::uint32_t index : kFaces) mesh.triangles.push_back(base + index);
}

TriangleMesh make_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  TriangleMesh mesh;
  append_box(mesh, lo, hi);
  return mesh;
}

void append_mesh(TriangleMesh& mesh, const TriangleMesh& other) {
  if (mesh.vertex_count() + other.vertex_count() > kMaxVertices) throw Error("append_mesh: too many vertices");
  const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  for (std::uint32_t index : other.triangles) mesh.triangles.push_back(base + index);
}

bool mesh_bounds(const TriangleMesh& mesh, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  if (mesh.vertex_count() == 0) return false;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], double(mesh.vertices[3 * v + d]));
      hi[d] = std::max(hi[d], double(mesh.vertices[3 * v + d]));
    }
  }
  return true;
}

}  // namespace taws
