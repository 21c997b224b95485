#include "simple_readers.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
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
  // The numbers left on the current line (up to a comment), consumed; fails on a non-number.
  std::vector<double> rest_of_line(const char* what_is_expected) {
    std::vector<double> out;
    for (;;) {
      while (pos_ < text_.size() && text_[pos_] != '\n' &&
             std::isspace(static_cast<unsigned char>(text_[pos_])))
        ++pos_;
      if (pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '#') break;
      const std::size_t start = pos_;
      while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
      const std::string s(text_.substr(start, pos_ - start));
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end != s.c_str() + s.size() || !std::isfinite(v))
        fail("'" + s + "' is not a number (" + what_is_expected + ")");
      out.push_back(v);
    }
    skip_rest_of_line();
    return out;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(what_ + ":" + std::to_string(line_) + ": " + why +
                     "; the file is corrupt or truncated");
  }

 private:
  std::string_view text_;
  const std::string& what_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;

 public:
  std::size_t pos() const { return pos_; }
  std::size_t line() const { return line_; }
  void skip_line() {
    skip_rest_of_line();
    if (pos_ < text_.size()) ++pos_, ++line_;
  }
};

// An OFF colour of n (3 or 4) values from `at`: integers 0..255 when any exceeds 1, else reals
// in [0, 1]; sRGB-encoded in the file, linear here.
Rgba off_color(const std::vector<double>& v, std::size_t at, std::size_t n) {
  bool bytes = false;
  for (std::size_t k = 0; k < n; ++k) bytes = bytes || v[at + k] > 1;
  const auto channel = [&](std::size_t k) {
    return static_cast<float>(std::clamp(bytes ? v[at + k] / 255 : v[at + k], 0.0, 1.0));
  };
  return srgb_to_linear(Rgba{channel(0), channel(1), channel(2), n == 4 ? channel(3) : 1.f});
}

}  // namespace

Mesh parse_off(std::string_view text, const std::string& what, std::size_t max_triangles) {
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
  std::vector<Rgba> vertex_rgba;
  for (std::uint64_t v = 0; v < nv; ++v) {
    const double x = in.real("a vertex x"), y = in.real("a vertex y"), z = in.real("a vertex z");
    mesh.positions.emplace_back(x, y, z);
    if (!(colours || normals || texcoords)) continue;
    // Then, as Geomview's OFF has it: [nx ny nz] [r g b [a]] [s t].
    const std::vector<double> rest = in.rest_of_line("a vertex's normal, colour or texture");
    if (!colours) continue;
    const std::size_t at = normals ? 3 : 0;
    const std::size_t n = rest.size() - at - (texcoords ? 2 : 0);
    if (rest.size() < at + 3 || (n != 3 && n != 4))
      in.fail("vertex " + std::to_string(v) + " of a COFF file has no r g b colour");
    vertex_rgba.push_back(off_color(rest, at, n));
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
  if (!vertex_rgba.empty()) {
    mesh.corner_colors.reserve(3 * mesh.triangles.size());
    for (const Triangle& t : mesh.triangles)
      for (std::uint32_t v : t) mesh.corner_colors.push_back(vertex_rgba[v]);
  }
  return mesh;
}

namespace {

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view name, PlyType& t) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, type] : kTypes) {
    if (name == n) {
      t = type;
      return true;
    }
  }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads PLY values one at a time from the body, ascii or binary.
class PlyBody {
 public:
  PlyBody(std::string_view data, std::size_t start, int format, const std::string& what)
      : data_(data), pos_(start), format_(format), what_(what), tokens_(data.substr(start), what) {}

  double value(PlyType t) {
    if (format_ == 0) {
      std::string_view tok;
      if (!tokens_.next(tok)) fail("the file ends early");
      const std::string s(tok);
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (end != s.c_str() + s.size()) fail("'" + s + "' is not a number");
      return v;
    }
    const std::size_t n = ply_size(t);
    if (pos_ + n > data_.size()) fail("the file ends early");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool big = format_ == 2;
    if (big) std::reverse(b, b + n);  // this machine is little-endian (x86-64, arm64)
    switch (t) {
      case PlyType::i8:
        return static_cast<std::int8_t>(b[0]);
      case PlyType::u8:
        return b[0];
      case PlyType::i16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::u16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case PlyType::i32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::u32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::f32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case PlyType::f64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0;
  }
  std::size_t remaining() const { return data_.size() - pos_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(what_ + ": " + why + "; the PLY file is corrupt or truncated");
  }

 private:
  std::string_view data_;
  std::size_t pos_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  const std::string& what_;
  Tokens tokens_;
};

}  // namespace

