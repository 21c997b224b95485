#include "lightpaint/io/model.hpp"

#include <assimp/importerdesc.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <tuple>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"
#include "simple_readers.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

// Triangulate polygons; validate what the importer built (catches indices out of range and
// other corruption in files); drop point and line primitives, which have no surface to slice;
// bake each material's texture transform (glTF's KHR_texture_transform...) into its UVs.
constexpr unsigned kPostProcess = aiProcess_Triangulate | aiProcess_ValidateDataStructure |
                                  aiProcess_SortByPType | aiProcess_TransformUVCoords;

Mat4d to_eigen(const aiMatrix4x4& m) {
  Mat4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// A texture reference as files carry it: %-escapes decoded (glTF URIs), backslashes as folder
// separators (files made on Windows), an optional file:// scheme.
std::string texture_reference(std::string ref) {
  if (ref.rfind("file://", 0) == 0) ref.erase(0, 7);
  std::string out;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const auto hex = [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
             : (c >= 'a' && c <= 'f')                    ? c - 'a' + 10
             : (c >= 'A' && c <= 'F')                    ? c - 'A' + 10
                                                         : -1;
    };
    if (ref[i] == '%' && i + 2 < ref.size() && hex(ref[i + 1]) >= 0 && hex(ref[i + 2]) >= 0) {
      out += static_cast<char>(hex(ref[i + 1]) * 16 + hex(ref[i + 2]));
      i += 2;
    } else {
      out += ref[i] == '\\' ? '/' : ref[i];
    }
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// `rel` under `folder`, each component matched without regard to case where the exact name is
// missing; empty when none matches.
fs::path case_insensitive(const fs::path& folder, const fs::path& rel) {
  fs::path at = folder;
  std::error_code ec;
  for (const fs::path& part : rel) {
    if (part.empty() || part == ".") continue;
    if (fs::exists(at / part, ec)) {
      at /= part;
      continue;
    }
    fs::path found;
    for (fs::directory_iterator it(at, ec), end; !ec && it != end; it.increment(ec))
      if (lower(it->path().filename().string()) == lower(part.string())) {
        found = it->path();
        break;
      }
    if (found.empty()) return {};
    at = found;
  }
  return at;
}

// Where a material's texture file is: the reference relative to the model's folder, then its
// file name alone beside the model, each exactly and then without regard to case (with a
// warning naming the match). Empty when none is a file.
fs::path find_texture_file(const fs::path& folder, const std::string& ref,
                           std::vector<std::string>& warnings) {
  const fs::path rel = texture_reference(ref);
  std::error_code ec;
  const std::vector<fs::path> tries = {rel.is_absolute() ? rel : folder / rel,
                                       folder / rel.filename()};
  for (const fs::path& f : tries)
    if (fs::is_regular_file(f, ec)) return f;
  for (const fs::path& r : {rel.is_absolute() ? fs::path() : rel, rel.filename()}) {
    if (r.empty()) continue;
    const fs::path f = case_insensitive(folder, r);
    if (!f.empty() && fs::is_regular_file(f, ec)) {
      warnings.push_back("texture '" + ref + "' not found as named; using '" + f.string() +
                         "' (the same name in another case)");
      return f;
    }
  }
  return {};
}

// An embedded texture's image: compressed bytes (PNG, JPEG...) or raw ARGB8888 texels.
Image embedded_image(const aiTexture& embedded) {
  if (embedded.mHeight == 0) return decode_image(embedded.pcData, embedded.mWidth);
  Image img;
  img.width = static_cast<int>(embedded.mWidth);
  img.height = static_cast<int>(embedded.mHeight);
  img.rgba.resize(std::size_t{embedded.mWidth} * embedded.mHeight * 4);
  for (std::size_t i = 0; i < std::size_t{embedded.mWidth} * embedded.mHeight; ++i) {
    const aiTexel& t = embedded.pcData[i];
    img.rgba[4 * i] = t.r;
    img.rgba[4 * i + 1] = t.g;
    img.rgba[4 * i + 2] = t.b;
    img.rgba[4 * i + 3] = t.a;
  }
  return img;
}

// Loads texture images once each (several materials may share one) and says what became of
// each material's reference.
struct TextureLoader {
  const aiScene* scene;  // for embedded textures; nullptr for lightpaint's own readers
  fs::path folder;       // empty for a model read from memory
  LoadedModel& out;
  std::map<std::string, int> loaded = {};  // file or embedded name -> index, -1 if it failed

  // The index of the texture `ref` names into out.mesh.textures, or -1 with the reason in
  // `use.status` (and a warning).
  int load(const std::string& ref, TextureUse& use) {
    use.reference = ref;
    const aiTexture* embedded = scene ? scene->GetEmbeddedTexture(ref.c_str()) : nullptr;
    std::string key = "embedded:" + ref;
    fs::path file;
    if (!embedded) {
      if (folder.empty())
        return fail(use, "external",
                    "is an external file of a model read "
                    "from memory");
      file = find_texture_file(folder, ref, out.warnings);
      if (file.empty()) return fail(use, "not found", "is not found next to the model");
      key = file.string();
      use.file = key;
    }
    if (const auto it = loaded.find(key); it != loaded.end()) {
      use.status = it->second >= 0 ? "loaded" : "unreadable";
      return it->second;
    }
    Image img;
    std::string why;
    if (embedded) {
      img = embedded_image(*embedded);
      if (img.empty()) why = "the embedded image cannot be decoded";
    } else {
      try {
        img = read_image(file);
      } catch (const InputError& e) {
        why = e.what();
      }
    }
    if (img.empty()) {
      loaded[key] = -1;
      return fail(use, "unreadable", "cannot be used: " + why);
    }
    out.mesh.textures.push_back(std::move(img));
    use.status = embedded ? "embedded" : "loaded";
    return loaded[key] = static_cast<int>(out.mesh.textures.size()) - 1;
  }

  int fail(TextureUse& use, const std::string& status, const std::string& why) {
    use.status = status;
    const std::string w = "texture '" + use.reference + "' of material '" + use.material + "' " +
                          why + "; its triangles take the material's colour instead";
    if (std::find(out.warnings.begin(), out.warnings.end(), w) == out.warnings.end())
      out.warnings.push_back(w);
    return -1;
  }
};

// Every mesh of the scene into one Mesh, node transforms applied; each mesh's triangles keep
// their own material (its texture, in the UV channel the material names, transforms baked in
// by aiProcess_TransformUVCoords), and their vertex colours.
struct Merger {
  const aiScene& scene;
  const LoadOptions& options;
  const std::string& what;
  bool linear_vertex_colors;  // glTF's COLOR_0 is linear; other formats store sRGB
  TextureLoader textures;
  std::size_t triangles = 0;
  bool any_uv = false;
  bool any_color = false;
  // (scene material, mesh has texture coordinates, mesh has vertex colours) -> ours.
  std::map<std::tuple<unsigned, bool, bool>, std::uint32_t> materials = {};

  LoadedModel& out() { return textures.out; }

  void count(const aiNode& node) {
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const aiMesh* m = scene.mMeshes[node.mMeshes[i]];
      if (m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) {
        triangles += m->mNumFaces;
        any_uv = any_uv || m->GetNumUVChannels() > 0;
        any_color = any_color || m->HasVertexColors(0);
      }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) count(*node.mChildren[c]);
  }

  void add(const aiNode& node, const Mat4d& parent) {
    const Mat4d T = parent * to_eigen(node.mTransformation);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) add_mesh(*scene.mMeshes[node.mMeshes[i]], T);
    for (unsigned c = 0; c < node.mNumChildren; ++c) add(*node.mChildren[c], T);
  }

  void add_mesh(const aiMesh& m, const Mat4d& T) {
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) return;
    ++out().source_meshes;
    Mesh& mesh = out().mesh;
    const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      mesh.positions.push_back((T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    const unsigned channel = uv_channel(m.mMaterialIndex);
    const bool uv = m.HasTextureCoords(channel);
    const bool colours = m.HasVertexColors(0);
    const std::uint32_t material = material_index(m.mMaterialIndex, uv, colours);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines mixed into a triangle mesh
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m.mNumVertices) {
          throw InputError(what + ": a face refers to vertex " + std::to_string(face.mIndices[k]) +
                           " of a mesh with " + std::to_string(m.mNumVertices) +
                           " vertices; the file is corrupt");
        }
        t[k] = base + face.mIndices[k];
      }
      mesh.triangles.push_back(t);
      mesh.triangle_materials.push_back(material);
      for (int k = 0; k < 3 && any_uv; ++k) {
        const aiVector3D w = uv ? m.mTextureCoords[channel][face.mIndices[k]] : aiVector3D(0, 0, 0);
        mesh.corner_uvs.emplace_back(w.x, w.y);
      }
      for (int k = 0; k < 3 && any_color; ++k) {
        const aiColor4D c = colours ? m.mColors[0][face.mIndices[k]] : aiColor4D(1, 1, 1, 1);
        mesh.corner_colors.push_back(vertex_color(c));
      }
    }
  }

  Rgba vertex_color(const aiColor4D& c) const {
    if (linear_vertex_colors) return {c.r, c.g, c.b, c.a};
    return srgb_to_linear(Rgba{c.r, c.g, c.b, c.a});
  }

  const aiMaterial* scene_material(unsigned index) const {
    return index < scene.mNumMaterials ? scene.mMaterials[index] : nullptr;
  }

  // The base-colour (else diffuse) texture's type, or aiTextureType_NONE.
  static aiTextureType colour_texture(const aiMaterial* a) {
    if (!a) return aiTextureType_NONE;
    if (a->GetTextureCount(aiTextureType_BASE_COLOR) > 0) return aiTextureType_BASE_COLOR;
    if (a->GetTextureCount(aiTextureType_DIFFUSE) > 0) return aiTextureType_DIFFUSE;
    return aiTextureType_NONE;
  }

  unsigned uv_channel(unsigned index) const {
    const aiMaterial* a = scene_material(index);
    const aiTextureType type = colour_texture(a);
    int channel = 0;
    if (type != aiTextureType_NONE) a->Get(AI_MATKEY_UVWSRC(type, 0), channel);
    return channel >= 0 && channel < AI_MAX_NUMBER_OF_TEXTURECOORDS ? static_cast<unsigned>(channel)
                                                                    : 0u;
  }

  std::uint32_t material_index(unsigned index, bool uv, bool colours) {
    const auto key = std::make_tuple(index, uv, colours);
    if (const auto it = materials.find(key); it != materials.end()) return it->second;
    Mesh& mesh = out().mesh;
    mesh.materials.push_back(convert_material(scene_material(index), uv, colours));
    return materials[key] = static_cast<std::uint32_t>(mesh.materials.size() - 1);
  }

  Material convert_material(const aiMaterial* a, bool uv, bool colours) {
    Material m;
    m.vertex_colors = colours;
    if (!a) return m;
    aiString name;
    if (a->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) m.name = name.C_Str();
    aiColor4D c;
    if (a->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS) {
      m.color = {c.r, c.g, c.b, c.a};
      m.color_multiplies = m.has_color = true;
    } else if (a->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS &&
               m.name != AI_DEFAULT_MATERIAL_NAME) {
      m.color = {c.r, c.g, c.b, 1.f};
      m.has_color = true;
    }
    const aiTextureType type = colour_texture(a);
    aiString ref;
    if (type == aiTextureType_NONE || a->GetTexture(type, 0, &ref) != AI_SUCCESS) return m;
    TextureUse use;
    use.material = m.name;
    if (!options.load_texture) {
      use.reference = ref.C_Str();
      use.status = "not loaded";
    } else if (!uv) {
      use.reference = ref.C_Str();
      textures.fail(use, "no texture coordinates",
                    "is on a mesh without texture coordinates (unwrap it in the editor)");
    } else {
      m.texture = textures.load(ref.C_Str(), use);
    }
    out().textures.push_back(use);
    if (m.texture >= 0 || m.has_color) m.has_color = true;
    return m;
  }
};

