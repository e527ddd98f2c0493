#include "taws/collision/MeshCollisionChecker.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "taws/core/Checksum.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"

namespace taws {

namespace {

using Vec3 = std::array<double, 3>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Triangles whose normal is shorter than this fraction of their longest edge
// squared are treated as segments (no faces to offset).
constexpr double kDegenerateNormal = 1e-9;
// Parity rays through a triangle closer than this (barycentric) to an edge are
// ambiguous (the crossing may be counted twice or not at all): retry.
constexpr float kParityEdgeTolerance = 1e-5f;
// Fixed, deliberately irrational-looking directions so that axis-aligned
// scenes and grid-aligned points do not send rays along edges or faces.
constexpr float kParityDirections[3][3] = {
    {0.4826571f, 0.7192614f, 0.4996337f},
    {-0.6213149f, 0.2947511f, 0.7260883f},
    {0.3388457f, -0.8529173f, 0.3971049f},
};

Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 add_scaled(const Vec3& a, const Vec3& d, double s) {
  return {a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm2(const Vec3& a) {
  return dot(a, a);
}

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = sub(b, a);
  const double len2 = norm2(ab);
  if (len2 <= 0.0) return a;
  const double t = std::clamp(dot(sub(p, a), ab) / len2, 0.0, 1.0);
  return add_scaled(a, ab, t);
}

// Closest point on triangle abc to p: Ericson, Real-Time Collision Detection,
// 5.1.5 (Voronoi regions of the vertices, then of the edges, then the face).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return add_scaled(a, ab, d1 / (d1 - d3));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return add_scaled(a, ac, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return add_scaled(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle, which the region tests above cannot
    // classify: the nearest of its edges.
    Vec3 best = closest_on_segment(p, a, b);
    for (const Vec3& q : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)}) {
      if (norm2(sub(p, q)) < norm2(sub(p, best))) best = q;
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
}

// Smallest float not below v, so radii rounded to float never shrink.
float float_at_least(double v) {
  float f = static_cast<float>(v);
  if (double(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// State of one closest-point query, passed to Embree as userPtr.
struct NearestQuery {
  const float* vertices;
  const std::uint32_t* triangles;
  Vec3 p;
  double best2;        // squared distance of the nearest triangle so far
  double stop_below2;  // stop as soon as something is nearer than this
};

bool nearest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<NearestQuery*>(args->userPtr);
  if (q->best2 < q->stop_below2) return false;  // answer already known
  const std::uint32_t* t = q->triangles + 3 * std::size_t(args->primID);
  const auto vertex = [&](std::uint32_t i) {
    const float* v = q->vertices + 3 * std::size_t(i);
    return Vec3{v[0], v[1], v[2]};
  };
  const Vec3 c = closest_on_triangle(q->p, vertex(t[0]), vertex(t[1]), vertex(t[2]));
  const double d2 = norm2(sub(q->p, c));
  if (!(d2 < q->best2)) return false;
  q->best2 = d2;
  // Shrink the search sphere; nothing beyond the current best can matter.
  args->query->radius = q->best2 < q->stop_below2 ? 0.0f : float_at_least(std::sqrt(d2));
  return true;
}

// One parity ray: every triangle crossing is recorded and rejected so that
// Embree keeps traversing to the end of the ray.
struct ParityContext {
  RTCIntersectContext base;  // first member: Embree hands this pointer back to the filter
  std::vector<std::uint32_t>* hits;
  bool ambiguous;
};

void parity_filter(const RTCFilterFunctionNArguments* args) {
  auto* context = reinterpret_cast<ParityContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const float u = RTCHitN_u(args->hit, args->N, i), v = RTCHitN_v(args->hit, args->N, i);
    if (std::min({u, v, 1.0f - u - v}) < kParityEdgeTolerance) context->ambiguous = true;
    context->hits->push_back(RTCHitN_primID(args->hit, args->N, i));
    args->valid[i] = 0;
  }
}

void check_options(const MeshCollisionOptions& options) {
  if (!(options.robot_radius >= 0.0) || !std::isfinite(options.robot_radius)) {
    fail("", "robot_radius", "expected a non-negative number of metres");
  }
  if (!(options.bounds_margin >= 0.0) || !std::isfinite(options.bounds_margin)) {
    fail("", "bounds_margin", "expected a non-negative number of metres");
  }
  const Bounds& b = options.bounds;
  if (b.lower.empty() && b.upper.empty()) return;
  if (b.lower.size() != 3 || b.upper.size() != 3) fail("", "bounds", "expected 3 lower and 3 upper values");
  for (int d = 0; d < 3; ++d) {
    if (!std::isfinite(b.lower[d]) || !std::isfinite(b.upper[d]) || !(b.lower[d] < b.upper[d])) {
      fail("", "bounds", "expected finite values with lower < upper on every axis");
    }
  }
}

}  // namespace

MeshCollisionChecker::MeshCollisionChecker(std::vector<TriangleMesh> meshes, MeshCollisionOptions options)
    : options_(std::move(options)), mesh_count_(meshes.size()) {
  check_options(options_);
  // Validate and gather the meshes into one vertex and one index array.
  Vec3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
  std::size_t total_vertices = 0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh& mesh = meshes[m];
    const std::string field = "mesh " + std::to_string(m);
    if (mesh.vertices.size() % 3 != 0) fail("", field, "expected 3 coordinates per vertex");
    if (mesh.triangles.size() % 3 != 0) fail("", field, "expected 3 vertex indices per triangle");
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const double v = mesh.vertices[i];
      if (!std::isfinite(v)) fail("", field, "vertex " + std::to_string(i / 3) + ": expected finite coordinates");
      lo[i % 3] = std::min(lo[i % 3], v);
      hi[i % 3] = std::max(hi[i % 3], v);
    }
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      if (mesh.triangles[i] >= mesh.vertex_count()) {
        fail("", field,
             "triangle " + std::to_string(i / 3) + ": vertex index " + std::to_string(mesh.triangles[i]) +
                 " out of range (" + std::to_string(mesh.vertex_count()) + " vertices)");
      }
    }
    total_vertices += mesh.vertex_count();
  }
  if (total_vertices > std::numeric_limits<std::uint32_t>::max()) fail("", "meshes", "too many vertices");

  if (options_.bounds.lower.empty()) {
    if (total_vertices == 0) fail("", "bounds", "expected explicit bounds when the meshes have no vertices");
    bounds_.lower.resize(3);
    bounds_.upper.resize(3);
    for (int d = 0; d < 3; ++d) {
      bounds_.lower[d] = lo[d] - options_.bounds_margin;
      bounds_.upper[d] = hi[d] + options_.bounds_margin;
      if (!(bounds_.lower[d] < bounds_.upper[d])) {
        fail("", "bounds",
             std::string("the meshes are flat along ") + "xyz"[d] +
                 "; expected explicit bounds or a positive bounds_margin");
      }
    }
  } else {
    bounds_ = options_.bounds;
  }
  // Scene coordinates are relative to the middle of the bounds, where float
  // spacing is finest.
  for (int d = 0; d < 3; ++d) origin_[d] = 0.5 * (bounds_.lower[d] + bounds_.upper[d]);

  vertices_.reserve(3 * total_vertices);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const auto base = static_cast<std::uint32_t>(vertices_.size() / 3);
    for (std::size_t i = 0; i < meshes[m].vertices.size(); ++i) {
      vertices_.push_back(static_cast<float>(double(meshes[m].vertices[i]) - origin_[i % 3]));
    }
    for (std::uint32_t index : meshes[m].triangles) triangles_.push_back(base + index);
    triangle_mesh_.insert(triangle_mesh_.end(), meshes[m].triangle_count(), static_cast<std::uint32_t>(m));
    meshes[m] = TriangleMesh{};  // release as we go
  }
  build_triangle_scene();
  if (options_.robot_radius > 0.0) {
    build_swept_scene();
  } else {
    motion_primitives_ = triangle_count();
  }
}

