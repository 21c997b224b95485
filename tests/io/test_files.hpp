#pragma once
// Helpers that write model files for the io tests into a fresh temporary folder.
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

}  // namespace lightpaint::test