LoadedModel convert(const aiScene* scene, const Assimp::Importer& importer, const std::string& what,
                    const fs::path& folder, const std::string& ext, const LoadOptions& options) {
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown reason";
    throw InputError(what + ": cannot be read as a model (" + why +
                     "); check that the file is complete and of the format its name says");
  }
  if (!scene->mRootNode) throw InputError(what + ": the file holds no scene");
  LoadedModel out;
  Merger merger{*scene, options, what, ext == ".gltf" || ext == ".glb",
                TextureLoader{scene, folder, out}};
  merger.count(*scene->mRootNode);
  if (merger.triangles == 0) {
    throw InputError(what +
                     ": the model has no triangles (points or lines only?); export it as "
                     "a triangle or polygon mesh");
  }
  if (merger.triangles > options.max_triangles) {
    throw InputError(what + ": " + std::to_string(merger.triangles) +
                     " triangles is more than the limit of " +
                     std::to_string(options.max_triangles) + "; decimate the model first");
  }
  out.mesh.triangles.reserve(merger.triangles);
  out.mesh.triangle_materials.reserve(merger.triangles);
  merger.add(*scene->mRootNode, Mat4d::Identity());
  check_mesh(out.mesh, what);
  return out;
}

using OwnReader = Mesh (*)(std::string_view, const std::string&, std::size_t, std::string*);

