// Load a model and cut it with the plane through its centre, across its longest side.
//   slice_model MODEL
#include <cstdio>
#include <exception>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/slicer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: slice_model MODEL\n");
    return 2;
  }
  try {
    const lightpaint::LoadedModel loaded = lightpaint::load_model(argv[1]);
    const lightpaint::Mesh& mesh = loaded.mesh;
    lightpaint::AABB box;
    for (const lightpaint::Vec3d& p : mesh.positions) box.add(p);
    const lightpaint::Vec3d size = box.extent();
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (size[i] > size[axis]) axis = i;
    lightpaint::Vec3d normal = lightpaint::Vec3d::Zero();
    normal[axis] = 1;
    const lightpaint::Plane plane =
        lightpaint::Plane::from_normal_offset(normal, box.center()[axis]);
    const lightpaint::Contour c = lightpaint::slice(mesh, plane);
    std::printf(
        "%s: %zu triangles (%s), the plane x%d = %g cuts %zu of them: %zu polylines, "
        "%zu points\n",
        argv[1], mesh.triangles.size(), loaded.format.c_str(), axis, plane.offset,
        c.triangles_crossed, c.polylines.size(), c.points.size());
    return c.polylines.empty() ? 1 : 0;
  } catch (const lightpaint::InputError& e) {
    std::fprintf(stderr, "slice_model: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slice_model: %s\n", e.what());
    return 1;
  }
}
