#pragma once
// Which subcommand reads which root `kind:` of a file: a command given a file
// of another kind says so in one error at the `kind` key (exit 2), naming the
// command that runs it, instead of one error per section it misses.
#include <string>
#include <vector>

#include "problems/common/config_reader.hpp"

namespace ascentopt::app {

// The commands that read files of `kind` ("launch" when the file has none),
// e.g. "ascentopt optimize"; empty for a kind nothing reads.
std::string commands_for_kind(const std::string& kind);

// The file's kind when `command` reads it (one of `accepted`); otherwise a
// ConfigError at `kind` naming the commands for that kind, or for a kind
// nothing reads, the kinds this command reads.
std::string require_kind(problems::ConfigReader& file, const std::string& command,
                         const std::vector<std::string>& accepted);

}  // namespace ascentopt::app
