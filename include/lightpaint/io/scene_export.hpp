#pragma once
// Geometry for Blender, MeshLab and Open3D: named triangle meshes and named line sets written as
// glTF binary (.glb: a node and mesh per part, lines as LINES primitives), Wavefront OBJ (an `o`
// per part, lines as `l`) or PLY (one binary file: the parts' vertices with a colour each, their
// triangles as faces and their lines as edges; the parts' names in comments). glTF also takes a
// hierarchy (each part a node with a parent and a pose in it, a part without geometry a frame)
// and animations of the nodes' rotations, translations and scales.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

struct ExportPart {
  std::string name;
  std::vector<Vec3d> points;
  std::vector<Triangle> triangles;                             ///< a mesh part
  std::vector<std::pair<std::uint32_t, std::uint32_t>> lines;  ///< a line part
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.f};            ///< linear, for glb and ply
  std::array<float, 3> emissive{0, 0, 0};                      ///< glb: light of its own
  int parent = -1;                ///< glb: the part whose node it hangs from (-1: the root)
  Pose local = Pose::Identity();  ///< glb: its pose in its parent's frame (points are in it)
};

/// One animated property of one part's node, at keyframe times (s): rotations as quaternions
/// (x, y, z, w), translations and scales as (x, y, z, unused).
struct ExportChannel {
  int part = 0;
  enum Path { rotation, translation, scale } path = rotation;
  bool step = false;  ///< STEP interpolation (held until the next key), else LINEAR
  std::vector<float> times;
  std::vector<std::array<float, 4>> values;
};

struct ExportAnimation {
  std::string name;
  std::vector<ExportChannel> channels;
};

struct ExportScene {
  std::vector<ExportPart> parts;
  std::vector<ExportAnimation> animations;  ///< glb only
  /// Whether any part hangs from another or sits off its parent's frame (glb only).
  bool has_hierarchy() const;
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
