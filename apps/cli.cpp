// The `surf2d` command (apps/cli.h). The subcommands register themselves (see
// command.h); this file builds the CLI11 app from the registry, runs the chosen
// subcommand and maps every failure to an exit code:
//   0 success, 1 bad input (InputError, IoError, any other exception),
//   2 bad usage (CLI11 parse errors, ArgumentError).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <string_view>
#include <utility>

#include "apps/cli.h"
#include "apps/command.h"
#include "apps/command_progress.h"
#include "apps/common.h"
#include "apps/diagnostics.h"
#include "apps/exit_codes.h"
#include "apps/validators.h"
#include "core/errors.h"

namespace surf2d::app {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

std::string cli_wording(std::string message) {
  // Longer fields first where one is a prefix of another.
  static const std::pair<std::string_view, std::string_view> kFlags[] = {
      {"OffsetOptions::fix_folds = false", "--no-fix-folds"},
      {"OffsetOptions::fix_folds", "--fix-folds"}, {"OffsetOptions::solution", "--solution"},
      {"OffsetOptions::max_angle", "--max-angle"}, {"OffsetOptions::threshold", "--threshold"},
      {"OffsetOptions::pixel", "--pixel"},         {"OffsetOptions::raster", "--raster"},
      {"RenderOptions::refine.threads", "--threads"}, {"RefineOptions::threads", "--threads"},
      {"RefineOptions::levels", "--levels"},       {"RenderOptions::levels", "--levels"},
  };
  for (const auto& [field, flag] : kFlags)
    for (size_t at = message.find(field); at != std::string::npos; at = message.find(field, at + flag.size()))
      message.replace(at, field.size(), flag);
  return message;
}

void warn(const std::string& message) { std::cerr << "surf2d: warning: " << cli_wording(message) << '\n'; }

void warn_all(const Warnings& warnings, const std::string& source) {
  // (a warning that already names its source, "FILE: ..." or "FILE:LINE: ...", is not prefixed again)
  for (const auto& w : warnings) {
    const bool named = !source.empty() && w.rfind(source, 0) == 0 && w.size() > source.size() && w[source.size()] == ':';
    warn(source.empty() || named ? w : source + ": " + w);
  }
}

void error(const std::string& message) { std::cerr << "surf2d: error: " << cli_wording(message) << '\n'; }

namespace {

/// The command line of the running subcommand ("surf2d render in.obj") and its
/// out-of-memory hint (diagnostics.h).
struct Context {
  std::string command = "surf2d";
  std::string name;  ///< the subcommand ("render"), once parsed
  std::string hint;
};
Context& context() {
  static Context c;
  return c;
}

int run(int argc, char** argv) {
  Context& ctx = context();
  ctx = Context{};
  y_up_option() = false;  // (run() may run several times in one process: the fuzz harnesses)
  corners_option().reset();
  CLI::App app{"surf2d: gradient meshes of arbitrary manifold topology (after H. Lieng, Surface modelling for 2D imagery)", "surf2d"};
  app.set_version_flag("--version", "surf2d 0.1.0");
  app.require_subcommand(1, 1);
  app.fallthrough(false);

  std::map<const CLI::App*, std::function<int()>> actions;
  for (const Command& c : registry()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    actions[sub] = c.setup(*sub);
    // (a command's own -q/--quiet, e.g. "no summary", silences the progress too)
    if (c.progress && !sub->get_option_no_throw("--quiet"))
      sub->add_flag("-q,--quiet")->description("no progress display on stderr (warnings and errors still shown)");
    for (const char* reads_meshes : {"render", "refine", "check", "convert", "edit"})
      if (c.name == reads_meshes)
        sub->add_flag("--y-up", y_up_option(),
                      "the input's y axis points up (Blender, MeshLab, most 3D tools): mirror y on reading "
                      "(surf2d's own files and SVG are y-down)");
    for (const char* reads_meshes : {"render", "refine", "check", "convert", "edit"})
      if (c.name == reads_meshes)
        sub->add_option("--corners", corners_option(),
                        "keep the corners of the outline: every boundary vertex of valence 2, or whose angle inside "
                        "the mesh is below ANGLE degrees, becomes an infinitely sharp corner (e.g. 135: right angles "
                        "and sharper; 0: valence 2 only). Stored in *.gmesh.json outputs")
            ->type_name("ANGLE")
            ->check(number_range(0, 360, " degrees"));
  }

  // A first word that is no command: name it and list the commands (CLI11
  // would say only "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const Command& c : registry()) {
      known = known || c.name == argv[1];
      if (!c.description.empty()) names += (names.empty() ? "" : ", ") + c.name;  // (hidden helpers unlisted)
    }
    if (!known) {
      error(std::string("unknown command '") + argv[1] + "' (commands: " + names + ")");
      std::cerr << "Run 'surf2d --help' for usage.\n";
      return 2;
    }
  }

  if (const int code = app::parse_command_line(app, argc, argv,
                                               [&](const CLI::ParseError& e) {
                                                 error(e.what());
                                                 std::string hint = "surf2d --help";
                                                 for (const CLI::App* sub : app.get_subcommands())
                                                   hint = "surf2d " + sub->get_name() + " --help";
                                                 std::cerr << "Run '" << hint << "' for usage.\n";
                                               });
      code >= 0)
    return code;

  for (const CLI::App* sub : app.get_subcommands()) {
    auto it = actions.find(sub);
    if (it == actions.end() || !it->second) continue;
    ctx.command = "surf2d " + sub->get_name();
    ctx.name = sub->get_name();
    for (const CLI::Option* opt : sub->get_options())
      if (opt->get_positional())
        for (const std::string& value : opt->results()) ctx.command += " " + value;
    bool progress = false;
    for (const Command& c : registry())
      if (c.name == sub->get_name()) ctx.hint = c.memory_hint, progress = c.progress;
    if (!progress) return it->second();
    const CLI::Option* quiet = sub->get_option_no_throw("--quiet");
    const CommandProgress display("surf2d " + sub->get_name(), quiet && quiet->count() > 0);
    return it->second();
  }
  error("no subcommand given; run 'surf2d --help'");
  return 2;
}

}  // namespace

const std::string& command_line() { return context().command; }
const std::string& command_memory_hint() { return context().hint; }

/// With SURF2D_MEMORY_REPORT set: the measured peak resident set of this
/// program (the kernel's VmHWM of the current address space, which unlike
/// getrusage does not include what a parent had before exec), for comparison
/// with the memory guard's estimates (tests/apps/memory_test.cpp).
struct PeakReport {
  ~PeakReport() {
    if (!std::getenv("SURF2D_MEMORY_REPORT")) return;
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
      if (line.rfind("VmHWM:", 0) == 0) {
        std::cerr << "surf2d: memory: measured peak " << std::stod(line.substr(6)) / 1024.0 << " MiB\n";
        break;
      }
  }
};

int run_cli(int argc, char** argv) {
  const Context& context = app::context();
  const PeakReport report;
  ExitReporting reporting;
  reporting.error = [](const std::string& message) { error(message); };
  // a usage error found by the command itself gets the same hint as CLI11's
  reporting.usage = [&] { return "Run 'surf2d" + (context.name.empty() ? "" : " " + context.name) + " --help' for usage."; };
  reporting.command = [&] { return context.command; };
  reporting.memory_hint = [&] { return context.hint; };
  return run_with_exit_codes(reporting, [&] { return run(argc, argv); });
}

}  // namespace surf2d::app
