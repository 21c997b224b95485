#include "lightpaint/live/wire.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

// Layout (little-endian):
//   u32 magic "LPF1" | u32 sequence | u8 flags (1 lit, 2 colour per point) | u8 r g b (one colour)
//   f64 pose_host_ms | f64 ready_host_ms | u16 width | u16 height | f32 line width (px)
//   u32 lines | u32 points | u32 polygons | u32 polygon points
//   lines x u32 (point count | closed << 31) | points x (i16 x, i16 y) in 1/8 px
//   [points x u8 r g b] | polygons x (u8 count, u8 r g b) | polygon points x (i16 x, i16 y)
namespace {
constexpr std::size_t kHeaderBytes = 4 + 4 + 4 + 8 + 8 + 2 + 2 + 4 + 16;

template <class T>
void put(std::vector<std::uint8_t>& out, T v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));  // x86-64 and ARM64 are little-endian
}

std::int16_t eighths(float v) {
  return static_cast<std::int16_t>(std::clamp(std::lround(v * 8.f), -32768L, 32767L));
}

class Cursor {
 public:
  Cursor(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  template <class T>
  T get() {
    if (at_ + sizeof(T) > n_) throw InputError("the frame message is truncated");
    T v;
    std::memcpy(&v, d_ + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::size_t left() const { return n_ - at_; }

 private:
  const std::uint8_t* d_;
  std::size_t n_, at_ = 0;
};
}  // namespace

void encode_frame(const WireHeader& h, const VectorFrame& f, std::vector<std::uint8_t>& out) {
  if (f.width > 4096 || f.height > 4096 || f.width < 0 || f.height < 0)
    throw InputError("a live frame is at most 4096 x 4096 pixels");
  out.clear();
  const bool lit = h.lit;
  const std::size_t points = lit ? f.points.size() : 0;
  std::array<std::uint8_t, 3> one{255, 255, 255};
  if (points > 0)
    for (int c = 0; c < 3; ++c) one[static_cast<std::size_t>(c)] = srgb_byte(f.rgb[0][c]);
  put<std::uint32_t>(out, kWireMagic);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(h.sequence));
  const std::size_t flags_at = out.size();  // bit 2 set below, once the colours are known
  put<std::uint8_t>(out, static_cast<std::uint8_t>(lit ? 1 : 0));
  for (std::uint8_t c : one) put<std::uint8_t>(out, c);
  put<double>(out, h.pose_host_ms);
  put<double>(out, h.ready_host_ms);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(f.width));
  put<std::uint16_t>(out, static_cast<std::uint16_t>(f.height));
  put<float>(out, f.line_width_px);
  const std::size_t lines = lit ? f.lines.size() : 0, polygons = lit ? f.polygons() : 0;
  const std::size_t polygon_points = lit ? f.polygon_points.size() : 0;
  put<std::uint32_t>(out, static_cast<std::uint32_t>(lines));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(points));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(polygons));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(polygon_points));
  for (std::size_t k = 0; k < lines; ++k) {
    const VectorFrame::Line& l = f.lines[k];
    put<std::uint32_t>(out, (l.end - l.begin) | (l.closed ? 0x80000000u : 0u));
  }
  for (std::size_t i = 0; i < points; ++i) {
    put<std::int16_t>(out, eighths(f.points[i].x()));
    put<std::int16_t>(out, eighths(f.points[i].y()));
  }
  // The colour per point, each encoded once; dropped again when every point has the first one's.
  const std::size_t colours_at = out.size();
  bool per_point = false;
  for (std::size_t i = 0; i < points; ++i)
    for (int c = 0; c < 3; ++c) {
      const std::uint8_t v = srgb_byte(f.rgb[i][c]);
      per_point |= v != one[static_cast<std::size_t>(c)];
      put<std::uint8_t>(out, v);
    }
  if (per_point)
    out[flags_at] |= 2;
  else
    out.resize(colours_at);
  for (std::size_t k = 0; k < polygons; ++k) {
    const std::uint32_t n = f.polygon_begin[k + 1] - f.polygon_begin[k];
    put<std::uint8_t>(out, static_cast<std::uint8_t>(std::min<std::uint32_t>(n, 255)));
    for (int c = 0; c < 3; ++c) put<std::uint8_t>(out, srgb_byte(f.polygon_rgb[k][c]));
  }
  for (std::size_t i = 0; i < polygon_points; ++i) {
    put<std::int16_t>(out, eighths(f.polygon_points[i].x()));
    put<std::int16_t>(out, eighths(f.polygon_points[i].y()));
  }
}

DecodedFrame decode_frame(const std::uint8_t* data, std::size_t size) {
  if (size < kHeaderBytes) throw InputError("the frame message is shorter than its header");
  Cursor c(data, size);
  DecodedFrame d;
  if (c.get<std::uint32_t>() != kWireMagic) throw InputError("not a lightpaint frame message");
  d.header.sequence = c.get<std::uint32_t>();
  const auto flags = c.get<std::uint8_t>();
  d.header.lit = flags & 1;
  d.per_point_colour = flags & 2;
  std::array<float, 3> one{};
  for (float& v : one) v = c.get<std::uint8_t>() / 255.f;
  d.header.pose_host_ms = c.get<double>();
  d.header.ready_host_ms = c.get<double>();
  VectorFrame& f = d.frame;
  f.width = c.get<std::uint16_t>();
  f.height = c.get<std::uint16_t>();
  f.line_width_px = c.get<float>();
  const auto lines = c.get<std::uint32_t>(), points = c.get<std::uint32_t>();
  const auto polygons = c.get<std::uint32_t>(), polygon_points = c.get<std::uint32_t>();
  const std::size_t need = std::size_t{lines} * 4 +
                           std::size_t{points} * (d.per_point_colour ? 7 : 4) +
                           std::size_t{polygons} * 4 + std::size_t{polygon_points} * 4;
  if (c.left() != need) throw InputError("the frame message's counts do not match its size");
  std::uint32_t at = 0;
  for (std::uint32_t k = 0; k < lines; ++k) {
    const auto v = c.get<std::uint32_t>();
    VectorFrame::Line l;
    l.begin = at;
    l.end = at + (v & 0x7fffffffu);
    l.closed = v & 0x80000000u;
    at = l.end;
    f.lines.push_back(l);
  }
  if (at != points) throw InputError("the frame message's lines do not cover its points");
  for (std::uint32_t i = 0; i < points; ++i) {
    const float x = c.get<std::int16_t>() / 8.f;
    const float y = c.get<std::int16_t>() / 8.f;
    f.points.emplace_back(x, y);
  }
  f.rgb.assign(points, one);
  if (d.per_point_colour)
    for (std::uint32_t i = 0; i < points; ++i)
      for (float& v : f.rgb[i]) v = c.get<std::uint8_t>() / 255.f;  // sRGB, as sent
  std::uint32_t pat = 0;
  if (polygons > 0) f.polygon_begin.push_back(0);
  for (std::uint32_t k = 0; k < polygons; ++k) {
    pat += c.get<std::uint8_t>();
    f.polygon_begin.push_back(pat);
    std::array<float, 3> rgb{};
    for (float& v : rgb) v = c.get<std::uint8_t>() / 255.f;
    f.polygon_rgb.push_back(rgb);
  }
  if (pat != polygon_points)
    throw InputError("the frame message's polygons do not cover their points");
  for (std::uint32_t i = 0; i < polygon_points; ++i) {
    const float x = c.get<std::int16_t>() / 8.f;
    const float y = c.get<std::int16_t>() / 8.f;
    f.polygon_points.emplace_back(x, y);
  }
  return d;
}

}  // namespace lightpaint
