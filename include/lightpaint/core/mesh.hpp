#pragma once
#include <array>
#include <string>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// Linear RGBA in [0, 1].
using Rgba = std::array<float, 4>;

/// An sRGB-encoded colour (as files store vertex colours) as linear light, each channel clamped
/// to [0, 1] first; alpha kept.
Rgba srgb_to_linear(const Rgba& srgb);

/// What colours a triangle: its material's texture where it has one and the triangle has
/// texture coordinates, else the triangle's vertex colours where the mesh has them, else the
/// material's own colour. The colour priority, written once (surface_color):
///   texture texel (x base colour when `color_multiplies`), else
///   vertex colour (x base colour when `color_multiplies`), else
///   base colour.
struct Material {
  std::string name;
  /// Linear RGBA. glTF's baseColorFactor, an MTL's Kd, Collada's diffuse.
  Rgba color{1.f, 1.f, 1.f, 1.f};
  /// Index into Mesh::textures, or -1: no texture, or one that could not be loaded.
  int texture = -1;
  /// The colour multiplies the texture and vertex colours (glTF's base colour factor); without,
  /// a texture or vertex colours replace it (an MTL's Kd beside a map_Kd, which exporters write
  /// as 0.8 grey).
  bool color_multiplies = false;
  /// The material has a colour of its own (false for the importer's default material): a model
  /// none of whose materials has one, with no texture and no vertex colours, has no colours.
  bool has_color = false;
  /// Its triangles carry vertex colours (false where a file gives them to other meshes only).
  bool vertex_colors = true;
};

/// The one triangle mesh type of lightpaint: positions, triangles, optional per-corner texture
/// coordinates and vertex colours, and the materials and textures that colour each triangle.
struct Mesh {
  std::vector<Vec3d> positions;
  std::vector<Triangle> triangles;
  /// Empty, or exactly 3 * triangles.size() entries: the UV of each triangle corner, in its
  /// material's texture (any texture transform already applied). Per corner (not per vertex) so
  /// texture seams survive welding of positions.
  std::vector<Vec2f> corner_uvs;
  /// Empty, or exactly 3 * triangles.size() entries: the linear RGBA vertex colour of each
  /// triangle corner.
  std::vector<Rgba> corner_colors;
  /// Empty (every triangle has material 0, or none when `materials` is empty too), or one index
  /// into `materials` per triangle.
  std::vector<std::uint32_t> triangle_materials;
  std::vector<Material> materials;
  /// sRGB-encoded images the materials refer to.
  std::vector<Image> textures;

  bool has_uv() const { return !corner_uvs.empty(); }
  bool has_vertex_colors() const { return !corner_colors.empty(); }
  /// Some triangle takes its colour from a texture.
  bool has_texture() const;
  /// The model carries colours of its own (texture, vertex colours or material colours):
  /// `--color texture` paints with them.
  bool has_colors() const;
  /// The material of triangle t, or nullptr when the mesh has none.
  const Material* material_of(std::size_t t) const;
  /// A mesh of one material with `texture` (tests, the bundled shapes).
  void set_texture(Image texture);
};

/// The linear RGBA colour of the surface at barycentric weights w (summing to 1) of triangle t,
/// by the priority Material states. White where the mesh has no colours.
Rgba surface_color(const Mesh& mesh, std::size_t t, const std::array<float, 3>& w);

/// The area-weighted mean linear RGB of the surface: each triangle's colour averaged over the
/// centres of its 16 sub-triangles (the regular 4 x 4 split) and weighted by its area.
std::array<double, 3> mean_surface_color(const Mesh& mesh);

/// About `n` points spread over the surface in proportion to area (stratified: the i-th at the
/// cumulative-area quantile (i + 1/2) / n, placed inside its triangle by a low-discrepancy
/// sequence), deterministic; at least one per triangle of non-zero area is not promised. Used to
/// measure how much of the surface a sweep covers, where vertex counts mislead (a cube's
/// vertices are all corners).
/// `total_area`, when given, receives the surface's area.
std::vector<Vec3d> surface_samples(const Mesh& mesh, std::size_t n, double* total_area = nullptr);

/// Throws InputError if the mesh breaks the invariants every algorithm relies on: at least one
/// triangle, indices in range, finite coordinates, corner UVs and colours absent or one per
/// corner, material and texture indices in range. `what` names the mesh in the message (a file
/// name, say).
void check_mesh(const Mesh& mesh, const std::string& what);

}  // namespace lightpaint
