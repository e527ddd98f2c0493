#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "support/TestSupport.h"
#include "taws/collision/MeshCollisionChecker.h"
#include "taws/collision/MeshIO.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"

namespace taws {
namespace {

using Vec3 = std::array<double, 3>;

// ------------------------------------------------------------------ helpers

std::vector<float> vertex_list(std::initializer_list<float> v) {
  return v;
}
std::vector<std::uint32_t> index_list(std::initializer_list<std::uint32_t> v) {
  return v;
}

// The message of the Error that `fn` throws, or "" when it throws none.
template <typename Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Little- or big-endian bytes for hand-made binary PLY files.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_(big_endian) {}
  template <typename T>
  Bytes& put(T value) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
    data_.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  const std::string& str() const { return data_; }

 private:
  bool big_;
  std::string data_;
};

// Independent point-triangle distance (not Ericson's region walk): the plane
// distance when the projection falls inside, else the nearest edge.
double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  Vec3 ab, ap;
  for (int d = 0; d < 3; ++d) ab[d] = b[d] - a[d], ap[d] = p[d] - a[d];
  const double len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  double t = len2 > 0 ? (ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  double s = 0;
  for (int d = 0; d < 3; ++d) s += std::pow(p[d] - (a[d] + t * ab[d]), 2);
  return std::sqrt(s);
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto sub = [](const Vec3& u, const Vec3& v) { return Vec3{u[0] - v[0], u[1] - v[1], u[2] - v[2]}; };
  const auto cross = [](const Vec3& u, const Vec3& v) {
    return Vec3{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  };
  const auto dot = [](const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double n2 = dot(n, n);
  double edge =
      std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
  if (n2 <= 1e-24) return edge;
  const double h = dot(sub(p, a), n) / n2;
  const Vec3 q{p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
  const bool inside = dot(cross(sub(b, a), sub(q, a)), n) >= 0 && dot(cross(sub(c, b), sub(q, b)), n) >= 0 &&
                      dot(cross(sub(a, c), sub(q, c)), n) >= 0;
  return inside ? std::abs(h) * std::sqrt(n2) : edge;
}

struct Triangle {
  Vec3 a, b, c;
  Vec3 lo, hi;
};

std::vector<Triangle> triangles_of(const std::vector<TriangleMesh>& meshes) {
  std::vector<Triangle> out;
  for (const auto& m : meshes) {
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      Triangle tri;
      Vec3* corners[3] = {&tri.a, &tri.b, &tri.c};
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = m.triangles[3 * t + k];
        *corners[k] = {m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]};
      }
      for (int d = 0; d < 3; ++d) {
        tri.lo[d] = std::min({tri.a[d], tri.b[d], tri.c[d]});
        tri.hi[d] = std::max({tri.a[d], tri.b[d], tri.c[d]});
      }
      out.push_back(tri);
    }
  }
  return out;
}

double brute_point_distance(const std::vector<Triangle>& tris, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : tris) best = std::min(best, point_triangle_distance(p, t.a, t.b, t.c));
  return best;
}

// Minimum over evenly spaced samples (spacing <= 2 * half_step) of the exact
// point-triangle distance. The true minimum over the segment lies in
// [result - half_step, result] because distance is 1-Lipschitz.
double sampled_segment_distance(const std::vector<Triangle>& tris, const Vec3& a, const Vec3& b, double reach,
                                double half_step) {
  Vec3 lo, hi;
  for (int d = 0; d < 3; ++d) lo[d] = std::min(a[d], b[d]) - reach, hi[d] = std::max(a[d], b[d]) + reach;
  std::vector<const Triangle*> near;
  for (const auto& t : tris) {
    bool overlap = true;
    for (int d = 0; d < 3; ++d) overlap = overlap && t.lo[d] <= hi[d] && t.hi[d] >= lo[d];
    if (overlap) near.push_back(&t);
  }
  if (near.empty()) return reach;  // nothing within reach: certainly clear
  const double len = std::sqrt(std::pow(b[0] - a[0], 2) + std::pow(b[1] - a[1], 2) + std::pow(b[2] - a[2], 2));
  const int steps = std::max(1, int(std::ceil(len / (2 * half_step))));
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double s = double(k) / steps;
    const Vec3 p{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
    for (const Triangle* t : near) best = std::min(best, point_triangle_distance(p, t->a, t->b, t->c));
  }
  return std::min(best, reach);
}

