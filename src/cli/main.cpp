// scarp: discrete-element simulation of fault rupture through soil.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "engine/errors.h"

int main(int argc, char** argv) {
  CLI::App app{"scarp: 2D discrete-element simulation of reverse-fault rupture through sand"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("scarp ") + SCARP_VERSION);
  scarp::cli::register_bench(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "scarp: %s (see scarp --help)\n", e.what());
    return 2;
  } catch (const scarp::InputError& e) {
    std::fprintf(stderr, "scarp: error: %s\n", e.what());
    return 2;
  } catch (const scarp::RunError& e) {
    std::fprintf(stderr, "scarp: run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scarp: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
