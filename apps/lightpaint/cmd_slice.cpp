// lightpaint slice MODEL --normal n --offset d: the contour of one plane.
#include <chrono>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/io/scene_export.hpp"
#include "lightpaint/planning/plan_export.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "lightpaint/slicing/texture.hpp"

namespace lightpaint::cli {
namespace {

struct SliceArgs {
  std::string model;
  std::string normal = "0,0,1";
  double offset = 0;
  std::string method = "auto";
  int octree_level = -1;
  bool json = false;
  bool colors = false;
  std::string svg, export_file;
};

int run_slice(const SliceArgs& args) {
  const Plane plane = Plane::from_normal_offset(parse_vec3(args.normal, "--normal"), args.offset);
  SlicerOptions options;
  options.method = parse_slice_method(args.method);
  options.octree_level = args.octree_level;
  if (args.octree_level >= 0 && options.method != SliceMethod::octree)
    throw InputError("--octree-level goes with --method octree");
  if (!args.export_file.empty()) check_export_path(args.export_file);
  const LoadedModel loaded = load_model(args.model);
  if (args.colors && !loaded.mesh.has_colors())
    throw InputError("--colors needs a model with colours: '" + args.model +
                     "' has no colours (no texture, vertex or material colours)");
  auto t0 = std::chrono::steady_clock::now();
  Slicer slicer(loaded.mesh, options);
  const double build_ms = ms_since(t0);
  Contour contour;
  t0 = std::chrono::steady_clock::now();
  slicer.slice(plane, contour);
  const double slice_ms = ms_since(t0);

  if (!args.svg.empty()) write_text_file(args.svg, contour_svg(contour, plane));
  if (!args.export_file.empty()) {
    if (contour.size() == 0)
      throw InputError("--export: the plane misses the model; there is no contour to write");
    write_scene(args.export_file, contour_export_scene(contour));
  }

  if (args.json) {
    nlohmann::json j = slice_json(slicer, loaded.mesh, plane, contour, args.colors);
    j.update({{"model", args.model}, {"build_ms", build_ms}, {"slice_ms", slice_ms}});
    return print_json(j);
  }
  std::cout << contour.size() << " polyline(s), " << contour.closed_count() << " closed; length "
            << contour.length() << "; " << contour.segment_count() << " segments from "
            << contour.triangles_crossed << " crossed triangles\n"
            << "method " << to_string(slicer.method());
  if (slicer.octree_level() >= 0) std::cout << " (level " << slicer.octree_level() << ")";
  std::cout << ": build " << build_ms << " ms, slice " << slice_ms << " ms\n";
  if (!args.svg.empty()) std::cout << "wrote " << args.svg << "\n";
  if (!args.export_file.empty()) std::cout << "wrote " << args.export_file << "\n";
  return 0;
}

}  // namespace

void add_slice(CLI::App& app, Action& run) {
  auto args = std::make_shared<SliceArgs>();
  CLI::App* cmd = app.add_subcommand("slice", "Cut a model by the plane n.x = d");
  cmd->add_option("MODEL", args->model, "model file")->required();
  cmd->add_option("--normal", args->normal, "plane normal nx,ny,nz (model frame)");
  cmd->add_option("--offset", args->offset, "plane offset d in model units");
  cmd->add_option("--method", args->method, "auto, bvh, octree or traversal");
  cmd->add_option("--octree-level", args->octree_level,
                  "octree depth (with --method octree; default: the level study's choice)")
      ->default_str("");
  cmd->add_flag("--json", args->json, "print the contour as JSON");
  cmd->add_flag("--colors", args->colors,
                "with --json on a model with colours: the sRGB colour at each segment's middle");
  cmd->add_option("--svg", args->svg, "write the contour, drawn in the plane, to this SVG file");
  cmd->add_option("--export", args->export_file,
                  "write the contour's polylines as lines (edges) to .ply, .obj or .glb");
  cmd->callback([args, &run] { run = [args] { return run_slice(*args); }; });
}

}  // namespace lightpaint::cli
