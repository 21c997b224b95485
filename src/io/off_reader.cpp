#include "off_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "lightpaint/core/error.hpp"

namespace lightpaint::off {
namespace {

class Tokens {
 public:
  Tokens(std::string_view text, const std::string& what) : text_(text), what_(what) {}

  bool next(std::string_view& token) {
    for (;;) {
      while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
      }
      if (pos_ < text_.size() && text_[pos_] == '#') {  // comment to the end of the line
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
        continue;
      }
      break;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  std::string_view need(const char* what_is_expected) {
    std::string_view t;
    if (!next(t)) fail(std::string("the file ends early: expected ") + what_is_expected);
    return t;
  }
  double real(const char* what_is_expected) {
    const std::string_view t = need(what_is_expected);
    const std::string s(t);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) fail("'" + s + "' is not a number (" + what_is_expected + ")");
    if (!std::isfinite(v)) fail("non-finite coordinate '" + s + "'");
    return v;
  }
  std::uint64_t count(const char* what_is_expected) {
    const std::string_view t = need(what_is_expected);
    std::uint64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) {
      fail("'" + std::string(t) + "' is not a whole number (" + what_is_expected + ")");
    }
    return v;
  }
  void skip_rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(what_ + ":" + std::to_string(line_) + ": " + why +
                     "; the OFF file is corrupt or truncated");
  }

 private:
  std::string_view text_;
  const std::string& what_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace

Mesh parse(std::string_view text, const std::string& what, std::size_t max_triangles) {
  Tokens in(text, what);
  const std::string_view magic = in.need("the OFF header");
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") {
    in.fail("the first word must be OFF (or COFF, NOFF, ...), not '" + std::string(magic) + "'");
  }
  if (magic.find('4') != std::string_view::npos || magic.find('n') == 0) {
    in.fail("only 3D OFF files are read");
  }
  const bool colours = magic.find('C') != std::string_view::npos;
  const bool normals = magic.find('N') != std::string_view::npos;
  const bool texcoords = magic.find("ST") != std::string_view::npos;
  const std::uint64_t nv = in.count("the vertex count");
  const std::uint64_t nf = in.count("the face count");
  in.count("the edge count");
  // Each vertex takes at least 6 bytes of text ("0 0 0\n"), each face 8: a count that could not
  // fit in the file is a corrupt header, caught before allocating for it.
  if (nv > text.size() / 6 + 1 || nf > text.size() / 8 + 1) {
    in.fail("the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
            " faces, more than the file can hold");
  }
  Mesh mesh;
  mesh.positions.reserve(nv);
  for (std::uint64_t v = 0; v < nv; ++v) {
    const double x = in.real("a vertex x"), y = in.real("a vertex y"), z = in.real("a vertex z");
    mesh.positions.emplace_back(x, y, z);
    // Per-vertex normals, colours or texture coordinates may follow on the line: not used here.
    if (colours || normals || texcoords) in.skip_rest_of_line();
  }
  for (std::uint64_t f = 0; f < nf; ++f) {
    const std::uint64_t n = in.count("a face's corner count");
    if (n < 3 || n > 1'000'000) in.fail("a face with " + std::to_string(n) + " corners");
    std::uint32_t first = 0, prev = 0;
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::uint64_t i = in.count("a face's vertex index");
      if (i >= nv) {
        in.fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                " but there are only " + std::to_string(nv));
      }
      const auto idx = static_cast<std::uint32_t>(i);
      if (k == 0) first = idx;
      if (k >= 2) mesh.triangles.push_back({first, prev, idx});
      prev = idx;
    }
    if (mesh.triangles.size() > max_triangles) {
      in.fail("more than the limit of " + std::to_string(max_triangles) +
              " triangles; decimate the model first");
    }
    in.skip_rest_of_line();  // an optional face colour
  }
  return mesh;
}

}  // namespace lightpaint::off
