// surf2d view [FILE] [viewer options]: starts the interactive viewer
// `surf2d-view` (viewer/), found next to this executable, in the build tree
// (../viewer/surf2d-view) or on PATH. Every argument is passed on untouched
// (see `surf2d view --help`, which is `surf2d-view --help`).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "apps/command.h"
#include "core/errors.h"

namespace surf2d::app {
namespace {

std::filesystem::path find_viewer() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& candidate : {self.parent_path() / "surf2d-view", self.parent_path() / ".." / "viewer" / "surf2d-view"})
      if (std::filesystem::exists(candidate, ec)) return candidate;
  }
  return "surf2d-view";  // execvp searches PATH
}

CommandRegistration reg{{
    "view",
    "Open the interactive viewer (surf2d-view) on a mesh, a shading drawing or (--cornsweet) a photograph; every argument is passed on (see 'surf2d view --help')",
    [](CLI::App& sub) -> std::function<int()> {
      // Nothing is parsed here: `surf2d view ARGS` is `surf2d-view ARGS`, so
      // every option form the viewer takes works the same (--script FILE and
      // --script=FILE), and --help shows the viewer's options.
      sub.set_help_flag();
      sub.allow_extras();
      sub.prefix_command();
      CLI::App* app = &sub;
      return [app]() -> int {
        const std::filesystem::path viewer = find_viewer();
        std::vector<std::string> args{viewer.string()};
        for (const std::string& a : app->remaining()) args.push_back(a);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        throw IoError("cannot start the viewer '" + viewer.string() + "': " + std::strerror(errno) +
                      " (build the surf2d-view target, or put it on PATH)");
      };
    }}};

}  // namespace
}  // namespace surf2d::app
