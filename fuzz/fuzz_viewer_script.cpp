// The viewer's --script reader (viewer/script.cpp): any bytes as a script.
// (Running the actions needs OpenGL; tests/viewer runs them under Xvfb.)
#include "fuzz/harness.h"
#include "viewer/script.h"

SURF2D_FUZZ_TARGET(std::string_view data) {
  surf2d::fuzz::expect_input_errors([&] { surf2d::viewer::parse_script(std::string(data), surf2d::fuzz::kInputName); });
}
