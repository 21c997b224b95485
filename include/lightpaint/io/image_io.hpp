#pragma once
#include <cstdint>
#include <filesystem>

#include "lightpaint/core/image.hpp"

namespace lightpaint {

/// Decodes an image file: PNG, JPEG, TGA, BMP, PSD, GIF (its first frame), HDR, PIC or PNM, into
/// 8-bit RGBA (grey expanded, 16-bit scaled down). Throws InputError saying why if it cannot.
Image read_image(const std::filesystem::path& path);
/// Decodes image bytes in memory (an embedded texture); returns an empty image if it cannot.
Image decode_image(const void* data, std::size_t size);
/// Writes an image, format from the extension (.png, .jpg/.jpeg at quality 95, .bmp, .tga; any
/// other is an InputError), atomically: to a temporary file beside it, then renamed into place.
/// Throws Error on failure, leaving no partial file.
void write_image(const std::filesystem::path& path, const Image& image);
/// Writes 16-bit RGB pixels (`width * height * 3` values, rows top to bottom) as a .png tagged
/// linear (gAMA 1.0): a photo in linear light. Atomic as write_image.
void write_png16(const std::filesystem::path& path, int width, int height,
                 const std::uint16_t* rgb);

}  // namespace lightpaint