// Exact segment-triangle intersection (Moller-Trumbore in double); `margin`
// reports hits too close to call (near an edge, an endpoint or parallel).
bool segment_hits_triangle(const Vec3& a, const Vec3& b, const Triangle& t, double margin, bool& ambiguous) {
  const auto sub = [](const Vec3& u, const Vec3& v) { return Vec3{u[0] - v[0], u[1] - v[1], u[2] - v[2]}; };
  const auto cross = [](const Vec3& u, const Vec3& v) {
    return Vec3{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  };
  const auto dot = [](const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const Vec3 dir = sub(b, a), e1 = sub(t.b, t.a), e2 = sub(t.c, t.a);
  const Vec3 pv = cross(dir, e2);
  const double det = dot(e1, pv);
  if (std::abs(det) < 1e-12) {
    ambiguous = ambiguous || point_triangle_distance(a, t.a, t.b, t.c) < margin;
    return false;
  }
  const Vec3 tv = sub(a, t.a);
  const double u = dot(tv, pv) / det;
  const Vec3 qv = cross(tv, e1);
  const double v = dot(dir, qv) / det;
  const double s = dot(e2, qv) / det;
  const double m = std::min({u, v, 1 - u - v, s, 1 - s});
  if (std::abs(m) < margin) ambiguous = true;
  return m > 0;
}

std::vector<TriangleMesh> random_boxes(Rng& rng, int count, double world, double max_side) {
  std::vector<TriangleMesh> meshes(1);
  for (int i = 0; i < count; ++i) {
    Vec3 lo, hi;
    for (int d = 0; d < 3; ++d) {
      const double side = rng.uniform(0.1, max_side);
      lo[d] = rng.uniform(0.0, world - side);
      hi[d] = lo[d] + side;
    }
    append_box(meshes[0], lo, hi);
  }
  return meshes;
}

// Random triangles of all shapes: ordinary ones, slivers and tiny ones.
std::vector<TriangleMesh> random_triangles(Rng& rng, int count, double world) {
  TriangleMesh mesh;
  for (int i = 0; i < count; ++i) {
    Vec3 c0;
    for (int d = 0; d < 3; ++d) c0[d] = rng.uniform(1.0, world - 1.0);
    const double size = i % 7 == 0 ? 0.02 : rng.uniform(0.3, 2.0);
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      for (int d = 0; d < 3; ++d) v[k][d] = c0[d] + size * rng.uniform(-1.0, 1.0);
    }
    if (i % 5 == 0) {  // sliver: third corner almost on the first edge
      for (int d = 0; d < 3; ++d) v[2][d] = 0.5 * (v[0][d] + v[1][d]) + 1e-3 * rng.uniform(-1.0, 1.0);
    }
    const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
    for (const auto& p : v) mesh.vertices.insert(mesh.vertices.end(), {float(p[0]), float(p[1]), float(p[2])});
    mesh.triangles.insert(mesh.triangles.end(), {base, base + 1, base + 2});
  }
  return {mesh};
}

MeshCollisionOptions options_with(double radius, bool solid, double lo, double hi) {
  MeshCollisionOptions o;
  o.robot_radius = radius;
  o.solid = solid;
  o.bounds.lower = {lo, lo, lo};
  o.bounds.upper = {hi, hi, hi};
  return o;
}

struct Agreement {
  int compared = 0;
  int skipped = 0;
  int blocked_between_free_endpoints = 0;
  int clear = 0;
  int mismatches = 0;
};

// Random segments inside [0, world]^3 of length up to max_len, compared with
// the sampled brute-force distance. Cases within the tolerance band are skipped.
Agreement expect_segments_agree(const MeshCollisionChecker& cc, const std::vector<TriangleMesh>& meshes, Rng& rng,
                                int segments, double world, double max_len) {
  constexpr double kHalfStep = 2.5e-3;  // sampling error bound
  constexpr double kBand = 1e-3;        // float error of the Embree answer
  const double r = cc.options().robot_radius;
  const auto tris = triangles_of(meshes);
  Agreement result;
  for (int s = 0; s < segments; ++s) {
    Vec3 a, b;
    for (int d = 0; d < 3; ++d) a[d] = rng.uniform(0.0, world);
    const double len = rng.uniform(0.0, max_len);
    const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2 * std::numbers::pi);
    const Vec3 dir{std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z};
    for (int d = 0; d < 3; ++d) b[d] = std::clamp(a[d] + len * dir[d], 0.0, world);
    const double m = sampled_segment_distance(tris, a, b, r + 0.1, kHalfStep);
    bool expected;
    if (m < r - kBand) {
      expected = false;
    } else if (m - kHalfStep > r + kBand) {
      expected = true;
    } else {
      ++result.skipped;
      continue;
    }
    const bool got = cc.segment_free(a.data(), b.data());
    if (got != expected) {
      ADD_FAILURE() << "segment (" << a[0] << ", " << a[1] << ", " << a[2] << ") -> (" << b[0] << ", " << b[1] << ", "
                    << b[2] << "): checker says " << (got ? "free" : "blocked") << ", sampled distance " << m
                    << ", radius " << r;
      if (++result.mismatches >= 5) return result;  // enough to diagnose
    }
    ++result.compared;
    if (expected) {
      ++result.clear;
    } else if (brute_point_distance(tris, a) >= r && brute_point_distance(tris, b) >= r) {
      ++result.blocked_between_free_endpoints;
    }
  }
  return result;
}

// ------------------------------------------------------------------ OBJ / PLY readers

TEST(MeshIO, ObjReaderFanTriangulatesPolygonsAndResolvesNegativeAndSlashIndices) {
  test::TempDir dir;
  test::write_text(dir / "scene.obj",
                   "# a comment line\n"
                   "mtllib scene.mtl\n"
                   "o thing\n"
                   "v 0 0 0\n"
                   "v 1 0 0   # trailing comment\n"
                   "v 1 1 0\n"
                   "v 0 1 0\n"
                   "vt 0.5 0.5\n"
                   "vn 0 0 1\n"
                   "g group\n"
                   "usemtl stone\n"
                   "s off\n"
                   "f 1/1/1 2/1/1 3/1/1 4/1/1\n"  // quad -> 2 triangles
                   "v 0 0 2.5\r\n"                // CRLF line ending
                   "f -5//1 -4//1 -1//1\n"        // negative: relative to the latest vertex
                   "f 2/1 3/1 5/1\n"
                   "l 1 2\n");
  const TriangleMesh mesh = load_mesh(dir / "scene.obj");
  EXPECT_EQ(mesh.vertices, vertex_list({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 2.5f}));
  EXPECT_EQ(mesh.triangles, index_list({0, 1, 2, 0, 2, 3, 0, 1, 4, 1, 2, 4}));
}

