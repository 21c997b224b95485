#pragma once
#include <filesystem>

#include "lightpaint/core/image.hpp"

namespace lightpaint {

/// Decodes a PNG, JPEG, ... file; throws InputError if it cannot.
Image read_image(const std::filesystem::path& path);
/// Decodes image bytes in memory (an embedded texture); returns an empty image if it cannot.
Image decode_image(const void* data, std::size_t size);
/// Writes an image (format from the extension: .png, .jpg, ...), atomically: to a temporary file
/// beside it, then renamed into place. Throws Error on failure, leaving no partial file.
void write_image(const std::filesystem::path& path, const Image& image);

}  // namespace lightpaint
