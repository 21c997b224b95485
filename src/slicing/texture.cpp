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

std::array<float, 4> segment_color(const Mesh& mesh, const SegmentSource& source, float f) {
  const SegmentUV uv = segment_uv(mesh, source);
  const Vec2f at = uv.start + f * (uv.end - uv.start);
  return mesh.texture.sample(at.x(), at.y());
}

}  // namespace lightpaint
