#include "lightpaint/live/qr.hpp"

#include <qrencode.h>

#include <memory>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

std::string terminal_qr(const std::string& text) {
  const std::unique_ptr<QRcode, decltype(&QRcode_free)> code(
      QRcode_encodeString8bit(text.c_str(), 0, QR_ECLEVEL_M), &QRcode_free);
  if (!code) throw Error("cannot make a QR code of \"" + text + "\" (too long?)");
  const int n = code->width, quiet = 4, size = n + 2 * quiet;
  auto dark = [&](int x, int y) {
    x -= quiet;
    y -= quiet;
    return x >= 0 && y >= 0 && x < n && y < n && (code->data[y * n + x] & 1);
  };
  // Terminals draw text light on dark: a light module is a full block, so the code reads as dark
  // modules on a light field, as printed codes are.
  std::string out;
  for (int y = 0; y < size; y += 2) {
    for (int x = 0; x < size; ++x) {
      const bool top = !dark(x, y), bottom = y + 1 < size && !dark(x, y + 1);
      out += top && bottom ? "\u2588" : top ? "\u2580" : bottom ? "\u2584" : " ";
    }
    out += '\n';
  }
  return out;
}

}  // namespace lightpaint
