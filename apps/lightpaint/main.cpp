// lightpaint: computational light painting and kinetic photography.
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lightpaint: computational light painting and kinetic photography"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // every flag's default in --help
  app.set_version_flag("--version", std::string("lightpaint ") + LIGHTPAINT_VERSION);
  lightpaint::cli::Action run;
  lightpaint::cli::add_info(app, run);
  lightpaint::cli::add_slice(app, run);
  lightpaint::cli::add_slice_bench(app, run);
  lightpaint::cli::add_plan(app, run);
  lightpaint::cli::add_calibrate(app, run);
  lightpaint::cli::add_frames(app, run);
  lightpaint::cli::add_live(app, run);
  lightpaint::cli::add_preview(app, run);
  lightpaint::cli::add_kinetic(app, run);
  lightpaint::cli::add_program(app, run);
  lightpaint::cli::add_robot(app, run);
  lightpaint::cli::add_sim_robot(app, run);
  lightpaint::cli::add_demo(app, run);
  try {
    app.parse(argc, argv);
    lightpaint::cli::refuse_empty_and_non_finite(app);
    return run ? run() : 2;
  } catch (const CLI::ParseError& e) {
    // --help is a "successful" parse error (exit 0); anything else is a bad flag: bad input.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const lightpaint::InputError& e) {
    std::cerr << "lightpaint: error: " << e.what() << "\n";
    return 2;
  } catch (const lightpaint::Error& e) {
    std::cerr << "lightpaint: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "lightpaint: error: out of memory\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the command could not read or write: the input's.
    std::cerr << "lightpaint: error: " << e.what() << ": check the path and its permissions\n";
    return 2;
  } catch (const std::exception& e) {
    // Not expected: said as it is, with the documented status for failures.
    std::cerr << "lightpaint: error: " << e.what() << " (please report this)\n";
    return 1;
  } catch (...) {
    std::cerr << "lightpaint: error: an unknown failure (please report this)\n";
    return 1;
  }
}
