#pragma once
// Helpers that write model files for the io tests into a fresh temporary folder.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace lightpaint::test {

inline std::filesystem::path temp_dir(const std::string& name) {
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("lightpaint-" + name + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_file(const std::filesystem::path& path,
                                        const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// Base64 (RFC 4648, padded): for data: URIs in the glTF files the tests write.
inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{static_cast<std::uint8_t>(bytes[i])} << 16) |
                            (i + 1 < bytes.size() ? std::uint8_t(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint8_t(bytes[i + 2]) : 0);
    out += k[n >> 18 & 63];
    out += k[n >> 12 & 63];
    out += i + 1 < bytes.size() ? k[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? k[n & 63] : '=';
  }
  return out;
}

}  // namespace lightpaint::test
