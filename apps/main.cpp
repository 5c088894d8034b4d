// surf2d: the command-line tool (apps/cli.cpp does the work).
#include "apps/cli.h"

int main(int argc, char** argv) { return surf2d::app::run_cli(argc, argv); }