namespace {

[[noreturn]] void ply_fail(const std::string& what, const std::string& why) {
  throw InputError(what + ": " + why + "; the PLY file is corrupt or truncated");
}

struct PlyHeader {
  int format = -1;  // 0 ascii, 1 binary little endian, 2 binary big endian
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // where the data begins
};

// The header: lines up to "end_header".
PlyHeader parse_ply_header(std::string_view data, const std::string& what) {
  auto fail = [&](const std::string& why) { ply_fail(what, why); };
  const std::size_t header_end = data.find("end_header");
  if (data.substr(0, 3) != "ply" || header_end == std::string_view::npos) {
    fail("it does not start with a PLY header ('ply' ... 'end_header')");
  }
  PlyHeader h;
  h.body = data.find('\n', header_end);
  h.body = h.body == std::string_view::npos ? data.size() : h.body + 1;
  std::istringstream header(std::string(data.substr(0, header_end)));
  std::string line;
  for (int number = 1; std::getline(header, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    const std::string where = "header line " + std::to_string(number);
    if (number == 1) {
      if (key != "ply") fail(where + ": expected 'ply'");
      continue;
    }
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string f, version;
      words >> f >> version;
      h.format = f == "ascii"                  ? 0
                 : f == "binary_little_endian" ? 1
                 : f == "binary_big_endian"    ? 2
                                               : -1;
      if (h.format < 0) fail(where + ": unknown format '" + f + "'");
    } else if (key == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size()) {
        fail(where + ": expected 'element NAME COUNT'");
      }
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) fail(where + ": a property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string ct, it;
        words >> ct >> it >> p.name;
        if (!ply_type(ct, p.count_type) || !ply_type(it, p.type) || p.name.empty()) {
          fail(where + ": expected 'property list COUNT_TYPE INDEX_TYPE NAME'");
        }
        p.list = true;
      } else {
        words >> p.name;
        if (!ply_type(type, p.type) || p.name.empty()) {
          fail(where + ": expected 'property TYPE NAME' with a PLY type, got '" + line + "'");
        }
      }
      h.elements.back().properties.push_back(p);
    } else {
      fail(where + ": unknown keyword '" + key + "'");
    }
  }
  if (h.format < 0) fail("the header has no 'format' line");
  return h;
}

// Which of an element's properties are the position, the texture coordinates, the colour and the
// face list.
struct PlyColumns {
  int x = -1, y = -1, z = -1, u = -1, v = -1, list = -1;
  int rgba[4] = {-1, -1, -1, -1};
  explicit PlyColumns(const PlyElement& e) {
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const std::string& n = e.properties[k].name;
      if (n == "x") x = k;
      if (n == "y") y = k;
      if (n == "z") z = k;
      if (n == "s" || n == "u" || n == "texture_u") u = k;
      if (n == "t" || n == "v" || n == "texture_v") v = k;
      if (n == "vertex_indices" || n == "vertex_index") list = k;
      const char* names[4][2] = {{"red", "diffuse_red"},
                                 {"green", "diffuse_green"},
                                 {"blue", "diffuse_blue"},
                                 {"alpha", "diffuse_alpha"}};
      for (int c = 0; c < 4; ++c)
        if (n == names[c][0] || n == names[c][1]) rgba[c] = k;
    }
  }
  bool has_color() const { return rgba[0] >= 0 && rgba[1] >= 0 && rgba[2] >= 0; }
};

// A colour channel as PLY files hold it: integers over their type's range (uchar 0..255, as
// MeshLab and scanners write), reals in [0, 1].
float ply_channel(PlyType t, double v) {
  switch (t) {
    case PlyType::u8:
      return static_cast<float>(v / 255.0);
    case PlyType::u16:
      return static_cast<float>(v / 65535.0);
    case PlyType::f32:
    case PlyType::f64:
      return static_cast<float>(std::clamp(v, 0.0, 1.0));
    default:
      return static_cast<float>(std::clamp(v / 255.0, 0.0, 1.0));
  }
}

