#include "app/powerlimited_command.hpp"

namespace ascentopt::app {

void register_powerlimited(CLI::App& app, PowerLimitedCommand& command) {
  command.subcommand = app.add_subcommand("powerlimited", "Power-limited mission analysis (seeds/001, eqs 1-6)");
  command.subcommand->add_option("config", command.config, "Power-limited mission YAML")->required();
  command.subcommand->add_option("--out", command.out_dir, "Output directory");
}

int PowerLimitedCommand::run() const { return 2; }

}  // namespace ascentopt::app
