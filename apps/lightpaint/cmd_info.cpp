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
  if (args.json) return print_json(j);
  std::cout << args.model << model_info_text(loaded, r);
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
