#pragma once
// Triangle meshes for the 3-D collision back end: Wavefront OBJ and PLY
// readers, an OBJ writer and box builders for tests and generated examples.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace taws {

struct TriangleMesh {
  std::vector<float> vertices;           // x y z per vertex
  std::vector<std::uint32_t> triangles;  // three vertex indices per triangle

  std::size_t vertex_count() const { return vertices.size() / 3; }
  std::size_t triangle_count() const { return triangles.size() / 3; }
};

// Reads an OBJ (`.obj`) or PLY (`.ply`: ascii, binary_little_endian or
// binary_big_endian) file chosen by its extension. Polygons are fan
// triangulated. OBJ: `v` and `f` records (negative indices and the `a/b/c`
// forms included); every other record is ignored. PLY: `element vertex` with
// x y z among its properties and `element face` with a `vertex_indices` list;
// other elements and properties are skipped. Throws Error naming the file and
// what was wrong on any malformed input (bad index, truncated data, unknown
// format, non-finite coordinate, missing element, no faces).
TriangleMesh load_mesh(const std::filesystem::path& path);

// The same from bytes already read: `extension` ".obj" or ".ply" picks the
// reader, `file` names the input in messages.
TriangleMesh parse_mesh(const std::string& data, const std::string& extension, const std::string& file);

// Writes `v` and `f` records (shortest round-tripping floats), atomically.
void save_obj(const TriangleMesh& mesh, const std::filesystem::path& path);

// Appends the closed surface of the axis-aligned box [lo, hi] (8 vertices,
// 12 triangles wound counter-clockwise seen from outside).
void append_box(TriangleMesh& mesh, const std::array<double, 3>& lo, const std::array<double, 3>& hi);
TriangleMesh make_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi);

// Appends `other`, renumbering its vertex indices.
void append_mesh(TriangleMesh& mesh, const TriangleMesh& other);

// Axis-aligned bounding box of the vertices; false when the mesh has none.
bool mesh_bounds(const TriangleMesh& mesh, std::array<double, 3>& lo, std::array<double, 3>& hi);

}  // namespace taws
