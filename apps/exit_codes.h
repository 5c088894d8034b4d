// The exit codes every surf2d binary uses (0 success, 1 bad input or a
// failure, 2 bad usage; apps/command.h), from what a run throws, with one
// "PROGRAM: error: ..." message each. `surf2d` (apps/cli.cpp) and
// `surf2d-view` (viewer/main.cpp) both end in run_with_exit_codes().
#pragma once

#include <CLI/Error.hpp>

#include <functional>
#include <iostream>
#include <new>
#include <string>

#include "core/errors.h"

namespace surf2d::app {

/// How a binary reports a failure. Every function is called only when its
/// text is needed (after the failure), so it may read state the run set.
struct ExitReporting {
  std::function<void(const std::string&)> error;  ///< prints one "PROGRAM: error: MESSAGE" line
  std::function<std::string()> usage;             ///< the line after a usage error: "Run '... --help' for usage."
  std::function<std::string()> command;           ///< the command line, named when memory ran out or a bug hit
  std::function<std::string()> memory_hint;       ///< what to try when memory ran out; "" for nothing
};

/// Runs `body` (returning the exit code) and maps what it throws:
/// ArgumentError and CLI11 errors (usage found after parsing) -> 2 with the
/// usage line; InputError, IoError and other surf2d errors (a missing
/// display, a GL failure) -> 1 with their message; std::bad_alloc -> 1 naming
/// the command and the memory hint (the memory guards refuse oversized work
/// up front; this is the last resort); anything else is a bug -> 1, saying so
/// and asking for the input.
template <class Body>
int run_with_exit_codes(const ExitReporting& r, Body&& body) {
  try {
    return body();
  } catch (const ArgumentError& e) {
    r.error(e.what());
    std::cerr << r.usage() << '\n';
    return 2;
  } catch (const CLI::Error& e) {
    // A CLI11 validation error raised by a command's action (e.g. a bad option value).
    r.error(e.what());
    std::cerr << r.usage() << '\n';
    return 2;
  } catch (const InputError& e) {
    r.error(e.what());
    return 1;
  } catch (const IoError& e) {
    r.error(e.what());
    return 1;
  } catch (const Error& e) {
    r.error(e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    const std::string hint = r.memory_hint();
    r.error("'" + r.command() + "' ran out of memory (more than this machine could give it)" +
            (hint.empty() ? "" : "; " + hint));
    return 1;
  } catch (const std::exception& e) {
    r.error("'" + r.command() + "' failed on an internal error (" + e.what() +
            "); please report this with the input file");
    return 1;
  } catch (...) {
    r.error("'" + r.command() + "' failed on an internal error of unknown type; please report this with the "
            "input file");
    return 1;
  }
}

}  // namespace surf2d::app