TEST(MeshIO, ObjReaderFanTriangulatesAPentagonFromItsFirstCorner) {
  test::TempDir dir;
  test::write_text(dir / "pent.OBJ", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n");
  const TriangleMesh mesh = load_mesh(dir / "pent.OBJ");  // extension is case-insensitive
  EXPECT_EQ(mesh.triangles, index_list({0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(MeshIO, SavedObjReadsBackIdentically) {
  test::TempDir dir;
  TriangleMesh mesh = make_box({0.1, -2, 3}, {1.7, 0.3, 3.25});
  append_box(mesh, {5, 5, 5}, {6, 6, 6});
  save_obj(mesh, dir / "boxes.obj");
  const TriangleMesh back = load_mesh(dir / "boxes.obj");
  EXPECT_EQ(back.vertices, mesh.vertices);
  EXPECT_EQ(back.triangles, mesh.triangles);
  EXPECT_EQ(back.triangle_count(), 24u);
}

TEST(MeshIO, BoxTrianglesFaceOutwards) {
  const TriangleMesh box = make_box({0, 0, 0}, {1, 2, 3});
  const double centre[3] = {0.5, 1.0, 1.5};
  for (std::size_t t = 0; t < box.triangle_count(); ++t) {
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = box.triangles[3 * t + k];
      v[k] = {box.vertices[3 * i], box.vertices[3 * i + 1], box.vertices[3 * i + 2]};
    }
    const Vec3 e1{v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
    const Vec3 e2{v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
    const Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double outward = 0;
    for (int d = 0; d < 3; ++d) outward += n[d] * (v[0][d] - centre[d]);
    EXPECT_GT(outward, 0.0) << "triangle " << t;
  }
}

const char* const kPlyAsciiQuadAndTriangle =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "obj_info nothing\n"
    "element vertex 5\n"
    "property float x\n"
    "property float nx\n"
    "property float y\n"
    "property float z\n"
    "property uchar red\n"
    "property list uchar float weights\n"
    "element face 2\n"
    "property uchar flags\n"
    "property list uchar int vertex_indices\n"
    "element edge 1\n"
    "property int vertex1\n"
    "property int vertex2\n"
    "end_header\n"
    "0 9 0 0 255 0\n"
    "1 9 0 0 255 2 0.5 0.5\n"
    "1 9 1 0 255 0\n"
    "0 9 1 0 255 0\n"
    "0.5 9 0.5 -1.25 255 1 7\n"
    "7 4 0 1 2 3\n"
    "7 3 4 1 0\n"
    "0 1\n";

TEST(MeshIO, AsciiPlyReaderSkipsOtherPropertiesAndElementsAndFanTriangulates) {
  test::TempDir dir;
  test::write_text(dir / "a.ply", kPlyAsciiQuadAndTriangle);
  const TriangleMesh mesh = load_mesh(dir / "a.ply");
  EXPECT_EQ(mesh.vertices, vertex_list({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5f, 0.5f, -1.25f}));
  EXPECT_EQ(mesh.triangles, index_list({0, 1, 2, 0, 2, 3, 4, 1, 0}));
}

// The same geometry as kPlyAsciiQuadAndTriangle, in binary with the given
// layout: double coordinates, `list <count> <index>` faces and extra fields.
std::string binary_ply(bool big_endian, const std::string& count_type, const std::string& index_type) {
  std::string header = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\n"
                       "element vertex 5\n"
                       "property double x\nproperty double y\nproperty short extra\nproperty double z\n"
                       "element face 2\n"
                       "property list " +
                       count_type + " " + index_type + " vertex_indices\nproperty float quality\nend_header\n";
  Bytes b(big_endian);
  const double v[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, -1.25}};
  for (const auto& p : v) b.put(p[0]).put(p[1]).put(std::int16_t(-3)).put(p[2]);
  const auto put_count = [&](int n) {
    if (count_type == "uchar")
      b.put(std::uint8_t(n));
    else
      b.put(std::int32_t(n));
  };
  const auto put_index = [&](int i) {
    if (index_type == "uint")
      b.put(std::uint32_t(i));
    else
      b.put(std::int32_t(i));
  };
  put_count(4);
  for (int i : {0, 1, 2, 3}) put_index(i);
  b.put(0.5f);
  put_count(3);
  for (int i : {4, 1, 0}) put_index(i);
  b.put(0.25f);
  return header + b.str();
}

TEST(MeshIO, BinaryLittleEndianPlyReadsLikeAscii) {
  test::TempDir dir;
  test::write_text(dir / "a.ply", kPlyAsciiQuadAndTriangle);
  const TriangleMesh ascii = load_mesh(dir / "a.ply");
  for (const char* count : {"uchar", "int"}) {
    for (const char* index : {"int", "uint"}) {
      test::write_text(dir / "le.ply", binary_ply(false, count, index));
      const TriangleMesh mesh = load_mesh(dir / "le.ply");
      EXPECT_EQ(mesh.vertices, ascii.vertices) << count << " " << index;
      EXPECT_EQ(mesh.triangles, ascii.triangles) << count << " " << index;
    }
  }
}

TEST(MeshIO, BinaryBigEndianPlyReadsLikeAscii) {
  test::TempDir dir;
  test::write_text(dir / "a.ply", kPlyAsciiQuadAndTriangle);
  const TriangleMesh ascii = load_mesh(dir / "a.ply");
  for (const char* count : {"uchar", "int"}) {
    for (const char* index : {"int", "uint"}) {
      test::write_text(dir / "be.ply", binary_ply(true, count, index));
      const TriangleMesh mesh = load_mesh(dir / "be.ply");
      EXPECT_EQ(mesh.vertices, ascii.vertices) << count << " " << index;
      EXPECT_EQ(mesh.triangles, ascii.triangles) << count << " " << index;
    }
  }
}

TEST(MeshIO, BinaryPlyWithFloatCoordinatesAndCrlfHeaderReads) {
  test::TempDir dir;
  Bytes b(false);
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b.put(c);
  b.put(std::uint8_t(3)).put(std::int32_t(0)).put(std::int32_t(1)).put(std::int32_t(2));
  test::write_text(dir / "f.ply",
                   "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
                   "property float y\r\nproperty float z\r\nelement face 1\r\n"
                   "property list uchar int vertex_indices\r\nend_header\r\n" +
                       b.str());
  const TriangleMesh mesh = load_mesh(dir / "f.ply");
  EXPECT_EQ(mesh.vertices, vertex_list({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(mesh.triangles, index_list({0, 1, 2}));
}

struct BadFile {
  const char* name;  // file name (its extension picks the reader)
  std::string content;
  const char* expected;  // part of the message
};

void expect_rejected(const std::vector<BadFile>& cases) {
  test::TempDir dir;
  for (const auto& c : cases) {
    const auto path = dir / c.name;
    test::write_text(path, c.content);
    const std::string message = error_of([&] { load_mesh(path); });
    EXPECT_NE(message.find(path.string()), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    std::filesystem::remove(path);
  }
}

TEST(MeshIO, EveryMalformedObjIsRejectedWithAMessageNamingTheFileAndTheProblem) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_rejected({
      {"zero.obj", tri + "f 0 1 2\n", "line 4: face: bad vertex index '0'"},
      {"past_end.obj", tri + "f 1 2 4\n", "vertex index 4 out of range (3 vertices defined so far)"},
      {"negative.obj", tri + "f -1 -2 -4\n", "vertex index -4 out of range"},
      {"forward.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", "line 3: face: vertex index 3 out of range"},
      {"word.obj", tri + "f 1 two 3\n", "bad vertex index 'two'"},
      {"slash.obj", tri + "f 1 /2 3\n", "bad vertex index '/2'"},
      {"two_corners.obj", tri + "f 1 2\n", "expected at least 3 vertex indices"},
      {"short_vertex.obj", "v 0 0\n", "line 1: vertex: expected 3 coordinates"},
      {"bad_number.obj", "v 0 0 1.5x\n", "bad number '1.5x'"},
      {"nan.obj", tri + "v nan 0 0\n", "line 4: vertex: coordinates must be finite"},
      {"inf.obj", "v 0 -inf 0\n", "coordinates must be finite"},
      {"overflow.obj", "v 0 0 1e39\n", "coordinates must be finite"},  // beyond float
      {"huge.obj", "v 0 0 1e400\n", "coordinates must be finite"},     // beyond double
      {"no_faces.obj", tri + "vn 0 0 1\n", "no faces"},
      {"empty.obj", "", "no faces"},
  });
}

TEST(MeshIO, EveryMalformedPlyIsRejectedWithAMessageNamingTheFileAndTheProblem) {
  const std::string head = "ply\nformat ascii 1.0\n";
  const std::string vertex3 = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face1 = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string good = head + vertex3 + face1 + "end_header\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
  const auto le_header = [](int vertices, int faces) {
    return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(faces) +
           "\nproperty list uchar uint vertex_indices\nend_header\n";
  };
  Bytes le(false);
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) le.put(c);
  const std::string le_vertices = le.str();
  Bytes le_face(false);
  le_face.put(std::uint8_t(3)).put(std::uint32_t(0)).put(std::uint32_t(1)).put(std::uint32_t(2));
  Bytes be(true);
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f}) be.put(c);  // stops inside vertex 1
  Bytes nan_vertex(false);
  for (float c : {0.f, 0.f, std::numeric_limits<float>::quiet_NaN(), 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) nan_vertex.put(c);
  Bytes big_index(false);
  big_index.put(std::uint8_t(3)).put(std::uint32_t(0)).put(std::uint32_t(1)).put(std::uint32_t(3000000000u));
  expect_rejected({
      {"magic.ply", "plyx\nformat ascii 1.0\n", "header line 1: expected the magic line 'ply'"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\n" + vertex3 + face1 + "end_header\n",
       "unknown PLY format 'binary_middle_endian'"},
      {"no_format.ply", "ply\n" + vertex3 + face1 + "end_header\n" + verts + "3 0 1 2\n", "missing 'format' line"},
      {"no_end.ply", head + vertex3 + face1, "missing 'end_header'"},
      {"no_vertex.ply", head + face1 + "end_header\n3 0 1 2\n", "missing header element 'element vertex'"},
      {"no_face.ply", head + vertex3 + "end_header\n" + verts, "missing header element 'element face'"},
      {"no_x.ply", head + "element vertex 1\nproperty float y\nproperty float z\n" + face1 + "end_header\n",
       "missing scalar property 'x'"},
      {"no_indices.ply", head + vertex3 + "element face 1\nproperty list uchar int corners\nend_header\n",
       "missing list property 'vertex_indices'"},
      {"float_indices.ply", head + vertex3 + "element face 1\nproperty list uchar float vertex_indices\nend_header\n",
       "vertex_indices: expected an integer item type"},
      {"float_count.ply", head + vertex3 + "element face 1\nproperty list float int vertex_indices\nend_header\n",
       "list count type 'float': expected an integer type"},
      {"bad_type.ply", head + "element vertex 3\nproperty real x\n", "unknown type 'real'"},
      {"orphan_property.ply", head + "property float x\n", "property before any element"},
      {"bad_count.ply", head + "element vertex -3\n", "expected 'element <name> <count>'"},
      {"bad_line.ply", head + "elephant vertex 3\n", "unexpected header line 'elephant vertex 3'"},
      {"ascii_short.ply", good + "0 0 0\n1 0 0\n0 1\n", "element vertex 2: truncated data"},
      {"ascii_face_short.ply", good + verts + "3 0 1\n", "element face 0: truncated data"},
      {"ascii_bad_number.ply", good + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "element vertex 1: bad number 'zero'"},
      {"ascii_bad_index.ply", good + verts + "3 0 1 1.5\n", "element face 0: bad integer '1.5'"},
      {"ascii_index_range.ply", good + verts + "3 0 1 3\n", "element face 0: vertex index 3 out of range (3 vertices)"},
      {"ascii_negative_index.ply", good + verts + "3 0 -1 2\n", "vertex index -1 out of range"},
      {"ascii_two_corners.ply", good + verts + "2 0 1\n", "face has 2 vertices, expected at least 3"},
      {"ascii_inf.ply", good + "0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", "element vertex 1: coordinates must be finite"},
      {"no_faces.ply", head + vertex3 + "element face 0\nproperty list uchar int vertex_indices\nend_header\n" + verts,
       "no faces"},
      {"le_truncated_vertices.ply", le_header(3, 1) + le_vertices.substr(0, 30),
       "element vertex 2: truncated binary data"},
      {"le_truncated_face.ply", le_header(3, 1) + le_vertices + le_face.str().substr(0, 11),
       "element face 0: truncated binary data"},
      {"le_huge_count.ply", le_header(3, 2000000000) + le_vertices + le_face.str(), "element face 1: truncated binary"},
      {"le_index_range.ply", le_header(3, 1) + le_vertices + big_index.str(), "vertex index 3000000000 out of range"},
      {"le_nan.ply", le_header(3, 1) + nan_vertex.str() + le_face.str(),
       "element vertex 0: coordinates must be finite"},
      {"be_truncated.ply", "ply\nformat binary_big_endian 1.0\n" + vertex3 + face1 + "end_header\n" + be.str(),
       "element vertex 1: truncated binary data"},
  });
}

TEST(MeshIO, UnknownFormatsAndMissingFilesAreRejected) {
  test::TempDir dir;
  test::write_text(dir / "mesh.stl", "solid x\nendsolid x\n");
  const std::string stl = error_of([&] { load_mesh(dir / "mesh.stl"); });
  EXPECT_NE(stl.find("mesh.stl"), std::string::npos) << stl;
  EXPECT_NE(stl.find("unknown mesh format '.stl'"), std::string::npos) << stl;
  const std::string none = error_of([&] { load_mesh(dir / "missing.obj"); });
  EXPECT_NE(none.find("missing.obj"), std::string::npos) << none;
  EXPECT_NE(none.find("file not found"), std::string::npos) << none;
}

// ------------------------------------------------------------------ collision checks

TEST(MeshCollision, PointsInsideABoxAreInvalidOnlyForSolids) {
  const std::vector<TriangleMesh> box{make_box({0, 0, 0}, {1, 1, 1})};
  const MeshCollisionChecker surfaces(box, options_with(0.0, false, -2, 3));
  const MeshCollisionChecker solid(box, options_with(0.0, true, -2, 3));
  const double centre[3] = {0.5, 0.5, 0.5}, outside[3] = {1.5, 0.5, 0.5}, corner_side[3] = {1.2, 1.2, 1.2};
  EXPECT_TRUE(surfaces.point_valid(centre));
  EXPECT_FALSE(solid.point_valid(centre));
  EXPECT_TRUE(solid.inside_solid(centre));
  EXPECT_TRUE(solid.point_valid(outside));
  EXPECT_TRUE(solid.point_valid(corner_side));
  EXPECT_FALSE(solid.inside_solid(outside));
  // Points in the planes of the box's faces, where axis-aligned rays would
  // run along faces and edges.
  const double on_plane[3] = {1.0, 0.5, 1.7}, inside_on_grid[3] = {0.5, 0.25, 0.75};
  EXPECT_TRUE(solid.point_valid(on_plane));
  EXPECT_FALSE(solid.point_valid(inside_on_grid));
}

TEST(MeshCollision, PointsWithinTheRadiusOfAFaceEdgeOrCornerAreInvalid) {
  const std::vector<TriangleMesh> box{make_box({0, 0, 0}, {1, 1, 1})};
  const MeshCollisionChecker cc(box, options_with(0.2, false, -2, 3));
  const double near_face[3] = {0.5, 0.5, 1.15}, far_face[3] = {0.5, 0.5, 1.25};
  const double near_edge[3] = {1.1, 1.1, 0.5}, far_edge[3] = {1.15, 1.15, 0.5};       // 0.141 vs 0.212
  const double near_corner[3] = {1.1, 1.1, 1.1}, far_corner[3] = {1.12, 1.12, 1.12};  // 0.173 vs 0.208
  EXPECT_FALSE(cc.point_valid(near_face));
  EXPECT_TRUE(cc.point_valid(far_face));
  EXPECT_FALSE(cc.point_valid(near_edge));
  EXPECT_TRUE(cc.point_valid(far_edge));
  EXPECT_FALSE(cc.point_valid(near_corner));
  EXPECT_TRUE(cc.point_valid(far_corner));
  EXPECT_NEAR(cc.clearance(far_corner), std::sqrt(3 * 0.12 * 0.12), 1e-6);
  EXPECT_NEAR(cc.clearance(near_face), 0.15, 1e-6);
}

TEST(MeshCollision, PointsOutsideTheBoundsAreInvalid) {
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0.0, false, -1, 2));
  const double out[3] = {0.5, 2.01, 0.5}, edge_of_bounds[3] = {2.0, 2.0, -1.0};
  EXPECT_FALSE(cc.point_valid(out));
  EXPECT_TRUE(cc.point_valid(edge_of_bounds));
  const double in[3] = {1.5, 1.5, 1.5};
  EXPECT_FALSE(cc.motion_valid(in, out));
}

TEST(MeshCollision, BoundsDefaultToTheMeshesBoxGrownByTheMargin) {
  MeshCollisionOptions o;
  o.bounds_margin = 0.5;
  const MeshCollisionChecker cc({make_box({0, 1, 2}, {1, 2, 3}), make_box({-1, 0, 0}, {0, 0.5, 0.5})}, o);
  EXPECT_EQ(cc.dimension(), 3u);
  EXPECT_EQ(cc.bounds().lower, (std::vector<double>{-1.5, -0.5, -0.5}));
  EXPECT_EQ(cc.bounds().upper, (std::vector<double>{1.5, 2.5, 3.5}));
}

TEST(MeshCollision, SegmentThroughABoxIsInvalidAndOneBesideItIsValidForAPointRobot) {
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0.0, false, -2, 3));
  const double a[3] = {-1, 0.5, 0.5}, b[3] = {2, 0.5, 0.5};
  const double c[3] = {-1, 1.01, 0.5}, d[3] = {2, 1.01, 0.5};
  const double e[3] = {-1, -1, -1}, f[3] = {2, 2, 2};  // through two corners
  EXPECT_FALSE(cc.motion_valid(a, b));
  EXPECT_TRUE(cc.motion_valid(c, d));
  EXPECT_FALSE(cc.motion_valid(e, f));
  EXPECT_TRUE(cc.motion_valid(a, a));
}

TEST(MeshCollision, SegmentPassingWithinTheRadiusOfAFaceEdgeOrCornerIsInvalid) {
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0.2, false, -2, 3));
  const auto valid = [&](Vec3 a, Vec3 b) { return cc.motion_valid(a.data(), b.data()); };
  // Parallel to a face (and to the box's edges: along the capsule axes).
  EXPECT_FALSE(valid({-1, 0.5, 1.15}, {2, 0.5, 1.15}));
  EXPECT_TRUE(valid({-1, 0.5, 1.25}, {2, 0.5, 1.25}));
  EXPECT_FALSE(valid({1.1, 1.1, -1}, {1.1, 1.1, 2}));     // along an edge at 0.141
  EXPECT_TRUE(valid({1.15, 1.15, -1}, {1.15, 1.15, 2}));  // 0.212
  // Across an edge, passing it at 0.141 / 0.212.
  EXPECT_FALSE(valid({1.6, 0.6, 0.5}, {0.6, 1.6, 0.5}));
  EXPECT_TRUE(valid({1.65, 0.65, 0.5}, {0.65, 1.65, 0.5}));
  // Past a corner: the line's closest approach to the box is the corner
  // (1, 1, 1), at distance d along the diagonal.
  const auto past_corner = [&](double d) {
    const double k = d / std::sqrt(3.0), w = 1.5 / std::sqrt(2.0);
    return valid({1 + k - w, 1 + k + w, 1 + k}, {1 + k + w, 1 + k - w, 1 + k});
  };
  EXPECT_FALSE(past_corner(0.17));
  EXPECT_TRUE(past_corner(0.23));
  // An endpoint within the radius makes the motion invalid even if it leaves.
  EXPECT_FALSE(valid({0.5, 0.5, 1.1}, {0.5, 0.5, 2.5}));
}

