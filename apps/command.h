#pragma once
// Subcommands of the `surf2d` tool register themselves: each apps/cmd_NAME.cpp
// defines one static `CommandRegistration` object. main.cpp builds the CLI11
// app from the registry, so adding a subcommand touches no other file.
//
// Exit codes: 0 success, 1 bad input (surf2d::InputError, IoError), 2 bad usage
// (CLI11 parse errors, surf2d::ArgumentError). Diagnostics go to stderr.
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace surf2d::app {

struct Command {
  std::string name;
  std::string description;
  /// Adds options to `sub` and returns the action to run after parsing.
  /// The action returns the process exit code; it may throw surf2d errors.
  std::function<std::function<int()>(CLI::App& sub)> setup;
  /// What to try when the command runs out of memory despite the memory guard
  /// (e.g. "use fewer --levels"); the message names the command and its input.
  std::string memory_hint = {};
  /// Shows the library's progress on stderr (apps/command_progress.h) and
  /// adds -q/--quiet to silence it: for commands that may run long.
  bool progress = false;
};

/// All registered commands, in registration order.
std::vector<Command>& registry();

struct CommandRegistration {
  explicit CommandRegistration(Command c) { registry().push_back(std::move(c)); }
};

}  // namespace surf2d::app