MeshCollisionChecker::~MeshCollisionChecker() = default;

void MeshCollisionChecker::build_triangle_scene() {
  triangle_scene_ = std::make_unique<EmbreeScene>();
  // Parity rays install their filter through the intersect context.
  rtcSetSceneFlags(triangle_scene_->scene(), RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  if (triangle_count() > 0) {
    RTCGeometry geom = rtcNewGeometry(triangle_scene_->device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), vertices_.size() / 3));
    auto* ib = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(std::uint32_t), triangle_count()));
    if (!vb || !ib) {
      rtcReleaseGeometry(geom);
      throw Error("embree: cannot allocate the triangle buffers");
    }
    std::copy(vertices_.begin(), vertices_.end(), vb);
    std::copy(triangles_.begin(), triangles_.end(), ib);
    triangle_scene_->attach(geom);
  }
  triangle_scene_->commit();
}

namespace {

// The boundary pieces of the swept obstacle (see build_swept_scene), in scene coordinates.
struct SweptPieces {
  std::vector<float> face_vertices;     // offset faces: 3 vertices x y z each
  std::vector<float> capsule_vertices;  // x y z r, two per capsule
  std::vector<float> spheres;           // x y z r
};

SweptPieces swept_pieces(const std::vector<float>& vertices, const std::vector<std::uint32_t>& triangles, double r) {
  const float rf = float_at_least(r);
  const auto vertex = [&](std::uint32_t i) {
    return Vec3{vertices[3 * std::size_t(i)], vertices[3 * std::size_t(i) + 1], vertices[3 * std::size_t(i) + 2]};
  };
  SweptPieces out;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size() / 3; ++t) {
    const std::uint32_t* idx = &triangles[3 * t];
    const Vec3 a = vertex(idx[0]), b = vertex(idx[1]), c = vertex(idx[2]);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = idx[k], j = idx[(k + 1) % 3];
      edges.emplace_back(std::min(i, j), std::max(i, j));
    }
    const Vec3 n = cross(sub(b, a), sub(c, a));
    const double longest2 = std::max({norm2(sub(b, a)), norm2(sub(c, b)), norm2(sub(a, c))});
    if (longest2 == 0.0) {
      out.spheres.insert(out.spheres.end(), {float(a[0]), float(a[1]), float(a[2]), rf});
      continue;
    }
    const double n_len = std::sqrt(norm2(n));
    if (n_len <= kDegenerateNormal * longest2) continue;  // a segment: its capsules cover it
    for (const double side : {1.0, -1.0}) {
      const double s = side * double(rf) / n_len;
      for (const Vec3* v : {&a, &b, &c}) {
        for (int d = 0; d < 3; ++d) out.face_vertices.push_back(static_cast<float>((*v)[d] + s * n[d]));
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  out.capsule_vertices.reserve(8 * edges.size());
  for (const auto& [i, j] : edges) {
    const Vec3 a = vertex(i), b = vertex(j);
    // A zero-length edge adds nothing: its point is the end of another edge
    // or a collapsed triangle's sphere.
    if (a == b) continue;
    out.capsule_vertices.insert(out.capsule_vertices.end(),
                                {float(a[0]), float(a[1]), float(a[2]), rf, float(b[0]), float(b[1]), float(b[2]), rf});
  }
  return out;
}

void* new_swept_buffer(RTCGeometry geom, RTCBufferType type, RTCFormat format, std::size_t item_size,
                       std::size_t count) {
  void* p = rtcSetNewGeometryBuffer(geom, type, 0, format, item_size, count);
  if (!p) {
    rtcReleaseGeometry(geom);
    throw Error("embree: cannot allocate the swept-volume buffers");
  }
  return p;
}

// The pieces as Embree geometry: offset faces, capsules (round linear curves), spheres.
// Returns how many primitives the scene holds.
std::size_t attach_swept_pieces(EmbreeScene& scene, const SweptPieces& pieces) {
  RTCDevice device = scene.device();
  const std::size_t face_count = pieces.face_vertices.size() / 9;
  if (face_count > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * face_count));
    auto* ib = static_cast<std::uint32_t*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), face_count));
    std::copy(pieces.face_vertices.begin(), pieces.face_vertices.end(), vb);
    for (std::size_t k = 0; k < 3 * face_count; ++k) ib[k] = static_cast<std::uint32_t>(k);
    scene.attach(geom);
  }
  const std::size_t capsule_count = pieces.capsule_vertices.size() / 8;
  if (capsule_count > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* vb = static_cast<float*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 2 * capsule_count));
    auto* ib = static_cast<std::uint32_t*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT, sizeof(std::uint32_t), capsule_count));
    // No neighbour flags: every segment gets both end spheres.
    auto* flags = static_cast<std::uint8_t*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_FLAGS, RTC_FORMAT_UCHAR, sizeof(std::uint8_t), capsule_count));
    std::copy(pieces.capsule_vertices.begin(), pieces.capsule_vertices.end(), vb);
    for (std::size_t k = 0; k < capsule_count; ++k) {
      ib[k] = static_cast<std::uint32_t>(2 * k);
      flags[k] = 0;
    }
    scene.attach(geom);
  }
  const std::size_t sphere_count = pieces.spheres.size() / 4;
  if (sphere_count > 0) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* vb = static_cast<float*>(
        new_swept_buffer(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4, 4 * sizeof(float), sphere_count));
    std::copy(pieces.spheres.begin(), pieces.spheres.end(), vb);
    scene.attach(geom);
  }
  return face_count + capsule_count + sphere_count;
}

}  // namespace

