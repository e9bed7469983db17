// Each subcommand registers itself on the CLI11 app from its own file (cmd_*.cpp).
#pragma once

namespace CLI {
class App;
}

namespace scarp::cli {

void register_bench(CLI::App& app);
void register_generate(CLI::App& app);
void register_consolidate(CLI::App& app);
void register_calibrate(CLI::App& app);
void register_fault(CLI::App& app);
void register_analyze(CLI::App& app);
void register_run(CLI::App& app);
void register_sweep(CLI::App& app);
void register_biaxial(CLI::App& app);

}  // namespace scarp::cli
