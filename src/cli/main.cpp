// scarp: discrete-element simulation of fault rupture through soil.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "engine/errors.h"

namespace {

// Every error reaches the user as exactly one line.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scarp: 2D discrete-element simulation of reverse-fault rupture through sand"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("scarp ") + SCARP_VERSION);
  scarp::cli::register_bench(app);
  scarp::cli::register_generate(app);
  scarp::cli::register_consolidate(app);
  scarp::cli::register_calibrate(app);
  scarp::cli::register_fault(app);
  scarp::cli::register_analyze(app);
  scarp::cli::register_run(app);
  scarp::cli::register_sweep(app);
  scarp::cli::register_biaxial(app);
  // An unknown command word: name it (CLI11 would only say that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sc : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sc->check_name(argv[1]);
      names += (names.empty() ? "" : ", ") + sc->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "scarp: unknown command '%s' (commands: %s; see scarp --help)\n",
                   one_line(argv[1]).c_str(), names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "scarp: %s (see scarp --help)\n", one_line(e.what()).c_str());
    return 2;
  } catch (const scarp::InputError& e) {
    std::fprintf(stderr, "scarp: error: %s\n", one_line(e.what()).c_str());
    return 2;
  } catch (const scarp::RunError& e) {
    std::fprintf(stderr, "scarp: run stopped: %s\n", one_line(e.what()).c_str());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scarp: error: %s\n", one_line(e.what()).c_str());
    return 1;
  }
  return 0;
}
