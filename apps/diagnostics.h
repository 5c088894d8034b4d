#pragma once
// Diagnostics of the `surf2d` tool: everything goes to stderr, prefixed
// "surf2d: error: " or "surf2d: warning: ". Library messages name options
// fields ("OffsetOptions::fix_folds"), never flags; warn() and error() put the
// tool's flag in their place (cli_wording()).
#include <string>

#include "core/errors.h"

namespace surf2d::app {

/// `message` with each options field the tool sets from a flag replaced by
/// that flag ("OffsetOptions::fix_folds" -> "--fix-folds").
std::string cli_wording(std::string message);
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