TEST(MeshCollision, SegmentAnswersAgreeWithBruteForceDistanceOnRandomBoxes) {
  Rng rng(20240611);
  const auto meshes = random_boxes(rng, 60, 10.0, 2.0);
  for (const double r : {0.05, 0.3}) {
    const MeshCollisionChecker cc(meshes, options_with(r, false, 0, 10));
    const Agreement a = expect_segments_agree(cc, meshes, rng, 4000, 10.0, 4.0);
    // Enough of each kind, above all blocked motions between free endpoints
    // (the ones the swept-volume scene decides).
    EXPECT_GT(a.compared, 3900) << "radius " << r;
    EXPECT_GT(a.clear, 1500) << "radius " << r;
    EXPECT_GT(a.blocked_between_free_endpoints, 300) << "radius " << r;
  }
}

TEST(MeshCollision, SegmentAnswersAgreeWithBruteForceDistanceOnRandomTrianglesAndSlivers) {
  Rng rng(77);
  const auto meshes = random_triangles(rng, 80, 10.0);
  for (const double r : {0.02, 0.25, 0.6}) {
    const MeshCollisionChecker cc(meshes, options_with(r, false, 0, 10));
    const Agreement a = expect_segments_agree(cc, meshes, rng, 3000, 10.0, 3.0);
    EXPECT_GT(a.compared, 2900) << "radius " << r;
    EXPECT_GT(a.blocked_between_free_endpoints, 100) << "radius " << r;
  }
}