// What the elements carry beside the mesh: per-vertex UVs and colours, per-face colours (sRGB,
// as files store them).
struct PlyExtras {
  std::vector<Vec2f> vertex_uv;
  std::vector<Rgba> vertex_rgba;
  std::vector<Rgba> triangle_rgba;
};

// One element's entries: vertices into mesh.positions (and their UVs and colours), faces fanned
// into triangles (and their colours); any other element read past.
void read_ply_element(PlyBody& in, const PlyElement& e, const std::string& what,
                      std::size_t max_triangles, Mesh& mesh, PlyExtras& extras) {
  auto fail = [&](const std::string& why) { ply_fail(what, why); };
  // Every element takes at least one byte of the file: a count beyond that is a corrupt header.
  if (e.count > in.remaining() + 1) {
    fail("element '" + e.name + "' declares " + std::to_string(e.count) +
         " entries, more than the file can hold");
  }
  const bool is_vertex = e.name == "vertex";
  const bool is_face = e.name == "face";
  const PlyColumns col(e);
  if (is_vertex) {
    if (col.x < 0 || col.y < 0 || col.z < 0) fail("the vertex element has no x, y and z");
    mesh.positions.reserve(e.count);
  }
  if (is_face && col.list < 0) fail("the face element has no vertex_indices list");
  std::vector<std::uint32_t> corners;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    Vec3d p = Vec3d::Zero();
    Vec2f uv = Vec2f::Zero();
    Rgba rgba{1.f, 1.f, 1.f, 1.f};
    std::size_t first_triangle = mesh.triangles.size();
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const PlyProperty& prop = e.properties[k];
      if (!prop.list) {
        const double v = in.value(prop.type);
        if (k == col.x) p.x() = v;
        if (k == col.y) p.y() = v;
        if (k == col.z) p.z() = v;
        if (k == col.u) uv.x() = static_cast<float>(v);
        if (k == col.v) uv.y() = static_cast<float>(v);
        for (int c = 0; c < 4; ++c)
          if (k == col.rgba[c]) rgba[static_cast<std::size_t>(c)] = ply_channel(prop.type, v);
        continue;
      }
      const double count = in.value(prop.count_type);
      if (!(count >= 0) || count > 1'000'000 || count > static_cast<double>(in.remaining())) {
        fail("a list of " + std::to_string(count) + " entries in element '" + e.name + "'");
      }
      const bool faces = k == col.list && is_face;
      corners.clear();
      for (int c = 0; c < static_cast<int>(count); ++c) {
        const double v = in.value(prop.type);
        if (!faces) continue;
        if (!(v >= 0) || v >= static_cast<double>(mesh.positions.size()) || v != std::floor(v)) {
          fail("face " + std::to_string(i) + " refers to vertex " + std::to_string(v) +
               " but there are " + std::to_string(mesh.positions.size()) + " vertices");
        }
        corners.push_back(static_cast<std::uint32_t>(v));
      }
      if (!faces) continue;
      if (corners.size() < 3) fail("face " + std::to_string(i) + " has fewer than 3 corners");
      first_triangle = mesh.triangles.size();
      for (std::size_t c = 2; c < corners.size(); ++c) {
        mesh.triangles.push_back({corners[0], corners[c - 1], corners[c]});
      }
      if (mesh.triangles.size() > max_triangles) {
        fail("more than the limit of " + std::to_string(max_triangles) +
             " triangles (decimate the model first)");
      }
    }
    if (is_vertex) {
      if (!p.allFinite()) {
        throw InputError(what + ": vertex " + std::to_string(i) +
                         " has a non-finite coordinate (NaN or infinity); repair the model");
      }
      mesh.positions.push_back(p);
      if (col.u >= 0 && col.v >= 0) extras.vertex_uv.push_back(uv);
      if (col.has_color()) extras.vertex_rgba.push_back(rgba);
    }
    if (is_face && col.has_color()) {
      extras.triangle_rgba.resize(first_triangle, Rgba{1.f, 1.f, 1.f, 1.f});
      extras.triangle_rgba.resize(mesh.triangles.size(), rgba);
    }
  }
}

// A MeshLab-style "comment TextureFile NAME" line of the header.
std::string ply_texture_file(std::string_view data) {
  const std::size_t header_end = data.find("end_header");
  std::istringstream header(std::string(data.substr(0, header_end)));
  std::string line;
  while (std::getline(header, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string comment, key, name;
    words >> comment >> key;
    if (comment == "comment" && (key == "TextureFile" || key == "texturefile")) {
      std::getline(words >> std::ws, name);
      return name;
    }
  }
  return {};
}

}  // namespace

