// lightpaint info MODEL: what the model is made of and what is wrong with it.
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/io/model.hpp"

namespace lightpaint::cli {
namespace {

struct InfoArgs {
  std::string model;
  bool json = false;
};

int run_info(const InfoArgs& args) {
  const LoadedModel loaded = load_model(args.model);
  const MeshReport r = validate(loaded.mesh);
  nlohmann::json j = model_info_json(loaded, r);
  j["model"] = args.model;
  if (args.json) {
    print_json(j);
    return 0;
  }
  auto& o = std::cout;
  o << args.model << " (" << loaded.format << ", " << loaded.source_meshes << " mesh"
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
  return 0;
}

}  // namespace

void add_info(CLI::App& app, Action& run) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Load a model and report its statistics and defects");
  cmd->add_option("MODEL", args->model, "model file: " + supported_model_formats())->required();
  cmd->add_flag("--json", args->json, "print the report as JSON");
  cmd->callback([args, &run] { run = [args] { return run_info(*args); }; });
}

}  // namespace lightpaint::cli
