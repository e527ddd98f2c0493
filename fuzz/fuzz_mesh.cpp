// The OBJ and PLY mesh readers: the first byte picks the format (even: OBJ,
// odd: PLY), the rest is the file.
#include "fuzz/FuzzSupport.h"
#include "taws/collision/MeshIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  if (size == 0) return 0;
  const char* extension = data[0] % 2 == 0 ? ".obj" : ".ply";
  fuzz::expect_clean([&] {
    const TriangleMesh mesh = parse_mesh(fuzz::bytes(data + 1, size - 1), extension, "fuzz/mesh");
    // What is accepted is consistent: whole triangles, indices within the vertices.
    if (mesh.vertices.size() % 3 != 0 || mesh.triangles.size() % 3 != 0) __builtin_trap();
    for (std::uint32_t v : mesh.triangles)
      if (v >= mesh.vertex_count()) __builtin_trap();
  });
  return 0;
}
