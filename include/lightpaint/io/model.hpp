#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/mesh_validation.hpp"

namespace lightpaint {

struct LoadOptions {
  /// Files larger than this are refused before reading (a model is not a disk image).
  std::uintmax_t max_file_bytes = std::uintmax_t{4} << 30;
  /// Models with more triangles than this are refused (memory: ~150 bytes per triangle when
  /// sliced).
  std::size_t max_triangles = 100'000'000;
  /// Load each material's diffuse / base-colour texture.
  bool load_texture = true;
};

/// What a material's colour texture was and what became of it.
struct TextureUse {
  std::string material;   ///< the material's name
  std::string reference;  ///< as the file names it
  std::string file;       ///< the file found for it (empty when embedded or not found)
  /// "loaded", "embedded", "not found", "unreadable", "no texture coordinates" (the material's
  /// mesh has none), "external" (a model read from memory names a file), "not loaded"
  /// (LoadOptions::load_texture off).
  std::string status;
};

struct LoadedModel {
  Mesh mesh;
  std::vector<TextureUse> textures;   ///< one per material with a colour texture
  std::string format;                 ///< the importer that read it, e.g. "Wavefront Object"
  std::size_t source_meshes = 0;      ///< meshes merged (each node instance counts)
  std::vector<std::string> warnings;  ///< things a user should know (texture not found, ...)
};

/// Reads OBJ (+MTL, textures), glTF 2.0 / GLB, PLY, STL (ASCII and binary), OFF, FBX, Collada and
/// the other formats Assimp knows, merging every mesh of the scene with its node transforms
/// applied, polygons triangulated. Throws InputError saying what is wrong and what to do for a
/// missing, unreadable, unknown, corrupt, empty or absurd file.
LoadedModel load_model(const std::filesystem::path& path, const LoadOptions& options = {});

/// The same from bytes in memory; `extension_hint` ("obj", "stl", ...) picks the format.
LoadedModel load_model_from_memory(const void* data, std::size_t size,
                                   const std::string& extension_hint,
                                   const LoadOptions& options = {});

/// Extensions lightpaint is tested with, for messages and `--help`.
std::string supported_model_formats();

/// What `lightpaint info --json` reports of a loaded model and its check (`report`, from
/// validate(loaded.mesh)): format, meshes, counts, bounding box and size (model units), defects,
/// surface_area, volume (null unless closed), texture coordinates and texture, warnings.
nlohmann::json model_info_json(const LoadedModel& loaded, const MeshReport& report);
/// The same for people, one line each, after the model's name: " (format, N meshes)\n  ...".
std::string model_info_text(const LoadedModel& loaded, const MeshReport& report);

}  // namespace lightpaint
