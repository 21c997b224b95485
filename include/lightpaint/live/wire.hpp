#pragma once
// The live display's frame on the wire (docs/live.md, "The frame on the wire"): a VectorFrame in
// a compact little-endian binary message that the display page draws on its canvas. Points are in
// eighths of a display pixel (int16), colours 8-bit sRGB (what a canvas takes), per point only
// when they differ.
#include <cstdint>
#include <string>
#include <vector>

#include "lightpaint/render/frame.hpp"

namespace lightpaint {

constexpr std::uint32_t kWireMagic = 0x3146504c;  // "LPF1"

struct WireHeader {
  std::uint64_t sequence = 0;
  bool lit = false;
  double pose_host_ms = 0;   ///< when the pose was measured, on the server's clock
  double ready_host_ms = 0;  ///< when the frame was ready to send
};

/// Encodes `frame` (ignored when the header is dark: a black frame) into `out` (its capacity is
/// reused). Throws InputError for a frame beyond the format (over 4096 px a side).
void encode_frame(const WireHeader& header, const VectorFrame& frame,
                  std::vector<std::uint8_t>& out);

/// The decoder the tests use (the page has its own, in JavaScript). Throws InputError for a
/// message that is not a whole, well-formed frame.
struct DecodedFrame {
  WireHeader header;
  VectorFrame frame;
  bool per_point_colour = false;
};
DecodedFrame decode_frame(const std::uint8_t* data, std::size_t size);

}  // namespace lightpaint