TEST(MeshCollision, SegmentsAlongAxesNearBoxEdgesAgreeWithBruteForce) {
  // Axis-parallel motions run parallel to the edge capsules and the faces.
  Rng rng(5);
  const auto meshes = random_boxes(rng, 15, 10.0, 2.0);
  const MeshCollisionChecker cc(meshes, options_with(0.3, false, 0, 10));
  const auto tris = triangles_of(meshes);
  int compared = 0, blocked = 0;
  for (int s = 0; s < 3000; ++s) {
    Vec3 a, b;
    for (int d = 0; d < 3; ++d) a[d] = rng.uniform(0.0, 10.0);
    b = a;
    const int axis = int(rng.below(3));
    b[axis] = std::clamp(a[axis] + rng.uniform(-3.0, 3.0), 0.0, 10.0);
    const double m = sampled_segment_distance(tris, a, b, 0.4, 2.5e-3);
    if (m >= 0.3 - 1e-3 && m - 2.5e-3 <= 0.3 + 1e-3) continue;
    const bool expected = m > 0.3;
    ASSERT_EQ(cc.segment_free(a.data(), b.data()), expected)
        << a[0] << " " << a[1] << " " << a[2] << " axis " << axis << " to " << b[axis] << " distance " << m;
    ++compared;
    blocked += !expected;
  }
  EXPECT_GT(compared, 2500);
  EXPECT_GT(blocked, 300);
}

