#include "lightpaint/core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

Rgba srgb_to_linear(const Rgba& c) {
  return {srgb_to_linear(std::clamp(c[0], 0.f, 1.f)), srgb_to_linear(std::clamp(c[1], 0.f, 1.f)),
          srgb_to_linear(std::clamp(c[2], 0.f, 1.f)), c[3]};
}

bool Mesh::has_texture() const {
  if (!has_uv()) return false;
  for (const Material& m : materials)
    if (m.texture >= 0) return true;
  return false;
}

bool Mesh::has_colors() const {
  if (has_texture() || has_vertex_colors()) return true;
  for (const Material& m : materials)
    if (m.has_color) return true;
  return false;
}

const Material* Mesh::material_of(std::size_t t) const {
  if (materials.empty()) return nullptr;
  return &materials[triangle_materials.empty() ? 0 : triangle_materials[t]];
}

void Mesh::set_texture(Image texture) {
  textures = {std::move(texture)};
  Material m;
  m.name = "texture";
  m.texture = 0;
  m.has_color = true;
  materials = {m};
  triangle_materials.clear();
}

Rgba surface_color(const Mesh& mesh, std::size_t t, const std::array<float, 3>& w) {
  const Material* m = mesh.material_of(t);
  Rgba c{1.f, 1.f, 1.f, 1.f};
  bool own = false;  // a texture or vertex colours gave the colour
  if (m && m->texture >= 0 && mesh.has_uv()) {
    const Vec2f* uv = &mesh.corner_uvs[3 * t];
    const Vec2f at = w[0] * uv[0] + w[1] * uv[1] + w[2] * uv[2];
    const auto texel = mesh.textures[static_cast<std::size_t>(m->texture)].sample(at.x(), at.y());
    for (int k = 0; k < 3; ++k) c[k] = srgb_to_linear(texel[k]);
    c[3] = texel[3];
    own = true;
  } else if (mesh.has_vertex_colors() && (!m || m->vertex_colors)) {
    const Rgba* v = &mesh.corner_colors[3 * t];
    for (int k = 0; k < 4; ++k) c[k] = w[0] * v[0][k] + w[1] * v[1][k] + w[2] * v[2][k];
    own = true;
  }
  if (m && (!own || m->color_multiplies)) {
    for (int k = 0; k < 4; ++k) c[k] = own ? c[k] * m->color[k] : m->color[k];
  }
  return c;
}

std::array<double, 3> mean_surface_color(const Mesh& mesh) {
  std::array<double, 3> sum{0, 0, 0};
  double area = 0;
  constexpr int n = 4;  // each triangle split n x n; its sub-triangles' centres sampled
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    const Vec3d& a = mesh.positions[tri[0]];
    const double A = 0.5 * (mesh.positions[tri[1]] - a).cross(mesh.positions[tri[2]] - a).norm();
    if (!(A > 0)) continue;
    std::array<double, 3> tsum{0, 0, 0};
    int count = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        // Upward sub-triangle (i, j), and the downward one beside it where there is one.
        for (int down = 0; down < (i + j + 1 < n ? 2 : 1); ++down) {
          const float u = down ? (i + 2.f / 3) / n : (i + 1.f / 3) / n;
          const float v = down ? (j + 2.f / 3) / n : (j + 1.f / 3) / n;
          const Rgba c = surface_color(mesh, t, {1.f - u - v, u, v});
          for (int k = 0; k < 3; ++k) tsum[k] += c[k];
          ++count;
        }
      }
    }
    for (int k = 0; k < 3; ++k) sum[k] += A * tsum[k] / count;
    area += A;
  }
  if (area > 0)
    for (double& s : sum) s /= area;
  return sum;
}

std::vector<Vec3d> surface_samples(const Mesh& mesh, std::size_t n, double* total_area) {
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3d& a = mesh.positions[t[0]];
    total += 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
    cumulative.push_back(total);
  }
  if (total_area) *total_area = total;
  std::vector<Vec3d> out;
  if (!(total > 0) || n == 0) return out;
  out.reserve(n);
  // R2 (the plastic number's) sequence for the place inside each triangle.
  constexpr double g = 1.32471795724474602596;
  const double a1 = 1 / g, a2 = 1 / (g * g);
  for (std::size_t i = 0; i < n; ++i) {
    const double at = (static_cast<double>(i) + 0.5) / static_cast<double>(n) * total;
    const std::size_t t = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
    const Triangle& tri = mesh.triangles[std::min(t, cumulative.size() - 1)];
    double u = std::fmod(0.5 + a1 * static_cast<double>(i), 1.0);
    double v = std::fmod(0.5 + a2 * static_cast<double>(i), 1.0);
    if (u + v > 1) u = 1 - u, v = 1 - v;  // folded into the triangle
    const Vec3d& p0 = mesh.positions[tri[0]];
    out.push_back(p0 + u * (mesh.positions[tri[1]] - p0) + v * (mesh.positions[tri[2]] - p0));
  }
  return out;
}

void check_mesh(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) {
    throw InputError(what +
                     ": the model has no triangles (points or lines only?); export it as a "
                     "triangle or polygon mesh");
  }
  const std::size_t n = mesh.positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.positions[i].allFinite()) {
      throw InputError(what + ": vertex " + std::to_string(i) +
                       " has a non-finite coordinate (NaN or infinity); repair the model in its "
                       "editor or re-export it");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= n) {
        throw InputError(what + ": triangle " + std::to_string(t) + " refers to vertex " +
                         std::to_string(v) + " but there are only " + std::to_string(n) +
                         " vertices; the file is corrupt or truncated");
      }
    }
  }
  if (!mesh.corner_uvs.empty() && mesh.corner_uvs.size() != 3 * mesh.triangles.size()) {
    throw InputError(what + ": texture coordinates must be given for every triangle corner");
  }
  for (const Vec2f& uv : mesh.corner_uvs) {
    if (!uv.allFinite()) throw InputError(what + ": a texture coordinate is NaN or infinite");
  }
  if (!mesh.corner_colors.empty() && mesh.corner_colors.size() != 3 * mesh.triangles.size()) {
    throw InputError(what + ": vertex colours must be given for every triangle corner");
  }
  for (const Rgba& c : mesh.corner_colors) {
    for (float v : c)
      if (!std::isfinite(v)) throw InputError(what + ": a vertex colour is NaN or infinite");
  }
  if (!mesh.triangle_materials.empty()) {
    if (mesh.triangle_materials.size() != mesh.triangles.size())
      throw InputError(what + ": materials must be given for every triangle");
    for (std::uint32_t m : mesh.triangle_materials)
      if (m >= mesh.materials.size())
        throw InputError(what + ": a triangle refers to material " + std::to_string(m) + " of " +
                         std::to_string(mesh.materials.size()) + "; the file is corrupt");
  }
  for (const Material& m : mesh.materials) {
    if (m.texture >= static_cast<int>(mesh.textures.size()))
      throw InputError(what + ": material '" + m.name + "' refers to a texture it does not have");
  }
}

}  // namespace lightpaint
