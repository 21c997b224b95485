#include "lightpaint/io/atomic_file.hpp"

#include <fstream>
#include <random>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

void check_output_folder(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError("cannot write '" + path.string() + "': folder '" + dir.string() +
                     "' does not exist; create it first");
  if (fs::is_directory(path, ec))
    throw InputError("cannot write '" + path.string() + "': it is a folder; give a file's name");
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  check_output_folder(path);
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  std::random_device rd;
  // Keep the extension last: image writers choose the format by it.
  const fs::path tmp = dir / ("." + path.stem().string() + ".tmp" + std::to_string(rd() % 1000000) +
                              path.extension().string());
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot write '" + path.string() + "': " + ec.message());
  }
}

void write_text_file(const std::filesystem::path& path, std::string_view text) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw Error("cannot write '" + path.string() + "' (disk full? no permission?)");
  });
}

}  // namespace lightpaint