TEST(MeshCollision, PointRobotSegmentAnswersAgreeWithExactSegmentTriangleIntersection) {
  Rng rng(99);
  std::vector<TriangleMesh> meshes = random_boxes(rng, 40, 10.0, 2.0);
  append_mesh(meshes[0], random_triangles(rng, 60, 10.0)[0]);
  const MeshCollisionChecker cc(meshes, options_with(0.0, false, 0, 10));
  const auto tris = triangles_of(meshes);
  int compared = 0, blocked = 0;
  for (int s = 0; s < 5000; ++s) {
    Vec3 a, b;
    for (int d = 0; d < 3; ++d) a[d] = rng.uniform(0.0, 10.0), b[d] = std::clamp(a[d] + rng.uniform(-2, 2), 0.0, 10.0);
    bool ambiguous = false, hit = false;
    for (const auto& t : tris) hit = segment_hits_triangle(a, b, t, 1e-5, ambiguous) || hit;
    if (ambiguous) continue;
    ASSERT_EQ(cc.segment_free(a.data(), b.data()), !hit) << a[0] << " " << a[1] << " " << a[2];
    ++compared;
    blocked += hit;
  }
  EXPECT_GT(compared, 4900);
  EXPECT_GT(blocked, 600);
}

TEST(MeshCollision, PointAnswersAndClearanceAgreeWithBruteForce) {
  Rng rng(3);
  std::vector<TriangleMesh> meshes = random_boxes(rng, 20, 10.0, 2.0);
  append_mesh(meshes[0], random_triangles(rng, 40, 10.0)[0]);
  const auto tris = triangles_of(meshes);
  const MeshCollisionChecker cc(meshes, options_with(0.4, false, 0, 10));
  int invalid = 0;
  for (int s = 0; s < 3000; ++s) {
    const Vec3 p{rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)};
    const double exact = brute_point_distance(tris, p);
    ASSERT_NEAR(cc.clearance(p.data()), exact, 1e-5);
    if (std::abs(exact - 0.4) < 1e-5) continue;
    ASSERT_EQ(cc.point_valid(p.data()), exact >= 0.4) << p[0] << " " << p[1] << " " << p[2];
    invalid += exact < 0.4;
  }
  EXPECT_GT(invalid, 300);
}

TEST(MeshCollision, InsideTestAgreesWithBoxMembershipIncludingOverlapsAndGridPoints) {
  // Overlapping boxes as separate meshes; points on a grid aligned with the
  // box faces and random ones.
  std::vector<TriangleMesh> meshes;
  std::vector<std::pair<Vec3, Vec3>> boxes = {
      {{1, 1, 1}, {4, 4, 4}}, {{3, 3, 3}, {6, 5, 7}}, {{0, 6, 0}, {8, 8, 2}}, {{6.5, 0.5, 5}, {7.5, 1.5, 9}}};
  for (const auto& [lo, hi] : boxes) meshes.push_back(make_box(lo, hi));
  const MeshCollisionChecker cc(meshes, options_with(0.0, true, 0, 10));
  const auto inside_any = [&](const Vec3& p) {
    for (const auto& [lo, hi] : boxes) {
      if (p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1] && p[2] > lo[2] && p[2] < hi[2]) return true;
    }
    return false;
  };
  int inside = 0, total = 0;
  for (double x = 0.5; x < 10; x += 0.5) {
    for (double y = 0.25; y < 10; y += 0.5) {
      for (double z = 0.5; z < 10; z += 1.0) {
        const Vec3 p{x, y, z};
        bool on_face = false;
        for (const auto& [lo, hi] : boxes) {
          for (int d = 0; d < 3; ++d) on_face = on_face || p[d] == lo[d] || p[d] == hi[d];
        }
        if (on_face) continue;
        ASSERT_EQ(cc.inside_solid(p.data()), inside_any(p)) << x << " " << y << " " << z;
        inside += inside_any(p);
        ++total;
      }
    }
  }
  Rng rng(11);
  for (int s = 0; s < 3000; ++s) {
    const Vec3 p{rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)};
    ASSERT_EQ(cc.point_valid(p.data()), !inside_any(p)) << p[0] << " " << p[1] << " " << p[2];
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(total - inside, 1000);
}

