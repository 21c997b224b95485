#include "lightpaint/io/model.hpp"

#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <new>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"
#include "simple_readers.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

// Triangulate polygons; validate what the importer built (catches indices out of range and
// other corruption in files); drop point and line primitives, which have no surface to slice.
constexpr unsigned kPostProcess =
    aiProcess_Triangulate | aiProcess_ValidateDataStructure | aiProcess_SortByPType;

Mat4d to_eigen(const aiMatrix4x4& m) {
  Mat4d out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

struct Merger {
  const aiScene& scene;
  const LoadOptions& options;
  const std::string& what;
  LoadedModel& out;
  std::size_t triangles = 0;
  bool any_uv = false;
  int textured_material = -1;

  void count(const aiNode& node) {
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const aiMesh* m = scene.mMeshes[node.mMeshes[i]];
      if (m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) {
        triangles += m->mNumFaces;
        any_uv = any_uv || m->HasTextureCoords(0);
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
    ++out.source_meshes;
    Mesh& mesh = out.mesh;
    const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D& p = m.mVertices[v];
      mesh.positions.push_back((T * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    const bool uv = m.HasTextureCoords(0);
    if (uv && options.load_texture && textured_material < 0 && material_texture(m.mMaterialIndex)) {
      textured_material = static_cast<int>(m.mMaterialIndex);
    } else if (uv && textured_material >= 0 &&
               static_cast<int>(m.mMaterialIndex) != textured_material &&
               material_texture(m.mMaterialIndex)) {
      warn_once(
          "the model uses several textures; only the first one is loaded, so other parts "
          "take colours from it: bake the textures into one atlas for coloured painting");
    }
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
      if (any_uv) {
        for (int k = 0; k < 3; ++k) {
          const aiVector3D w = uv ? m.mTextureCoords[0][face.mIndices[k]] : aiVector3D(0, 0, 0);
          mesh.corner_uvs.emplace_back(w.x, w.y);
        }
      }
    }
  }

  bool material_texture(unsigned index) const {
    if (index >= scene.mNumMaterials) return false;
    const aiMaterial* mat = scene.mMaterials[index];
    return mat->GetTextureCount(aiTextureType_DIFFUSE) > 0 ||
           mat->GetTextureCount(aiTextureType_BASE_COLOR) > 0;
  }

  void warn_once(const std::string& w) {
    if (std::find(out.warnings.begin(), out.warnings.end(), w) == out.warnings.end()) {
      out.warnings.push_back(w);
    }
  }
};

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

void load_texture(const aiScene& scene, int material, const fs::path& folder, LoadedModel& out) {
  const aiMaterial* mat = scene.mMaterials[material];
  aiString name;
  if (mat->GetTexture(aiTextureType_BASE_COLOR, 0, &name) != AI_SUCCESS &&
      mat->GetTexture(aiTextureType_DIFFUSE, 0, &name) != AI_SUCCESS) {
    return;
  }
  const std::string ref = name.C_Str();
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(ref.c_str())) {
    if (embedded->mHeight == 0) {  // compressed (PNG, JPEG...) bytes
      out.mesh.texture = decode_image(embedded->pcData, embedded->mWidth);
    } else {  // raw ARGB8888 texels
      Image& img = out.mesh.texture;
      img.width = static_cast<int>(embedded->mWidth);
      img.height = static_cast<int>(embedded->mHeight);
      img.rgba.resize(std::size_t{embedded->mWidth} * embedded->mHeight * 4);
      for (std::size_t i = 0; i < std::size_t{embedded->mWidth} * embedded->mHeight; ++i) {
        const aiTexel& t = embedded->pcData[i];
        img.rgba[4 * i] = t.r;
        img.rgba[4 * i + 1] = t.g;
        img.rgba[4 * i + 2] = t.b;
        img.rgba[4 * i + 3] = t.a;
      }
    }
    if (out.mesh.texture.empty()) {
      out.warnings.push_back("the embedded texture could not be decoded; loaded without it");
    }
    return;
  }
  if (folder.empty()) {
    out.warnings.push_back("texture '" + ref + "' is an external file; loaded without it");
    return;
  }
  fs::path file = find_texture_file(folder, ref, out.warnings);
  if (file.empty()) {
    out.warnings.push_back("texture '" + ref + "' not found next to the model; loaded without it");
    return;
  }
  try {
    out.mesh.texture = read_image(file);
  } catch (const InputError&) {
    out.warnings.push_back("texture '" + file.string() +
                           "' is not a readable image; loaded "
                           "without it");
  }
}

LoadedModel convert(const aiScene* scene, const Assimp::Importer& importer, const std::string& what,
                    const fs::path& folder, const LoadOptions& options) {
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown reason";
    throw InputError(what + ": cannot be read as a model (" + why +
                     "); check that the file is complete and of the format its name says");
  }
  if (!scene->mRootNode) throw InputError(what + ": the file holds no scene");
  LoadedModel out;
  Merger merger{*scene, options, what, out};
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
  merger.add(*scene->mRootNode, Mat4d::Identity());
  if (merger.textured_material >= 0) load_texture(*scene, merger.textured_material, folder, out);
  check_mesh(out.mesh, what);
  return out;
}

using OwnReader = Mesh (*)(std::string_view, const std::string&, std::size_t);

// Formats lightpaint reads itself (src/io/simple_readers.hpp says why); the rest go to Assimp.
OwnReader own_reader(const std::string& ext) {
  if (ext == ".off") return parse_off;
  if (ext == ".ply") return parse_ply;
  if (ext == ".stl") return parse_stl;
  return nullptr;
}

LoadedModel read_own(OwnReader reader, std::string_view bytes, const std::string& what,
                     const std::string& ext, const LoadOptions& options) {
  LoadedModel out;
  out.mesh = reader(bytes, what, options.max_triangles);
  out.format = ext.substr(1) + " (lightpaint's own reader)";
  out.source_meshes = 1;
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
    return read_own(reader, bytes, what, ext, options);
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
                              path.parent_path().empty() ? "." : path.parent_path(), options);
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
                    "." + lowercase(extension_hint), options);
  }
  quiet_assimp();
  Assimp::Importer importer;
  try {
    const aiScene* scene =
        importer.ReadFileFromMemory(data, size, kPostProcess, lowercase(extension_hint).c_str());
    return convert(scene, importer, what, fs::path(), options);
  } catch (const std::bad_alloc&) {
    throw InputError(what + ": the data asks for more memory than there is; it is corrupt");
  } catch (const std::length_error&) {
    throw InputError(what + ": the data declares absurd sizes; it is corrupt");
  }
}

nlohmann::json model_info_json(const LoadedModel& loaded, const MeshReport& r) {
  const Vec3d size = r.bbox.extent();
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
      {"texture_size", r.has_texture ? nlohmann::json::array(
                                           {loaded.mesh.texture.width, loaded.mesh.texture.height})
                                     : nlohmann::json(nullptr)},
      {"warnings", loaded.warnings},
  };
}

std::string model_info_text(const LoadedModel& loaded, const MeshReport& r) {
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
  o << "  texture             "
    << (r.has_texture ? std::to_string(loaded.mesh.texture.width) + "x" +
                            std::to_string(loaded.mesh.texture.height)
                      : std::string("none"))
    << "\n";
  for (const std::string& w : loaded.warnings) o << "  warning: " << w << "\n";
  return o.str();
}

}  // namespace lightpaint