Mesh parse_ply(std::string_view data, const std::string& what, std::size_t max_triangles,
               std::string* texture_file) {
  const PlyHeader header = parse_ply_header(data, what);
  PlyBody in(data, header.body, header.format, what);
  Mesh mesh;
  PlyExtras extras;
  bool have_vertices = false;
  for (const PlyElement& e : header.elements) {
    read_ply_element(in, e, what, max_triangles, mesh, extras);
    have_vertices = have_vertices || e.name == "vertex";
  }
  if (!have_vertices) ply_fail(what, "there is no vertex element");
  if (!extras.vertex_uv.empty()) {
    for (const Triangle& t : mesh.triangles) {
      for (std::uint32_t v : t) mesh.corner_uvs.push_back(extras.vertex_uv[v]);
    }
  }
  if (!extras.vertex_rgba.empty() || !extras.triangle_rgba.empty()) {
    if (extras.vertex_rgba.empty())
      extras.triangle_rgba.resize(mesh.triangles.size(), Rgba{1.f, 1.f, 1.f, 1.f});
    mesh.corner_colors.reserve(3 * mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (std::uint32_t v : mesh.triangles[t]) {
        // Vertex colours, interpolated, where the file has them; else each face's own.
        mesh.corner_colors.push_back(srgb_to_linear(
            extras.vertex_rgba.empty() ? extras.triangle_rgba[t] : extras.vertex_rgba[v]));
      }
    }
  }
  if (texture_file) *texture_file = ply_texture_file(data);
  return mesh;
}

Mesh parse_stl(std::string_view data, const std::string& what, std::size_t max_triangles) {
  Mesh mesh;
  auto add = [&](const Vec3d(&corner)[3]) {
    const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const Vec3d& c : corner) mesh.positions.push_back(c);
    mesh.triangles.push_back({base, base + 1, base + 2});
  };
  if (data.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, data.data() + 80, 4);
    if (84 + 50 * std::uint64_t{count} == data.size()) {  // binary: the size is exact
      if (count > max_triangles) {
        throw InputError(what + ": " + std::to_string(count) + " triangles is more than the " +
                         "limit of " + std::to_string(max_triangles) + "; decimate it first");
      }
      mesh.positions.reserve(3 * std::size_t{count});
      for (std::uint32_t t = 0; t < count; ++t) {
        const char* rec = data.data() + 84 + 50 * std::size_t{t} + 12;  // past the normal
        Vec3d corner[3];
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 * k, 12);
          corner[k] = Vec3d(xyz[0], xyz[1], xyz[2]);
          if (!corner[k].allFinite()) {
            throw InputError(what + ": triangle " + std::to_string(t) +
                             " has a non-finite coordinate (NaN or infinity); repair the model");
          }
        }
        add(corner);
      }
      return mesh;
    }
  }
  const std::size_t first = data.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || data.substr(first, 5) != "solid") {
    throw InputError(what +
                     ": neither ASCII STL (starting with 'solid') nor binary STL whose "
                     "size matches its triangle count; the file is corrupt or truncated");
  }
  Tokens in(data, what);
  auto expect = [&](const char* word) {
    const std::string_view t = in.need(word);
    if (t != word) in.fail("expected '" + std::string(word) + "', got '" + std::string(t) + "'");
  };
  expect("solid");
  in.skip_line();  // the solid's name
  for (;;) {
    const std::string_view t = in.need("'facet' or 'endsolid'");
    if (t == "endsolid") break;
    if (t != "facet") in.fail("expected 'facet' or 'endsolid', got '" + std::string(t) + "'");
    expect("normal");
    for (int k = 0; k < 3; ++k) in.need("a normal component");
    expect("outer");
    expect("loop");
    Vec3d corner[3];
    for (Vec3d& c : corner) {
      expect("vertex");
      const double x = in.real("x"), y = in.real("y"), z = in.real("z");
      c = Vec3d(x, y, z);
    }
    expect("endloop");
    expect("endfacet");
    add(corner);
    if (mesh.triangles.size() > max_triangles) {
      in.fail("more than the limit of " + std::to_string(max_triangles) +
              " triangles; decimate the model first");
    }
  }
  return mesh;
}

}  // namespace lightpaint
