// Subcommands of stages that are not built yet. They exist so that `pavetwin --help` shows the whole
// pipeline, and they refuse to run (exit code 2) rather than pretend.
#include <array>
#include <memory>
#include <string>
#include <vector>
#include <string_view>

#include <spdlog/spdlog.h>

#include "apps/commands.h"

namespace pavetwin::app {
namespace {

struct Planned {
  std::string_view name;
  std::string_view summary;
  std::string_view issue;
};

constexpr std::array kPlanned{
    Planned{"reconstruct", "grains -> clusters of overlapping spheres with a measured shape error", "issue 6 (reconstruction)"},
};

}  // namespace

void add_planned_commands(CLI::App& app, Outcome& outcome) {
  for (const auto& p : kPlanned) {
    CLI::App* sub = app.add_subcommand(std::string(p.name), std::string(p.summary) + "  [not built yet]");
    // Accepts any arguments, so that the refusal below is what the user sees.
    auto args = std::make_shared<std::vector<std::string>>();
    sub->add_option("args", *args, "arguments (ignored until the stage is built)");
    sub->allow_extras();
    sub->footer("This stage is not built yet; see " + std::string(p.issue) + ".");
    sub->callback([&outcome, p, args] {
      spdlog::error("'pavetwin {}' is not implemented yet ({}); nothing was run", p.name, p.issue);
      outcome.exit_code = 2;
    });
  }
}

}  // namespace pavetwin::app