void MeshCollisionChecker::build_swept_scene() {
  // The obstacle for the ball's centre is the union over triangles T of the
  // Minkowski sum T + B(r): the points within r of T. Each sum is convex and
  // closed, and a motion is only tested after both endpoints were found at
  // distance >= r from every triangle, i.e. outside every sum. A straight
  // segment between two outside points reaches a sum only by crossing its
  // boundary, and that boundary lies in the union of
  //   - the two faces: T shifted by +r and -r along its unit normal, and
  //   - the three edge capsules: points at distance exactly r from an edge
  //     (cylinder plus spherical caps, which also give the vertex spheres).
  // Every point of these pieces is itself within r of T, so the segment is
  // blocked exactly when it touches one of them: one occlusion ray against
  // offset faces (triangles) and capsules (round linear curves, whose caps
  // are spheres when the segments are flagged as having no neighbours).
  // Shared edges are added once. A triangle collapsed to a point becomes a
  // sphere.
  const SweptPieces pieces = swept_pieces(vertices_, triangles_, options_.robot_radius);
  swept_scene_ = std::make_unique<EmbreeScene>();
  const std::size_t primitives = attach_swept_pieces(*swept_scene_, pieces);
  swept_scene_->commit();
  motion_primitives_ = primitives;
}

MeshCollisionChecker::Point MeshCollisionChecker::to_scene(const double* q) const {
  return {q[0] - origin_[0], q[1] - origin_[1], q[2] - origin_[2]};
}