TEST(MeshCollision, InsideTestStaysCorrectForPointsWhoseRaysRunThroughAnEdgeOrCorner) {
  // Points placed so that a ray along any fixed direction d leaves the box
  // exactly through an edge or a corner, where the two or more triangles
  // sharing it may both count (or both miss) the crossing.
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0.0, true, -3, 4));
  const std::vector<Vec3> directions = {{0.4826571, 0.7192614, 0.4996337},
                                        {-0.6213149, 0.2947511, 0.7260883},
                                        {0.3388457, -0.8529173, 0.3971049},
                                        {1, 1, 1},
                                        {1, 0, 0},
                                        {0, 1, 1}};
  const std::vector<Vec3> exits = {{1, 0.5, 1}, {1, 1, 1}, {0, 1, 0}, {0.5, 0, 0}, {0, 0.5, 1}, {0, 0, 0}};
  for (const Vec3& d : directions) {
    for (const Vec3& e : exits) {
      for (const double back : {0.05, 0.3}) {
        const Vec3 p{e[0] - back * d[0], e[1] - back * d[1], e[2] - back * d[2]};
        const bool inside = p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1 && p[2] > 0 && p[2] < 1;
        if (!inside) continue;
        EXPECT_TRUE(cc.inside_solid(p.data())) << p[0] << " " << p[1] << " " << p[2];
        const Vec3 q{e[0] - back * d[0] + 2 * d[0], e[1] - back * d[1] + 2 * d[1], e[2] - back * d[2] + 2 * d[2]};
        EXPECT_FALSE(cc.inside_solid(q.data())) << q[0] << " " << q[1] << " " << q[2];
      }
    }
  }
}

TEST(MeshCollision, SolidMotionsBetweenOutsidePointsAreBlockedOnlyWhenTheyPassThrough) {
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0.0, true, -2, 3));
  const double a[3] = {-1, 0.5, 0.5}, b[3] = {2, 0.5, 0.5}, inside[3] = {0.5, 0.5, 0.5};
  const double c[3] = {-1, 1.5, 0.5}, d[3] = {2, 1.5, 0.5};
  EXPECT_FALSE(cc.motion_valid(a, b));
  EXPECT_FALSE(cc.motion_valid(a, inside));
  EXPECT_TRUE(cc.motion_valid(c, d));
}

std::vector<double> random_configs(Rng& rng, std::size_t n, double lo, double hi) {
  std::vector<double> out(3 * n);
  for (double& v : out) v = rng.uniform(lo, hi);
  return out;
}

TEST(MeshCollision, BatchAnswersEqualOneAtATimeAnswers) {
  Rng rng(8);
  const auto meshes = random_boxes(rng, 30, 10.0, 2.0);
  for (const double r : {0.0, 0.25}) {
    const MeshCollisionChecker cc(meshes, options_with(r, true, 0, 10));
    for (const std::size_t n : {std::size_t(7), 3 * MeshCollisionChecker::kParallelGrain + 5}) {
      const auto from = random_configs(rng, n, -0.5, 10.5);  // some outside the bounds
      const auto to = random_configs(rng, n, -0.5, 10.5);
      std::vector<std::uint8_t> points(n), motions(n);
      cc.check_points(from, points);
      cc.check_motions(from, to, motions);
      int valid_motions = 0;
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(points[i] != 0, cc.point_free(&from[3 * i])) << i;
        ASSERT_EQ(motions[i] != 0, cc.segment_free(&from[3 * i], &to[3 * i])) << i;
        valid_motions += motions[i];
      }
      if (n > 100) {
        EXPECT_GT(valid_motions, 0);
      }
    }
  }
}

TEST(MeshCollision, ResultsDoNotDependOnTheThreadCount) {
  Rng rng(12);
  const auto meshes = random_boxes(rng, 40, 10.0, 2.0);
  const MeshCollisionChecker cc(meshes, options_with(0.2, true, 0, 10));
  const std::size_t n = 8 * MeshCollisionChecker::kParallelGrain;
  const auto from = random_configs(rng, n, 0, 10), to = random_configs(rng, n, 0, 10);
  const auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::vector<std::uint8_t> points(n), motions(n);
    cc.check_points(from, points);
    cc.check_motions(from, to, motions);
    points.insert(points.end(), motions.begin(), motions.end());
    return points;
  };
  const auto one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_GT(std::count(one.begin(), one.end(), 1), 100);
}

TEST(MeshCollision, TranslatedSceneFarFromTheOriginGivesTheSameAnswers) {
  // Scene coordinates are taken relative to the bounds' centre, so float
  // precision does not depend on where the scene sits.
  Rng rng(21);
  const auto near_meshes = random_boxes(rng, 10, 10.0, 2.0);
  constexpr double kShift = 50000.0;  // float spacing there is ~0.004 m
  std::vector<TriangleMesh> far_meshes = near_meshes;
  for (float& v : far_meshes[0].vertices) v = float(double(v) + kShift);
  const MeshCollisionChecker near_cc(near_meshes, options_with(0.2, false, 0, 10));
  const MeshCollisionChecker far_cc(far_meshes, options_with(0.2, false, kShift, kShift + 10));
  const auto tris = triangles_of(near_meshes);
  int compared = 0;
  for (int s = 0; s < 1000; ++s) {
    Vec3 a, b;
    for (int d = 0; d < 3; ++d) a[d] = rng.uniform(0, 10), b[d] = std::clamp(a[d] + rng.uniform(-2, 2), 0.0, 10.0);
    const double m = sampled_segment_distance(tris, a, b, 0.3, 2.5e-3);
    if (std::abs(m - 0.2) < 0.02) continue;  // vertices moved by up to 0.002 m
    const Vec3 fa{a[0] + kShift, a[1] + kShift, a[2] + kShift}, fb{b[0] + kShift, b[1] + kShift, b[2] + kShift};
    ASSERT_EQ(far_cc.segment_free(fa.data(), fb.data()), near_cc.segment_free(a.data(), b.data()));
    ++compared;
  }
  EXPECT_GT(compared, 900);
}

