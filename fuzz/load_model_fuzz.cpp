// libFuzzer target for the model-loading path: the first byte picks the format, the rest is the
// file. Whatever loads is validated and sliced, so the fuzzer reaches the slicer with odd meshes.
// The only acceptable failure is InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/slicer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kFormats[] = {"off", "obj", "stl", "ply"};
  if (size < 2) return 0;
  const std::string ext = kFormats[data[0] % (sizeof kFormats / sizeof kFormats[0])];
  lightpaint::LoadOptions options;
  options.max_triangles = 200000;  // keep each run fast
  options.load_texture = false;
  try {
    const lightpaint::Mesh mesh =
        lightpaint::load_model_from_memory(data + 1, size - 1, ext, options).mesh;
    const lightpaint::MeshReport report = lightpaint::validate(mesh);
    lightpaint::Slicer slicer(mesh);
    const lightpaint::Vec3d c = report.bbox.center();
    for (const lightpaint::Vec3d& n : {lightpaint::Vec3d(0, 0, 1), lightpaint::Vec3d(1, 1, 0)}) {
      const lightpaint::Plane plane = lightpaint::Plane::from_normal_offset(n, n.dot(c));
      const lightpaint::Contour contour = slicer.slice(plane);
      if (contour.points.size() != contour.sources.size()) __builtin_trap();
    }
  } catch (const lightpaint::InputError&) {
  }
  return 0;
}