Mesh read_off(std::string_view text, const std::string& what, std::size_t max, std::string*) {
  return parse_off(text, what, max);
}
Mesh read_stl(std::string_view data, const std::string& what, std::size_t max, std::string*) {
  return parse_stl(data, what, max);
}

// Formats lightpaint reads itself (src/io/simple_readers.hpp says why); the rest go to Assimp.
OwnReader own_reader(const std::string& ext) {
  if (ext == ".off") return read_off;
  if (ext == ".ply") return parse_ply;
  if (ext == ".stl") return read_stl;
  return nullptr;
}

LoadedModel read_own(OwnReader reader, std::string_view bytes, const std::string& what,
                     const std::string& ext, const fs::path& folder, const LoadOptions& options) {
  LoadedModel out;
  std::string texture_file;
  out.mesh = reader(bytes, what, options.max_triangles, &texture_file);
  out.format = ext.substr(1) + " (lightpaint's own reader)";
  out.source_meshes = 1;
  if (!texture_file.empty()) {  // a MeshLab-style PLY's texture: one material
    Material m;
    m.name = "texture";
    TextureUse use;
    use.material = m.name;
    TextureLoader textures{nullptr, folder, out};
    if (!options.load_texture) {
      use.reference = texture_file;
      use.status = "not loaded";
    } else if (!out.mesh.has_uv()) {
      use.reference = texture_file;
      textures.fail(use, "no texture coordinates", "names no texture coordinates in the file");
    } else {
      m.texture = textures.load(texture_file, use);
    }
    m.has_color = m.texture >= 0;
    out.mesh.materials.push_back(m);
    out.textures.push_back(use);
  }
  check_mesh(out.mesh, what);
  return out;
}

