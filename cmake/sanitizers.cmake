# Instrumented builds, each in its own build directory (the Makefile's
# test-sanitize and fuzz targets configure them):
#   SURF2D_SANITIZE  AddressSanitizer + UndefinedBehaviorSanitizer on every
#                    target; any report aborts the program (a test fails).
#   SURF2D_FUZZ      clang only: libFuzzer coverage on every target as well,
#                    and the harnesses of fuzz/ linked with -fsanitize=fuzzer.
option(SURF2D_SANITIZE "Build everything with ASan + UBSan (make test-sanitize)" OFF)
option(SURF2D_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; implies SURF2D_SANITIZE)" OFF)
if(SURF2D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SURF2D_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                        "-DCMAKE_C_COMPILER=clang-14, or run 'make fuzz'")
  endif()
  set(SURF2D_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SURF2D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Third-party headers' known reports (each one explained in the file).
    # Given only to the translation units that include those headers
    # (SURF2D_SANITIZE_IGNORELIST_FLAG; today distance/sparse_field.cpp, the
    # one OpenVDB unit), so that the list does not change every command line.
    set(SURF2D_SANITIZE_IGNORELIST_FLAG -fsanitize-ignorelist=${CMAKE_CURRENT_LIST_DIR}/sanitize-ignorelist.txt)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()
