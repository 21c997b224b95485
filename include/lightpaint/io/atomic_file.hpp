#pragma once
#include <filesystem>
#include <functional>
#include <string_view>

namespace lightpaint {

/// Writes a file so that readers see either the old file or the complete new one: `write` fills
/// a temporary file in the same folder (passed its path), which is then renamed over `path`. If
/// `write` throws, the temporary is removed and the exception passes on.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Throws InputError when `path`'s folder does not exist or `path` is a folder: for a long job to
/// check before it starts what write_atomically() would refuse at its end.
void check_output_folder(const std::filesystem::path& path);

/// write_atomically() of a text.
void write_text_file(const std::filesystem::path& path, std::string_view text);

}  // namespace lightpaint