// Assimp's own log goes nowhere: our errors say what went wrong.
void quiet_assimp() {
  Assimp::DefaultLogger::kill();
}

}  // namespace

std::string supported_model_formats() {
  return "OBJ (+MTL), glTF 2.0 (.gltf, .glb), PLY, STL, OFF, FBX, Collada (.dae), 3DS and other "
         "formats Assimp reads";
}

LoadedModel load_model(const fs::path& path, const LoadOptions& options) {
  const std::string what = "model '" + path.string() + "'";
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw InputError(what + ": no such file; check the path");
  }
  if (fs::is_directory(status)) throw InputError(what + ": is a folder, not a model file");
  const std::uintmax_t bytes_on_disk = fs::file_size(path, ec);
  if (ec) throw InputError(what + ": cannot be read (" + ec.message() + ")");
  if (bytes_on_disk == 0) throw InputError(what + ": the file is empty");
  if (bytes_on_disk > options.max_file_bytes) {
    throw InputError(what + ": " + std::to_string(bytes_on_disk >> 20) +
                     " MiB is larger than the limit " + "of " +
                     std::to_string(options.max_file_bytes >> 20) + " MiB");
  }
  const std::string ext = lower_extension(path);
  if (const OwnReader reader = own_reader(ext)) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    if (bytes.size() != bytes_on_disk) throw InputError(what + ": cannot be read completely");
    return read_own(reader, bytes, what, ext, path.parent_path().empty() ? "." : path.parent_path(),
                    options);
  }
  quiet_assimp();
  Assimp::Importer importer;
  if (ext.empty() || !importer.IsExtensionSupported(ext)) {
    throw InputError(what + ": unknown model format '" + ext + "'; lightpaint reads " +
                     supported_model_formats());
  }
  try {
    const aiScene* scene = importer.ReadFile(path.string(), kPostProcess);
    LoadedModel out = convert(scene, importer, what,
                              path.parent_path().empty() ? "." : path.parent_path(), ext, options);
    if (const aiImporterDesc* desc =
            importer.GetImporterInfo(importer.GetImporterIndex(ext.c_str()))) {
      out.format = desc->mName;
    }
    return out;
  } catch (const std::bad_alloc&) {
    throw InputError(what + ": the file asks for more memory than there is; it is corrupt");
  } catch (const std::length_error&) {
    throw InputError(what + ": the file declares absurd sizes; it is corrupt");
  }
}

