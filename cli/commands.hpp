#pragma once
// Each subcommand registers itself on the top-level CLI11 app; main() calls them in order.
// A registration adds the subcommand, its options and a callback that runs it. Callbacks
// throw gouge::ConfigError / IoError / NumericalError; main() reports them and exits 1.
#include <CLI/CLI.hpp>

namespace gouge::cli {
// Thrown by a command that has said what happened and must end the process with this status
// (gouge shear stopped by a signal: 128 + the signal's number).
struct ExitStatus {
  int status;
};

void register_shear(CLI::App& app);   // cli/shear_command.cpp
void register_bench(CLI::App& app);   // cli/bench_command.cpp
void register_theory(CLI::App& app);  // cli/theory_command.cpp
void register_fit(CLI::App& app);     // cli/fit_command.cpp   (gouge fit, gouge report)
}  // namespace gouge::cli

namespace gouge::cli {
// `gouge bench precision` (cli/bench_precision_command.cpp): the work–precision study;
// registered by register_bench on the `bench` subcommand.
void register_bench_precision(CLI::App& bench);
}  // namespace gouge::cli
