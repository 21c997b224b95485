#include "lightpaint/slicing/texture.hpp"

namespace lightpaint {

SegmentUV segment_uv(const Mesh& mesh, const SegmentSource& source) {
  const Vec2f* uv = &mesh.corner_uvs.at(3 * std::size_t{source.triangle});
  auto along = [&](int k) {
    const int e = source.edge[k];
    const Vec2f& a = uv[e];
    const Vec2f& b = uv[e == 2 ? 0 : e + 1];
    return Vec2f(a + source.t[k] * (b - a));
  };
  return SegmentUV{along(0), along(1)};
}

std::array<float, 3> segment_weights(const SegmentSource& source, float f) {
  std::array<float, 3> w{0.f, 0.f, 0.f};
  for (int k = 0; k < 2; ++k) {
    const int e = source.edge[k];
    const float share = k == 0 ? 1.f - f : f;
    w[static_cast<std::size_t>(e)] += share * (1.f - source.t[k]);
    w[static_cast<std::size_t>(e == 2 ? 0 : e + 1)] += share * source.t[k];
  }
  return w;
}

Rgba segment_color(const Mesh& mesh, const SegmentSource& source, float f) {
  return surface_color(mesh, source.triangle, segment_weights(source, f));
}

nlohmann::json polylines_json(const Contour& contour, const Mesh& mesh, bool colors) {
  nlohmann::json polylines = nlohmann::json::array();
  for (std::size_t i = 0; i < contour.size(); ++i) {
    const Contour::Range& r = contour.polylines[i];
    nlohmann::json points = nlohmann::json::array();
    for (std::uint32_t k = r.begin; k < r.end; ++k) {
      const Vec3d& q = contour.points[k];
      points.push_back({q.x(), q.y(), q.z()});
    }
    nlohmann::json p = {
        {"closed", r.closed}, {"points", points}, {"length", contour.polyline(i).length()}};
    const std::uint32_t segs = r.closed ? r.end - r.begin : r.end - r.begin - 1;
    if (mesh.has_uv()) {
      nlohmann::json uvs = nlohmann::json::array();
      for (std::uint32_t k = r.begin; k < r.begin + segs; ++k) {
        const SegmentUV uv = segment_uv(mesh, contour.sources[k]);
        uvs.push_back({{uv.start.x(), uv.start.y()}, {uv.end.x(), uv.end.y()}});
      }
      p["segment_uvs"] = uvs;
    }
    if (colors) {
      nlohmann::json rgba = nlohmann::json::array();
      for (std::uint32_t k = r.begin; k < r.begin + segs; ++k) {
        const Rgba c = segment_color(mesh, contour.sources[k], 0.5f);
        rgba.push_back({linear_to_srgb(c[0]), linear_to_srgb(c[1]), linear_to_srgb(c[2]), c[3]});
      }
      p["segment_colors"] = rgba;
    }
    polylines.push_back(p);
  }
  return polylines;
}

nlohmann::json slice_json(const Slicer& slicer, const Mesh& mesh, const Plane& plane,
                          const Contour& contour, bool colors) {
  const Vec3d& n = plane.normal;
  return {{"plane", {{"normal", {n.x(), n.y(), n.z()}}, {"offset", plane.offset}}},
          {"method", std::string(to_string(slicer.method()))},
          {"octree_level", slicer.octree_level() >= 0 ? nlohmann::json(slicer.octree_level())
                                                      : nlohmann::json(nullptr)},
          {"triangles", slicer.triangle_count()},
          {"polylines", polylines_json(contour, mesh, colors)},
          {"closed_polylines", contour.closed_count()},
          {"segments", contour.segment_count()},
          {"length", contour.length()},
          {"triangles_crossed", contour.triangles_crossed}};
}

}  // namespace lightpaint