LoadedModel load_model_from_memory(const void* data, std::size_t size,
                                   const std::string& extension_hint, const LoadOptions& options) {
  const std::string what = "model (" + extension_hint + " in memory)";
  if (size == 0) throw InputError(what + ": no bytes");
  if (const OwnReader reader = own_reader("." + lowercase(extension_hint))) {
    return read_own(reader, std::string_view(static_cast<const char*>(data), size), what,
                    "." + lowercase(extension_hint), fs::path(), options);
  }
  quiet_assimp();
  Assimp::Importer importer;
  try {
    const aiScene* scene =
        importer.ReadFileFromMemory(data, size, kPostProcess, lowercase(extension_hint).c_str());
    return convert(scene, importer, what, fs::path(), "." + lowercase(extension_hint), options);
  } catch (const std::bad_alloc&) {
    throw InputError(what + ": the data asks for more memory than there is; it is corrupt");
  } catch (const std::length_error&) {
    throw InputError(what + ": the data declares absurd sizes; it is corrupt");
  }
}

namespace {

std::vector<std::size_t> triangles_per_material(const Mesh& mesh) {
  std::vector<std::size_t> n(mesh.materials.size(), 0);
  if (mesh.materials.empty()) return n;
  if (mesh.triangle_materials.empty()) n[0] = mesh.triangles.size();
  for (std::uint32_t m : mesh.triangle_materials) ++n[m];
  return n;
}

// Materials as one line each: "name: colour, texture ..., N triangles".
std::string material_line(const Material& m, std::size_t triangles, const Mesh& mesh) {
  std::ostringstream o;
  o << (m.name.empty() ? "(unnamed)" : m.name) << ": ";
  if (m.has_color)
    o << "colour " << int{srgb_byte(m.color[0])} << "," << int{srgb_byte(m.color[1])} << ","
      << int{srgb_byte(m.color[2])} << (m.color_multiplies ? " (x texture)" : "");
  else
    o << "no colour";
  if (m.texture >= 0) {
    const Image& t = mesh.textures[static_cast<std::size_t>(m.texture)];
    o << ", texture " << t.width << "x" << t.height;
  }
  if (m.vertex_colors && mesh.has_vertex_colors()) o << ", vertex colours";
  o << ", " << triangles << " triangles";
  return o.str();
}

}  // namespace