TEST(MeshCollision, SceneWithoutTrianglesIsFreeInsideItsBounds) {
  const MeshCollisionChecker cc({}, options_with(0.5, true, 0, 1));
  const double a[3] = {0.1, 0.1, 0.1}, b[3] = {0.9, 0.9, 0.9};
  EXPECT_TRUE(cc.motion_valid(a, b));
  EXPECT_EQ(cc.triangle_count(), 0u);
  EXPECT_TRUE(std::isinf(cc.clearance(a)));
}

TEST(MeshCollision, DegenerateTrianglesStillBlockWithinTheRadius) {
  // A triangle collapsed to a point and one collapsed to a segment.
  TriangleMesh mesh;
  mesh.vertices = {5, 5, 5, 5, 5, 5, 5, 5, 5, 2, 2, 2, 3, 2, 2, 4, 2, 2};
  mesh.triangles = {0, 1, 2, 3, 4, 5};
  const MeshCollisionChecker cc({mesh}, options_with(0.3, false, 0, 10));
  const auto valid = [&](Vec3 a, Vec3 b) { return cc.motion_valid(a.data(), b.data()); };
  EXPECT_FALSE(valid({4, 5.2, 5}, {6, 5.2, 5}));
  EXPECT_TRUE(valid({4, 5.4, 5}, {6, 5.4, 5}));
  EXPECT_FALSE(valid({3, 1, 2.25}, {3, 3, 2.25}));
  EXPECT_TRUE(valid({3, 1, 2.35}, {3, 3, 2.35}));
  const double near_point[3] = {5, 5, 5.2}, near_segment[3] = {4.2, 2, 2};
  EXPECT_FALSE(cc.point_valid(near_point));
  EXPECT_FALSE(cc.point_valid(near_segment));
}

TEST(MeshCollision, CheckerBuiltFromLoadedFilesMatchesTheInMemoryMeshes) {
  test::TempDir dir;
  const TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  save_obj(box, dir / "box.obj");
  const MeshCollisionChecker cc({load_mesh(dir / "box.obj")}, options_with(0.1, true, -1, 2));
  const double a[3] = {-0.5, 0.5, 0.5}, b[3] = {1.5, 0.5, 0.5}, c[3] = {-0.5, 1.2, 0.5}, d[3] = {1.5, 1.2, 0.5};
  EXPECT_FALSE(cc.motion_valid(a, b));
  EXPECT_TRUE(cc.motion_valid(c, d));
  EXPECT_EQ(cc.triangle_count(), 12u);
}

TEST(MeshCollision, InvalidMeshesAndOptionsAreRejectedWithTheFieldNamed) {
  TriangleMesh bad_index = make_box({0, 0, 0}, {1, 1, 1});
  bad_index.triangles[7] = 8;
  EXPECT_NE(error_of([&] {
              MeshCollisionChecker cc({bad_index});
            }).find("mesh 0: triangle 2: vertex index 8 out of range (8 vertices)"),
            std::string::npos);
  TriangleMesh nan_vertex = make_box({0, 0, 0}, {1, 1, 1});
  nan_vertex.vertices[4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error_of([&] {
              MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1}), nan_vertex});
            }).find("mesh 1: vertex 1: expected finite coordinates"),
            std::string::npos);
  TriangleMesh ragged = make_box({0, 0, 0}, {1, 1, 1});
  ragged.triangles.pop_back();
  EXPECT_NE(error_of([&] { MeshCollisionChecker cc({ragged}); }).find("expected 3 vertex indices per triangle"),
            std::string::npos);
  MeshCollisionOptions negative;
  negative.robot_radius = -0.1;
  EXPECT_NE(error_of([&] {
              MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, negative);
            }).find("robot_radius: expected a non-negative number"),
            std::string::npos);
  MeshCollisionOptions flat = options_with(0.0, false, 0, 1);
  flat.bounds.upper[2] = 0;
  EXPECT_NE(
      error_of([&] { MeshCollisionChecker cc({}, flat); }).find("bounds: expected finite values with lower < upper"),
      std::string::npos);
  MeshCollisionOptions two_d;
  two_d.bounds.lower = {0, 0};
  two_d.bounds.upper = {1, 1};
  EXPECT_NE(error_of([&] { MeshCollisionChecker cc({}, two_d); }).find("bounds: expected 3 lower and 3 upper"),
            std::string::npos);
  EXPECT_NE(error_of([] { MeshCollisionChecker cc({}); }).find("expected explicit bounds"), std::string::npos);
  TriangleMesh plane;
  plane.vertices = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  plane.triangles = {0, 1, 2};
  EXPECT_NE(error_of([&] { MeshCollisionChecker cc({plane}); }).find("bounds: the meshes are flat along z"),
            std::string::npos);
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1})}, options_with(0, false, -1, 2));
  std::vector<double> two(2);
  std::vector<std::uint8_t> out(1);
  EXPECT_THROW(cc.check_points(two, out), Error);
  EXPECT_THROW(cc.check_motions(two, two, out), Error);
}

TEST(MeshCollision, DescribeNamesTheTriangleCountAndRadius) {
  const MeshCollisionChecker cc({make_box({0, 0, 0}, {1, 1, 1}), make_box({2, 2, 2}, {3, 3, 3})},
                                options_with(0.25, true, -1, 4));
  const std::string text = cc.describe();
  EXPECT_NE(text.find("24 triangles in 2 meshes"), std::string::npos) << text;
  EXPECT_NE(text.find("robot radius 0.25 m"), std::string::npos) << text;
  EXPECT_NE(text.find("solid"), std::string::npos) << text;
  // 2 x 12 offset faces, 2 x 18 edge capsules.
  EXPECT_EQ(cc.motion_primitive_count(), 2u * 24 + 2u * 18);
  const MeshCollisionChecker other({make_box({0, 0, 0}, {1, 1, 1}), make_box({2, 2, 2}, {3, 3, 3.5})},
                                   options_with(0.25, true, -1, 4));
  EXPECT_NE(cc.source_key(), other.source_key());
}

}  // namespace
}  // namespace taws
