// gouge: one executable, one subcommand per task (shear, bench, theory, fit, report).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "commands.hpp"
#include "gouge/support/error.hpp"
#include "gouge/support/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gouge: friction and hysteresis in granular materials (DeGiuli & Wyart, PNAS 2017)"};
  app.set_version_flag("--version", std::string(gouge::version) + " (" + gouge::git_describe + ")");
  app.require_subcommand(1);
  gouge::cli::register_shear(app);
  gouge::cli::register_bench(app);
  gouge::cli::register_theory(app);
  gouge::cli::register_fit(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every other command-line error (CLI11's own codes: 105 for a
    // value outside an option's choices, 106 for a missing option, ...) exits 2, as bad input
    // does everywhere else (docs/theory.md, docs/fits.md, docs/scene.md).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const gouge::cli::ExitStatus& e) {
    return e.status;
  } catch (const gouge::ConfigError& e) {
    fmt::print(stderr, "gouge: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gouge: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