nlohmann::json model_info_json(const LoadedModel& loaded, const MeshReport& r) {
  const Vec3d size = r.bbox.extent();
  const Mesh& mesh = loaded.mesh;
  const std::vector<std::size_t> per_material = triangles_per_material(mesh);
  nlohmann::json materials = nlohmann::json::array();
  for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
    const Material& m = mesh.materials[i];
    materials.push_back({{"name", m.name},
                         {"color", m.has_color ? nlohmann::json(m.color) : nlohmann::json(nullptr)},
                         {"color_multiplies", m.color_multiplies},
                         {"texture", m.texture >= 0 ? nlohmann::json(m.texture) : nullptr},
                         {"vertex_colors", m.vertex_colors && mesh.has_vertex_colors()},
                         {"triangles", per_material[i]}});
  }
  nlohmann::json textures = nlohmann::json::array();
  for (const TextureUse& t : loaded.textures)
    textures.push_back({{"material", t.material},
                        {"reference", t.reference},
                        {"file", t.file.empty() ? nlohmann::json(nullptr) : nlohmann::json(t.file)},
                        {"status", t.status}});
  nlohmann::json images = nlohmann::json::array();
  for (const Image& t : mesh.textures) images.push_back({t.width, t.height});
  const auto mean = mean_surface_color(mesh);
  return {
      {"format", loaded.format},
      {"meshes", loaded.source_meshes},
      {"vertices", r.vertices},
      {"unique_vertices", r.unique_vertices},
      {"triangles", r.triangles},
      {"bbox_min", {r.bbox.min.x(), r.bbox.min.y(), r.bbox.min.z()}},
      {"bbox_max", {r.bbox.max.x(), r.bbox.max.y(), r.bbox.max.z()}},
      {"size", {size.x(), size.y(), size.z()}},
      {"components", r.components},
      {"closed", r.closed()},
      {"boundary_edges", r.boundary_edges},
      {"non_manifold_edges", r.non_manifold_edges},
      {"inconsistent_orientation_edges", r.inconsistent_edges},
      {"degenerate_triangles", r.degenerate_triangles},
      {"duplicate_triangles", r.duplicate_triangles},
      {"surface_area", r.surface_area},
      {"volume", r.closed() ? nlohmann::json(r.volume) : nlohmann::json(nullptr)},
      {"has_uv", r.has_uv},
      {"has_texture", r.has_texture},
      {"has_vertex_colors", r.has_vertex_colors},
      {"has_colors", r.has_colors},
      {"texture_size", images.empty() ? nlohmann::json(nullptr) : images[0]},
      {"texture_sizes", images},
      {"materials", materials},
      {"textures", textures},
      {"mean_surface_color", r.has_colors ? nlohmann::json(mean) : nlohmann::json(nullptr)},
      {"warnings", loaded.warnings},
  };
}

std::string model_info_text(const LoadedModel& loaded, const MeshReport& r) {
  const Mesh& mesh = loaded.mesh;
  std::ostringstream o;
  o << " (" << loaded.format << ", " << loaded.source_meshes << " mesh"
    << (loaded.source_meshes == 1 ? "" : "es") << ")\n";
  o << "  vertices            " << r.vertices << " (" << r.unique_vertices
    << " after welding equal positions)\n";
  o << "  triangles           " << r.triangles << "\n";
  o << "  bounding box        [" << r.bbox.min.transpose() << "] .. [" << r.bbox.max.transpose()
    << "]\n";
  o << "  size                " << r.bbox.extent().transpose() << "\n";
  o << "  components          " << r.components << "\n";
  o << "  closed (watertight) " << (r.closed() ? "yes" : "no") << "\n";
  o << "  boundary edges      " << r.boundary_edges << "\n";
  o << "  non-manifold edges  " << r.non_manifold_edges << "\n";
  o << "  flipped edges       " << r.inconsistent_edges << "\n";
  o << "  degenerate tris     " << r.degenerate_triangles << "\n";
  o << "  duplicate tris      " << r.duplicate_triangles << "\n";
  o << "  surface area        " << r.surface_area << "\n";
  if (r.closed()) o << "  volume              " << r.volume << "\n";
  o << "  texture coordinates " << (r.has_uv ? "yes" : "no") << "\n";
  o << "  vertex colours      " << (r.has_vertex_colors ? "yes" : "no") << "\n";
  o << "  textures            " << mesh.textures.size() << " loaded";
  for (const TextureUse& t : loaded.textures)
    if (t.status != "loaded" && t.status != "embedded")
      o << ", '" << t.reference << "' " << t.status;
  o << "\n";
  const std::vector<std::size_t> per_material = triangles_per_material(mesh);
  o << "  materials           " << mesh.materials.size() << "\n";
  for (std::size_t i = 0; i < mesh.materials.size(); ++i)
    o << "    " << material_line(mesh.materials[i], per_material[i], mesh) << "\n";
  if (r.has_colors) {
    const auto c = mean_surface_color(mesh);
    o << "  mean surface colour " << int{srgb_byte(static_cast<float>(c[0]))} << ","
      << int{srgb_byte(static_cast<float>(c[1]))} << "," << int{srgb_byte(static_cast<float>(c[2]))}
      << " (sRGB, area-weighted)\n";
  }
  for (const std::string& w : loaded.warnings) o << "  warning: " << w << "\n";
  return o.str();
}

}  // namespace lightpaint
