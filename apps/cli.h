#pragma once
// The whole `surf2d` command as a function: parses argv, runs the subcommand
// and maps every failure to an exit code (0 success, 1 bad input, 2 bad
// usage), printing diagnostics to std::cerr. main.cpp calls it; the fuzz
// harnesses (fuzz/) call it in-process.
namespace surf2d::app {

int run_cli(int argc, char** argv);

}  // namespace surf2d::app
