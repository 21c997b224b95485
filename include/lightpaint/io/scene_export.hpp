#pragma once
// Geometry for Blender, MeshLab and Open3D: named triangle meshes and named line sets written as
// glTF binary (.glb: a node and mesh per part, lines as LINES primitives), Wavefront OBJ (an `o`
// per part, lines as `l`) or PLY (one binary file: the parts' vertices with a colour each, their
// triangles as faces and their lines as edges; the parts' names in comments).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

struct ExportPart {
  std::string name;
  std::vector<Vec3d> points;
  std::vector<Triangle> triangles;                             ///< a mesh part
  std::vector<std::pair<std::uint32_t, std::uint32_t>> lines;  ///< a line part
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.f};            ///< linear, for glb and ply
};

struct ExportScene {
  std::vector<ExportPart> parts;
};

/// A polyline's segments: (0, 1), (1, 2), ... and (n - 1, 0) when closed.
std::vector<std::pair<std::uint32_t, std::uint32_t>> polyline_segments(std::size_t n, bool closed);

/// Throws InputError when write_scene would refuse `path` for its name or folder: for a long
/// job to check first.
void check_export_path(const std::filesystem::path& path);

/// Writes the scene by the path's extension (.glb, .obj, .ply), atomically. Throws InputError for
/// another extension, a scene without geometry or indices out of range.
void write_scene(const std::filesystem::path& path, const ExportScene& scene);

}  // namespace lightpaint
