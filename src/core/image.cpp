#include "lightpaint/core/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lightpaint {

std::array<float, 4> Image::sample(float u, float v) const {
  if (empty()) return {0.f, 0.f, 0.f, 0.f};
  u -= std::floor(u);
  v -= std::floor(v);
  // Texel centres sit at (i + 0.5) / width; rows are stored top-down, v grows upward.
  const float x = u * static_cast<float>(width) - 0.5f;
  const float y = (1.f - v) * static_cast<float>(height) - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  auto wrap = [](int i, int n) { return ((i % n) + n) % n; };
  const int x0 = wrap(static_cast<int>(fx), width);
  const int x1 = wrap(static_cast<int>(fx) + 1, width);
  const int y0 = wrap(static_cast<int>(fy), height);
  const int y1 = wrap(static_cast<int>(fy) + 1, height);
  std::array<float, 4> out{};
  for (int c = 0; c < 4; ++c) {
    auto at = [&](int xi, int yi) {
      return static_cast<float>(rgba[(static_cast<std::size_t>(yi) * width + xi) * 4 + c]) / 255.f;
    };
    const float top = at(x0, y0) * (1.f - ax) + at(x1, y0) * ax;
    const float bottom = at(x0, y1) * (1.f - ax) + at(x1, y1) * ax;
    out[c] = top * (1.f - ay) + bottom * ay;
  }
  return out;
}

Image side_by_side(const Image& left, const Image& right) {
  Image out;
  out.width = left.width + right.width;
  out.height = std::max(left.height, right.height);
  out.rgba.assign(static_cast<std::size_t>(out.width) * out.height * 4, 0);
  for (std::size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 255;
  auto copy = [&](const Image& from, int x0) {
    for (int y = 0; y < from.height; ++y)
      std::memcpy(&out.rgba[(static_cast<std::size_t>(y) * out.width + x0) * 4],
                  &from.rgba[static_cast<std::size_t>(y) * from.width * 4],
                  static_cast<std::size_t>(from.width) * 4);
  };
  copy(left, 0);
  copy(right, left.width);
  return out;
}

float srgb_to_linear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float linear) {
  const float c = std::clamp(linear, 0.f, 1.f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

std::uint8_t srgb_byte(float linear) {
  return static_cast<std::uint8_t>(std::lround(linear_to_srgb(linear) * 255));
}

Hsv hsv_of_linear(const std::array<double, 3>& rgb) {
  const double peak = std::max({rgb[0], rgb[1], rgb[2]});
  const double scale = peak > 1 ? 1 / peak : 1;
  std::array<double, 3> s{};
  for (int c = 0; c < 3; ++c) s[c] = linear_to_srgb(static_cast<float>(rgb[c] * scale));
  const double hi = std::max({s[0], s[1], s[2]}), lo = std::min({s[0], s[1], s[2]});
  Hsv out;
  out.value = hi;
  out.saturation = hi > 0 ? (hi - lo) / hi : 0;
  if (hi - lo <= 0) return out;
  const double d = hi - lo;
  double h = hi == s[0]   ? (s[1] - s[2]) / d
             : hi == s[1] ? 2 + (s[2] - s[0]) / d
                          : 4 + (s[0] - s[1]) / d;
  h *= 60;
  out.hue_deg = h < 0 ? h + 360 : h;
  return out;
}

double hue_distance_deg(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180 ? 360 - d : d;
}

}  // namespace lightpaint
