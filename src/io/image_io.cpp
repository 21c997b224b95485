#include "lightpaint/io/image_io.hpp"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"

// stb's decoders and encoders, compiled here alone and static: no symbol of theirs leaves this
// translation unit, so a program with its own copy of stb links with ours.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_NO_STDIO  // files are read here, through std::filesystem paths (any byte string)
#define STBI_MAX_DIMENSIONS 32768
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#endif
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

constexpr const char* kReadable = "PNG, JPEG, TGA, BMP, PSD, GIF, HDR, PIC or PNM";
// The largest picture decoded: 2^28 pixels (1 GiB of RGBA), four times a 16k x 16k texture.
constexpr long long kMaxPixels = 1ll << 28;

// The bytes decoded into RGBA, 8 bits a channel (16-bit files scaled down, grey expanded, HDR
// tone-mapped by stb's default gamma); `why` says what failed when the result is empty.
Image decode(const std::uint8_t* data, std::size_t size, std::string& why) {
  if (size == 0 || size > (std::size_t{1} << 31)) {
    why = size == 0 ? "the file is empty" : "the file is over 2 GiB";
    return {};
  }
  const int n = static_cast<int>(size);
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, n, &w, &h, &channels)) {
    why = stbi_failure_reason() ? stbi_failure_reason() : "unknown format";
    return {};
  }
  if (static_cast<long long>(w) * h > kMaxPixels) {
    why = std::to_string(w) + " x " + std::to_string(h) + " pixels is over 2^28";
    return {};
  }
  stbi_uc* pixels = stbi_load_from_memory(data, n, &w, &h, &channels, 4);
  if (pixels == nullptr) {
    why = stbi_failure_reason() ? stbi_failure_reason() : "corrupt image";
    return {};
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(pixels);
  return img;
}

// A PNG through libpng's simplified API (8-bit sRGB RGBA, or 16-bit linear RGB), speed over size.
void write_png(const fs::path& tmp, int width, int height, png_uint_32 format, const void* pixels,
               const fs::path& shown) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(width);
  png.height = static_cast<png_uint_32>(height);
  png.format = format;
  png.flags = PNG_IMAGE_FLAG_FAST;
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw Error("cannot write '" + shown.string() + "' (no permission?)");
  const int ok = png_image_write_to_stdio(&png, f, 0, pixels, 0, nullptr);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    const std::string why = ok ? "disk full?" : png.message;
    png_image_free(&png);
    throw Error("cannot write '" + shown.string() + "': " + why);
  }
}

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

void write_bytes(const fs::path& tmp, const std::vector<std::uint8_t>& bytes,
                 const fs::path& shown) {
  std::ofstream out(tmp, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw Error("cannot write '" + shown.string() + "' (disk full? no permission?)");
}

}  // namespace

Image read_image(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError("cannot read image '" + path.string() +
                     "': the file is missing or unreadable");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  std::string why;
  Image img = decode(bytes.data(), bytes.size(), why);
  if (img.empty()) {
    throw InputError("cannot read image '" + path.string() + "': " + why + " (lightpaint reads " +
                     kReadable + ")");
  }
  return img;
}

Image decode_image(const void* data, std::size_t size) {
  std::string why;
  return decode(static_cast<const std::uint8_t*>(data), size, why);
}

void write_image(const fs::path& path, const Image& image) {
  if (image.empty()) throw Error("write_image: the image is empty");
  if (image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw Error("write_image: the pixels do not fill width x height x 4 bytes");
  const std::string ext = lower_extension(path);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".bmp" && ext != ".tga")
    throw InputError("cannot write image '" + path.string() +
                     "': name it .png (or .jpg, .bmp, .tga)");
  write_atomically(path, [&](const fs::path& tmp) {
    if (ext == ".png") {
      write_png(tmp, image.width, image.height, PNG_FORMAT_RGBA, image.rgba.data(), path);
      return;
    }
    std::vector<std::uint8_t> bytes;
    int ok = 0;
    if (ext == ".bmp")
      ok = stbi_write_bmp_to_func(append_bytes, &bytes, image.width, image.height, 4,
                                  image.rgba.data());
    else if (ext == ".tga")
      ok = stbi_write_tga_to_func(append_bytes, &bytes, image.width, image.height, 4,
                                  image.rgba.data());
    else
      ok = stbi_write_jpg_to_func(append_bytes, &bytes, image.width, image.height, 4,
                                  image.rgba.data(), 95);
    if (!ok) throw Error("cannot encode '" + path.string() + "'");
    write_bytes(tmp, bytes, path);
  });
}

void write_png16(const fs::path& path, int width, int height, const std::uint16_t* rgb) {
  if (width <= 0 || height <= 0 || rgb == nullptr) throw Error("write_png16: the image is empty");
  if (lower_extension(path) != ".png")
    throw InputError("cannot write '" + path.string() + "': a 16-bit image is written as .png");
  write_atomically(path, [&](const fs::path& tmp) {
    write_png(tmp, width, height, PNG_FORMAT_LINEAR_RGB, rgb, path);
  });
}

}  // namespace lightpaint