double MeshCollisionChecker::nearest_distance2(const Point& p, double stop_below2, double search_radius) const {
  if (triangles_.empty()) return kInfinity;
  NearestQuery state{vertices_.data(), triangles_.data(), {p[0], p[1], p[2]}, kInfinity, stop_below2};
  RTCPointQuery query;
  query.x = static_cast<float>(p[0]);
  query.y = static_cast<float>(p[1]);
  query.z = static_cast<float>(p[2]);
  query.time = 0.0f;
  query.radius = std::isfinite(search_radius) ? float_at_least(search_radius) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(triangle_scene_->scene(), &query, &context, nearest_callback, &state);
  return state.best2;
}

bool MeshCollisionChecker::inside_scene(const Point& p) const {
  if (triangles_.empty()) return false;
  // Reused per thread: a parity ray must not allocate.
  thread_local std::vector<std::uint32_t> hits;
  bool inside = false;
  for (const auto& dir : kParityDirections) {
    hits.clear();
    ParityContext context;
    rtcInitIntersectContext(&context.base);
    context.base.filter = parity_filter;
    context.hits = &hits;
    context.ambiguous = false;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(p[0]);
    rh.ray.org_y = static_cast<float>(p[1]);
    rh.ray.org_z = static_cast<float>(p[2]);
    rh.ray.dir_x = dir[0];
    rh.ray.dir_y = dir[1];
    rh.ray.dir_z = dir[2];
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(triangle_scene_->scene(), &context.base, &rh);
    // Spatial splits may report one triangle from several leaves.
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    // Inside = an odd number of crossings of some one mesh.
    for (std::uint32_t& h : hits) h = triangle_mesh_[h];
    std::sort(hits.begin(), hits.end());
    inside = false;
    for (std::size_t i = 0; i < hits.size() && !inside;) {
      std::size_t j = i;
      while (j < hits.size() && hits[j] == hits[i]) ++j;
      inside = (j - i) % 2 == 1;
      i = j;
    }
    if (!context.ambiguous) break;  // otherwise retry along the next direction
  }
  return inside;
}

