#pragma once
// A QR code of a text (the display page's URL) drawn with Unicode half blocks for a terminal, so
// that a tablet can open the page by pointing its camera at the screen (libqrencode).
#include <string>

namespace lightpaint {

/// Two modules per character row, dark on light with the 4-module quiet zone QR readers need.
/// Throws Error when the text is too long for a QR code.
std::string terminal_qr(const std::string& text);

}  // namespace lightpaint
