#pragma once
// Case-folding of file names for the io layer's format choices (private).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace lightpaint {

inline std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// ".PNG" for "a/B.PNG" as ".png".
inline std::string lower_extension(const std::filesystem::path& p) {
  return lowercase(p.extension().string());
}

}  // namespace lightpaint
