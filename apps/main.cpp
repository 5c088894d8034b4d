// surf2d: the command-line tool. The subcommands register themselves (see
// command.h); this file builds the CLI11 app from the registry, runs the chosen
// subcommand and maps every failure to an exit code:
//   0 success, 1 bad input (InputError, IoError, any other exception),
//   2 bad usage (CLI11 parse errors, ArgumentError).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <new>

#include "apps/command.h"
#include "apps/diagnostics.h"
#include "core/errors.h"

namespace surf2d::app {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

void warn(const std::string& message) { std::cerr << "surf2d: warning: " << message << '\n'; }

void warn_all(const Warnings& warnings, const std::string& source) {
  for (const auto& w : warnings) warn(source.empty() ? w : source + ": " + w);
}

void error(const std::string& message) { std::cerr << "surf2d: error: " << message << '\n'; }

namespace {

int run(int argc, char** argv) {
  CLI::App app{"surf2d: gradient meshes of arbitrary manifold topology (after H. Lieng, Surface modelling for 2D imagery)", "surf2d"};
  app.set_version_flag("--version", "surf2d 0.1.0");
  app.require_subcommand(1, 1);
  app.fallthrough(false);

  std::map<const CLI::App*, std::function<int()>> actions;
  for (const Command& c : registry()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions[sub] = c.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    error(e.what());
    std::string hint = "surf2d --help";
    for (const CLI::App* sub : app.get_subcommands()) hint = "surf2d " + sub->get_name() + " --help";
    std::cerr << "Run '" << hint << "' for usage.\n";
    return 2;
  }

  for (const CLI::App* sub : app.get_subcommands()) {
    auto it = actions.find(sub);
    if (it != actions.end() && it->second) return it->second();
  }
  error("no subcommand given; run 'surf2d --help'");
  return 2;
}

}  // namespace
}  // namespace surf2d::app

int main(int argc, char** argv) {
  using namespace surf2d;
  try {
    return app::run(argc, argv);
  } catch (const ArgumentError& e) {
    app::error(e.what());
    return 2;
  } catch (const InputError& e) {
    app::error(e.what());
    return 1;
  } catch (const IoError& e) {
    app::error(e.what());
    return 1;
  } catch (const CLI::Error& e) {
    // A CLI11 validation error raised by a command's action (e.g. a bad option value).
    app::error(e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    app::error("out of memory; try fewer --levels or a smaller --width/--height");
    return 1;
  } catch (const std::exception& e) {
    app::error(std::string("unexpected failure: ") + e.what());
    return 1;
  } catch (...) {
    app::error("unexpected failure of unknown type");
    return 1;
  }
}
