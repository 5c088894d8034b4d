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

}  // namespace surf2d::app
