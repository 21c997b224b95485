#include "lightpaint/io/scene_export.hpp"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

void check(const ExportScene& scene) {
  bool any = false;
  for (const ExportPart& p : scene.parts) {
    any = any || !p.triangles.empty() || !p.lines.empty();
    for (const Triangle& t : p.triangles)
      for (std::uint32_t v : t)
        if (v >= p.points.size()) throw InputError("export: part " + p.name + " has a bad index");
    for (const auto& [a, b] : p.lines)
      if (a >= p.points.size() || b >= p.points.size())
        throw InputError("export: part " + p.name + " has a bad index");
  }
  if (!any) throw InputError("export: nothing to write");
}

std::string obj_text(const ExportScene& scene) {
  std::string out = "# lightpaint export: metres\n";
  char buf[128];
  std::size_t base = 1;
  for (const ExportPart& p : scene.parts) {
    out += "o " + p.name + "\n";
    for (const Vec3d& q : p.points) {
      std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", q.x(), q.y(), q.z());
      out += buf;
    }
    for (const Triangle& t : p.triangles) {
      std::snprintf(buf, sizeof buf, "f %zu %zu %zu\n", base + t[0], base + t[1], base + t[2]);
      out += buf;
    }
    for (const auto& [a, b] : p.lines) {
      std::snprintf(buf, sizeof buf, "l %zu %zu\n", base + a, base + b);
      out += buf;
    }
    base += p.points.size();
  }
  return out;
}

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::uint8_t byte(float linear) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(linear, 0.f, 1.f) * 255));
}

std::string ply_bytes(const ExportScene& scene) {
  std::size_t nv = 0, nf = 0, ne = 0;
  for (const ExportPart& p : scene.parts)
    nv += p.points.size(), nf += p.triangles.size(), ne += p.lines.size();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment lightpaint export: metres\n";
  std::size_t first = 0;
  for (const ExportPart& p : scene.parts) {
    out += "comment part " + p.name + " vertices " + std::to_string(first) + " to " +
           std::to_string(first + p.points.size()) + "\n";
    first += p.points.size();
  }
  out += "element vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
         "property uchar green\nproperty uchar blue\nelement face " +
         std::to_string(nf) + "\nproperty list uchar int vertex_indices\nelement edge " +
         std::to_string(ne) + "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const ExportPart& p : scene.parts)
    for (const Vec3d& q : p.points) {
      put(out, static_cast<float>(q.x()));
      put(out, static_cast<float>(q.y()));
      put(out, static_cast<float>(q.z()));
      for (int c = 0; c < 3; ++c) put(out, byte(p.rgba[static_cast<std::size_t>(c)]));
    }
  std::uint32_t base = 0;
  for (const ExportPart& p : scene.parts) {
    for (const Triangle& t : p.triangles) {
      put(out, std::uint8_t{3});
      for (std::uint32_t v : t) put(out, static_cast<std::int32_t>(base + v));
    }
    base += static_cast<std::uint32_t>(p.points.size());
  }
  base = 0;
  for (const ExportPart& p : scene.parts) {
    for (const auto& [a, b] : p.lines) {
      put(out, static_cast<std::int32_t>(base + a));
      put(out, static_cast<std::int32_t>(base + b));
    }
    base += static_cast<std::uint32_t>(p.points.size());
  }
  return out;
}

