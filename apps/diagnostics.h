#pragma once
// Diagnostics of the `surf2d` tool: everything goes to stderr, prefixed
// "surf2d: error: " or "surf2d: warning: ".
#include <string>

#include "core/errors.h"

namespace surf2d::app {

/// Prints "surf2d: warning: MESSAGE" on stderr.
void warn(const std::string& message);
/// Prints every line of `warnings` with warn(), each prefixed by `source: ` when given.
void warn_all(const Warnings& warnings, const std::string& source = {});
/// Prints "surf2d: error: MESSAGE" on stderr.
void error(const std::string& message);

/// The running command with its positional arguments ("surf2d render in.obj")
/// and its out-of-memory hint (command.h), for messages; set by run_cli().
const std::string& command_line();
const std::string& command_memory_hint();

}  // namespace surf2d::app
