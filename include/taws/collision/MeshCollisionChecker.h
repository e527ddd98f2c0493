#pragma once
// 3-D collision back end for a point or ball robot among triangle meshes.
// Point validity: an Embree closest-point query (clearance >= robot radius)
// and, for closed solids, a ray-parity inside test. Motion validity: one
// Embree occlusion ray along the segment, against the triangles themselves
// (radius 0) or against the boundary of the triangles grown by the radius.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "taws/collision/CollisionChecker.h"
#include "taws/collision/EmbreeScene.h"
#include "taws/collision/MeshIO.h"

namespace taws {

struct MeshCollisionOptions {
  // Metres; the robot is a ball of this radius around its centre.
  double robot_radius = 0.0;
  // The meshes are closed surfaces whose insides are obstacles too.
  bool solid = false;
  // Sampling box; left empty, the meshes' bounding box grown by bounds_margin.
  Bounds bounds;
  // Metres added on every side of the meshes' bounding box.
  double bounds_margin = 0.0;
};

class MeshCollisionChecker final : public CollisionChecker {
 public:
  // Batches smaller than this run on the calling thread.
  static constexpr std::size_t kParallelGrain = 512;

  // With `solid`, each mesh must be closed; overlapping solids belong in
  // separate meshes (inside = odd crossing count for some mesh).
  explicit MeshCollisionChecker(std::vector<TriangleMesh> meshes, MeshCollisionOptions options = {});
  ~MeshCollisionChecker() override;

  std::size_t dimension() const override { return 3; }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const override;
  void check_motions(std::span<const double> from, std::span<const double> to,
                     std::span<std::uint8_t> valid) const override;
  std::string describe() const override;

  const MeshCollisionOptions& options() const { return options_; }
  std::size_t mesh_count() const { return mesh_count_; }
  std::size_t triangle_count() const { return triangles_.size() / 3; }
  // Primitives the motion rays are cast against (triangles, or offset faces,
  // edge capsules and vertex spheres when the radius is positive).
  std::size_t motion_primitive_count() const { return motion_primitives_; }
  // A short text identifying the meshes and options (for roadmap caches).
  std::string source_key() const;

  // Single queries, world frame, without the batch machinery.
  bool point_free(const double* q) const;
  bool segment_free(const double* a, const double* b) const;
  // Distance from q to the nearest triangle (infinity when there is none).
  double clearance(const double* q) const;
  // True when q is inside one of the meshes (meaningful for closed meshes only).
  bool inside_solid(const double* q) const;

 private:
  using Point = std::array<double, 3>;  // scene coordinates
  Point to_scene(const double* q) const;
  void build_triangle_scene();
  void build_swept_scene();
  double nearest_distance2(const Point& p, double stop_below2, double search_radius) const;
  bool inside_scene(const Point& p) const;
  bool point_free_scene(const double* q, Point& p) const;

  MeshCollisionOptions options_;
  Bounds bounds_;
  std::array<double, 3> origin_{};            // scene coordinates are world minus origin_ (float precision)
  std::vector<float> vertices_;               // all meshes, scene coordinates
  std::vector<std::uint32_t> triangles_;      // indices into vertices_
  std::vector<std::uint32_t> triangle_mesh_;  // owning mesh of each triangle
  std::size_t mesh_count_ = 0;
  std::size_t motion_primitives_ = 0;
  std::unique_ptr<EmbreeScene> triangle_scene_;  // point queries, parity rays, radius-0 motions
  std::unique_ptr<EmbreeScene> swept_scene_;     // radius > 0 motions
};

}  // namespace taws
