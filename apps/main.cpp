// `pavetwin`: the command line over the pavetwin libraries.
// Exit codes: 0 ok, 1 bad input (the message names the file, the field and the fix), 2 internal
// error, 130 stopped by Ctrl-C after saving what it could.
#include <exception>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "apps/commands.h"
#include "apps/version.h"
#include "common/cancel.h"
#include "common/errors.h"

namespace {

void configure_logging(const pavetwin::app::GlobalOptions& g) {
  auto logger = spdlog::stderr_color_mt("pavetwin");
  logger->set_pattern("%^[%l]%$ %v");
  spdlog::set_default_logger(logger);
  if (g.quiet) {
    spdlog::set_level(spdlog::level::warn);
  } else if (g.verbosity >= 2) {
    spdlog::set_level(spdlog::level::trace);
  } else if (g.verbosity == 1) {
    spdlog::set_level(spdlog::level::debug);
  } else {
    spdlog::set_level(spdlog::level::info);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pavetwin;
  CLI::App app{"pavetwin: a digital twin of asphalt compaction (CT imaging, DEM with the EVCM contact model, "
               "lab-versus-simulation comparison)"};
  app.set_version_flag("--version", std::string("pavetwin ") + app::kVersion);
  app::GlobalOptions global;
  app::Outcome outcome;
  app.add_flag("-v,--verbose", global.verbosity, "more log output (-vv for trace)");
  app.add_flag("-q,--quiet", global.quiet, "warnings and errors only; no progress line");
  app.require_subcommand(1);
  app.fallthrough();
  app.parse_complete_callback([&global] { configure_logging(global); });

  app::add_tables_command(app, global, outcome);
  app::add_simulate_command(app, global, outcome);
  app::add_fit_burgers_command(app, outcome);
  app::add_generate_command(app, outcome);
  app::add_imaging_commands(app, outcome);
  app::add_compare_commands(app, outcome);
  app::add_run_command(app, global, outcome);
  app::add_tradeoff_command(app, outcome);
  app::add_reconstruct_command(app, outcome);
  app::add_voids_command(app, outcome);

  install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 1;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const Cancelled& e) {
    spdlog::warn("stopped: {}", e.what());
    return 130;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}; please report it with the command that caused it", e.what());
    return 2;
  }
  return outcome.exit_code;
}
