#pragma once
// The `basso` subcommands. Each lives in its own <name>_command.cpp and is listed once in
// commands.cpp. A command receives its arguments after the subcommand name and returns the
// process exit status (0 success, see basso::exit_status for the rest).

#include <span>
#include <string>
#include <string_view>

namespace basso::cli {

struct Command {
  std::string_view name;
  std::string_view summary;
  int (*run)(std::span<const std::string> args);
};

std::span<const Command> commands();

}  // namespace basso::cli