std::string glb_bytes(const ExportScene& scene) {
  using nlohmann::json;
  std::string bin;
  json views = json::array(), accessors = json::array(), meshes = json::array(),
       nodes = json::array(), materials = json::array();
  const auto view = [&](const std::string& bytes, int target) {
    while (bin.size() % 4) bin.push_back('\0');
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
    if (target) v["target"] = target;
    views.push_back(v);
    bin += bytes;
    return views.size() - 1;
  };
  // A node per part (the parts' indices are the nodes'), a mesh where it has geometry.
  std::vector<json> children(scene.parts.size(), json::array());
  json roots = json::array();
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const ExportPart& p = scene.parts[i];
    if (p.parent >= static_cast<int>(i) || p.parent < -1)
      throw InputError("export: part " + p.name + " hangs from a part after it");
    if (p.parent < 0)
      roots.push_back(i);
    else
      children[static_cast<std::size_t>(p.parent)].push_back(i);
  }
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const ExportPart& p = scene.parts[i];
    json node = {{"name", p.name}};
    const Eigen::Quaterniond q(p.local.linear());
    const Vec3d t = p.local.translation();
    if (t.norm() > 0) node["translation"] = {t.x(), t.y(), t.z()};
    if (std::abs(q.w()) < 1 - 1e-15) node["rotation"] = {q.x(), q.y(), q.z(), q.w()};
    if (!children[i].empty()) node["children"] = children[i];
    if (!p.points.empty() && (!p.triangles.empty() || !p.lines.empty())) {
      std::string pos;
      Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vec3d& x : p.points) {
        for (int k = 0; k < 3; ++k) put(pos, static_cast<float>(x[k]));
        lo = lo.cwiseMin(x.cast<float>().cast<double>());
        hi = hi.cwiseMax(x.cast<float>().cast<double>());
      }
      accessors.push_back({{"bufferView", view(pos, 34962)},
                           {"componentType", 5126},
                           {"count", p.points.size()},
                           {"type", "VEC3"},
                           {"min", {lo.x(), lo.y(), lo.z()}},
                           {"max", {hi.x(), hi.y(), hi.z()}}});
      const std::size_t position = accessors.size() - 1;
      std::string idx;
      for (const Triangle& tr : p.triangles)
        for (std::uint32_t v : tr) put(idx, v);
      for (const auto& [a, b] : p.lines) put(idx, a), put(idx, b);
      accessors.push_back({{"bufferView", view(idx, 34963)},
                           {"componentType", 5125},
                           {"count", idx.size() / 4},
                           {"type", "SCALAR"}});
      json material = {{"name", p.name},
                       {"pbrMetallicRoughness",
                        {{"baseColorFactor", {p.rgba[0], p.rgba[1], p.rgba[2], p.rgba[3]}},
                         {"metallicFactor", 0}}}};
      if (p.emissive[0] > 0 || p.emissive[1] > 0 || p.emissive[2] > 0)
        material["emissiveFactor"] = {p.emissive[0], p.emissive[1], p.emissive[2]};
      if (p.rgba[3] < 1) material["alphaMode"] = "BLEND";
      materials.push_back(material);
      meshes.push_back({{"name", p.name},
                        {"primitives",
                         {{{"attributes", {{"POSITION", position}}},
                           {"indices", accessors.size() - 1},
                           {"material", materials.size() - 1},
                           {"mode", p.triangles.empty() ? 1 : 4}}}}});
      node["mesh"] = meshes.size() - 1;
    }
    nodes.push_back(node);
  }
  if (meshes.empty()) throw InputError("export: nothing to write");
  json animations = json::array();
  for (const ExportAnimation& an : scene.animations) {
    json samplers = json::array(), channels = json::array();
    for (const ExportChannel& c : an.channels) {
      if (c.part < 0 || c.part >= static_cast<int>(scene.parts.size()) || c.times.empty() ||
          c.times.size() != c.values.size())
        throw InputError("export: animation " + an.name + " has a bad channel");
      std::string in, out;
      for (float t : c.times) put(in, t);
      const int n = c.path == ExportChannel::rotation ? 4 : 3;
      for (const auto& v : c.values)
        for (int k = 0; k < n; ++k) put(out, v[static_cast<std::size_t>(k)]);
      accessors.push_back({{"bufferView", view(in, 0)},
                           {"componentType", 5126},
                           {"count", c.times.size()},
                           {"type", "SCALAR"},
                           {"min", {c.times.front()}},
                           {"max", {c.times.back()}}});
      const std::size_t input = accessors.size() - 1;
      accessors.push_back({{"bufferView", view(out, 0)},
                           {"componentType", 5126},
                           {"count", c.values.size()},
                           {"type", n == 4 ? "VEC4" : "VEC3"}});
      samplers.push_back({{"input", input},
                          {"output", accessors.size() - 1},
                          {"interpolation", c.step ? "STEP" : "LINEAR"}});
      static const char* paths[] = {"rotation", "translation", "scale"};
      channels.push_back({{"sampler", samplers.size() - 1},
                          {"target", {{"node", c.part}, {"path", paths[c.path]}}}});
    }
    animations.push_back({{"name", an.name}, {"samplers", samplers}, {"channels", channels}});
  }
  while (bin.size() % 4) bin.push_back('\0');
  // lightpaint's base frame is z up; glTF's is y up: the root turns z up into y up.
  nodes.push_back({{"name", "lightpaint base (z up)"},
                   {"rotation", {-0.7071067811865476, 0, 0, 0.7071067811865476}},
                   {"children", roots}});
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "lightpaint"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", {nodes.size() - 1}}}}},
              {"nodes", nodes},
              {"meshes", meshes},
              {"materials", materials},
              {"accessors", accessors},
              {"bufferViews", views},
              {"buffers", {{{"byteLength", bin.size()}}}}};
  if (!animations.empty()) doc["animations"] = animations;
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::string out;
  put(out, std::uint32_t{0x46546C67});  // "glTF"
  put(out, std::uint32_t{2});
  put(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  put(out, static_cast<std::uint32_t>(text.size()));
  put(out, std::uint32_t{0x4E4F534A});  // JSON
  out += text;
  put(out, static_cast<std::uint32_t>(bin.size()));
  put(out, std::uint32_t{0x004E4942});  // BIN
  out += bin;
  return out;
}

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> polyline_segments(std::size_t n, bool closed) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::size_t i = 0; i + 1 < n; ++i)
    s.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1));
  if (closed && n > 2) s.emplace_back(static_cast<std::uint32_t>(n - 1), 0u);
  return s;
}

void check_export_path(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && ext != ".obj" && ext != ".ply")
    throw InputError("--export " + path.string() +
                     ": name it .glb (Blender, glTF), .ply (MeshLab, Open3D) or .obj");
  check_output_folder(path);
}

bool ExportScene::has_hierarchy() const {
  for (const ExportPart& p : parts)
    if (p.parent >= 0 || !p.local.isApprox(Pose::Identity(), 0)) return true;
  return false;
}

void write_scene(const fs::path& path, const ExportScene& scene) {
  check_export_path(path);
  check(scene);
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && (scene.has_hierarchy() || !scene.animations.empty()))
    throw InputError("--export " + path.string() +
                     ": a scene with moving parts is written as glTF: name it .glb");
  const std::string bytes = ext == ".obj"   ? obj_text(scene)
                            : ext == ".ply" ? ply_bytes(scene)
                                            : glb_bytes(scene);
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw Error("cannot write " + path.string() + " (disk full? no permission?)");
  });
}

}  // namespace lightpaint