bool MeshCollisionChecker::point_free_scene(const double* q, Point& p) const {
  if (!bounds_.contains(q)) return false;
  p = to_scene(q);
  const double r = options_.robot_radius;
  if (r > 0.0 && nearest_distance2(p, r * r, r) < r * r) return false;
  if (options_.solid && inside_scene(p)) return false;
  return true;
}

bool MeshCollisionChecker::point_free(const double* q) const {
  Point p;
  return point_free_scene(q, p);
}

bool MeshCollisionChecker::segment_free(const double* a, const double* b) const {
  Point pa, pb;
  if (!point_free_scene(a, pa) || !point_free_scene(b, pb)) return false;
  const float ox = float(pa[0]), oy = float(pa[1]), oz = float(pa[2]);
  const float dx = float(pb[0]) - ox, dy = float(pb[1]) - oy, dz = float(pb[2]) - oz;
  if (dx == 0.0f && dy == 0.0f && dz == 0.0f) return true;
  const EmbreeScene& scene = options_.robot_radius > 0.0 ? *swept_scene_ : *triangle_scene_;
  return embree_segment_clear(scene.scene(), ox, oy, oz, dx, dy, dz);
}

double MeshCollisionChecker::clearance(const double* q) const {
  return std::sqrt(nearest_distance2(to_scene(q), -1.0, kInfinity));
}

bool MeshCollisionChecker::inside_solid(const double* q) const {
  return inside_scene(to_scene(q));
}

namespace {
template <typename Fn>
void run_batch(std::size_t n, std::size_t grain, const Fn& fn) {
  if (n < grain) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) fn(i);
  });
}
}  // namespace

void MeshCollisionChecker::check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (configs.size() != 3 * n) throw Error("check_points: expected 3 coordinates per configuration");
  run_batch(n, kParallelGrain, [&](std::size_t i) { valid[i] = point_free(&configs[3 * i]); });
}

void MeshCollisionChecker::check_motions(std::span<const double> from, std::span<const double> to,
                                         std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (from.size() != 3 * n || to.size() != 3 * n) {
    throw Error("check_motions: expected 3 coordinates per configuration");
  }
  run_batch(n, kParallelGrain, [&](std::size_t i) { valid[i] = segment_free(&from[3 * i], &to[3 * i]); });
}

std::string MeshCollisionChecker::source_key() const {
  std::uint32_t crc = crc32(vertices_.data(), vertices_.size() * sizeof(float));
  crc = crc32(triangles_.data(), triangles_.size() * sizeof(std::uint32_t), crc);
  crc = crc32(triangle_mesh_.data(), triangle_mesh_.size() * sizeof(std::uint32_t), crc);
  // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on `" " + std::string`.
  std::string key = "meshes ";
  key += std::to_string(mesh_count_);
  key += " triangles ";
  key += std::to_string(triangle_count());
  key += " crc ";
  key += std::to_string(crc);
  key += " bounds";  // also fixes the scene origin, hence the vertices' rounding
  for (int d = 0; d < 3; ++d) {
    key += ' ';
    key += format_double(bounds_.lower[d]);
    key += ',';
    key += format_double(bounds_.upper[d]);
  }
  key += " robot-radius ";
  key += format_double(options_.robot_radius);
  key += options_.solid ? " solid 1" : " solid 0";
  return key;
}

std::string MeshCollisionChecker::describe() const {
  std::string text = "triangle meshes: ";
  text += std::to_string(triangle_count());
  text += " triangles in ";
  text += std::to_string(mesh_count_);
  text += mesh_count_ == 1 ? " mesh" : " meshes";
  text += ", robot radius ";
  text += format_double(options_.robot_radius);
  text += options_.solid ? " m, solid, " : " m, surfaces only, ";
  text += std::to_string(motion_primitives_);
  text += " motion primitives, bounds";
  for (int d = 0; d < 3; ++d) {
    text += d == 0 ? " [" : " x [";
    text += format_double(bounds_.lower[d]);
    text += ", ";
    text += format_double(bounds_.upper[d]);
    text += ']';
  }
  return text;
}

}  // namespace taws
