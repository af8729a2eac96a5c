// The `pavetwin` subcommands: each registers its options on the CLI11 app and returns the exit code
// through the callback it installs. Thin: the work is in the libraries.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace pavetwin::app {

// Set by the subcommand's callback; main() returns it.
struct Outcome {
  int exit_code = 0;
};

// Global options every subcommand sees.
struct GlobalOptions {
  int verbosity = 0;  // -v: debug, -vv: trace
  bool quiet = false;  // -q: warnings and errors only, no progress line
};

void add_tables_command(CLI::App& app, const GlobalOptions& global, Outcome& outcome);
void add_simulate_command(CLI::App& app, const GlobalOptions& global, Outcome& outcome);
void add_fit_burgers_command(CLI::App& app, Outcome& outcome);
void add_generate_command(CLI::App& app, Outcome& outcome);
void add_imaging_commands(CLI::App& app, Outcome& outcome);
void add_compare_commands(CLI::App& app, Outcome& outcome);
void add_tradeoff_command(CLI::App& app, Outcome& outcome);
void add_run_command(CLI::App& app, const GlobalOptions& global, Outcome& outcome);
void add_reconstruct_command(CLI::App& app, Outcome& outcome);
void add_voids_command(CLI::App& app, Outcome& outcome);

}  // namespace pavetwin::app
