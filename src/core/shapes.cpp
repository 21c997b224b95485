#include "lightpaint/core/shapes.hpp"

#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"

namespace lightpaint::shapes {
namespace {

using std::numbers::pi;

std::uint32_t u32(int i) {
  return static_cast<std::uint32_t>(i);
}

void require(bool ok, const char* what) {
  if (!ok) throw InputError(what);
}

}  // namespace

Mesh uv_sphere(double radius, int stacks, int slices, const Vec3d& center) {
  require(radius > 0 && stacks >= 2 && slices >= 3,
          "uv_sphere: needs radius > 0, stacks >= 2 and slices >= 3");
  Mesh m;
  m.positions.push_back(center + Vec3d(0, 0, radius));  // north pole: vertex 0
  for (int i = 1; i < stacks; ++i) {
    const double theta = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * pi * j / slices;
      m.positions.push_back(center + radius * Vec3d(std::sin(theta) * std::cos(phi),
                                                    std::sin(theta) * std::sin(phi),
                                                    std::cos(theta)));
    }
  }
  const int south = static_cast<int>(m.positions.size());
  m.positions.push_back(center + Vec3d(0, 0, -radius));
  auto ring = [&](int i, int j) { return u32(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j) {
    m.triangles.push_back({u32(south), ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  }
  return m;
}

Mesh torus(double major, double minor, int ring_segments, int tube_segments) {
  require(major > minor && minor > 0 && ring_segments >= 3 && tube_segments >= 3,
          "torus: needs major > minor > 0 and at least 3 segments each way");
  Mesh m;
  for (int i = 0; i < ring_segments; ++i) {
    const double u = 2 * pi * i / ring_segments;
    for (int j = 0; j < tube_segments; ++j) {
      const double v = 2 * pi * j / tube_segments;
      const double rho = major + minor * std::cos(v);
      m.positions.emplace_back(rho * std::cos(u), rho * std::sin(u), minor * std::sin(v));
    }
  }
  auto at = [&](int i, int j) {
    return u32((i % ring_segments) * tube_segments + (j % tube_segments));
  };
  for (int i = 0; i < ring_segments; ++i) {
    for (int j = 0; j < tube_segments; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  }
  return m;
}

Mesh box(const Vec3d& lo, const Vec3d& hi) {
  require((lo.array() < hi.array()).all(), "box: min must be below max on every axis");
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                             i & 4 ? hi.z() : lo.z());
  }
  // Each face as a quad (a, b, c, d) counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back({u32(f[0]), u32(f[1]), u32(f[2])});
    m.triangles.push_back({u32(f[0]), u32(f[2]), u32(f[3])});
  }
  return m;
}

Mesh open_cylinder(double radius, double height, int segments, int rings) {
  require(radius > 0 && height > 0 && segments >= 3 && rings >= 1,
          "open_cylinder: needs radius > 0, height > 0, segments >= 3 and rings >= 1");
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.emplace_back(radius * std::cos(phi), radius * std::sin(phi), height * i / rings);
    }
  }
  auto at = [&](int i, int j) { return u32(i * segments + (j % segments)); };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  return m;
}

Mesh tube(const std::vector<Vec3d>& centerline, double radius, int segments) {
  require(centerline.size() >= 2 && radius > 0 && segments >= 3,
          "tube: needs 2 or more centreline points, radius > 0 and segments >= 3");
  const std::size_t n = centerline.size();
  std::vector<Vec3d> tangent(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3d d = centerline[std::min(i + 1, n - 1)] - centerline[i == 0 ? 0 : i - 1];
    require(d.norm() > 0, "tube: consecutive centreline points coincide");
    tangent[i] = d.normalized();
  }
  // Parallel transport of a normal along the centreline (no twist).
  Vec3d normal = tangent[0].unitOrthogonal();
  Mesh m;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      normal -= tangent[i] * tangent[i].dot(normal);
      normal.normalize();
    }
    const Vec3d binormal = tangent[i].cross(normal);
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.push_back(centerline[i] +
                            radius * (std::cos(phi) * normal + std::sin(phi) * binormal));
    }
  }
  const std::uint32_t first_cap = static_cast<std::uint32_t>(m.positions.size());
  m.positions.push_back(centerline.front());
  m.positions.push_back(centerline.back());
  auto at = [&](std::size_t i, int j) {
    return static_cast<std::uint32_t>(i * segments + (j % segments));
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < segments; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
      m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  }
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({first_cap, at(0, j + 1), at(0, j)});
    m.triangles.push_back({first_cap + 1, at(n - 1, j), at(n - 1, j + 1)});
  }
  return m;
}

Mesh textured_quad() {
  Mesh m;
  m.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 0), Vec3d(0, 1, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const Triangle& t : m.triangles) {
    for (std::uint32_t v : t) m.corner_uvs.emplace_back(m.positions[v].x(), m.positions[v].y());
  }
  return m;
}

}  // namespace lightpaint::shapes
