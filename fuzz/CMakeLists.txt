# fuzz/: one libFuzzer harness per reader or command (fuzz/README.md).
#
#   surf2d_fuzzer(NAME LIBS lib... [DICT dict] [SEEDS glob...])
#
# builds fuzz_NAME.cpp into surf2d_fuzz_replay_NAME and the ctest
# fuzz_replay.NAME (every build with tests: GCC, and the sanitizer build),
# which runs the harness once on every seed (fuzz/corpus/NAME/, SEEDS) and
# every saved finding (fuzz/regressions/NAME/), and, with SURF2D_FUZZ (the
# clang sanitizer build: make test-sanitize, make fuzz), into the libFuzzer
# binary surf2d_fuzz_NAME. DICT names fuzz/dict/DICT.dict; SEEDS are
# globs relative to the source tree (examples, test data). A harness whose
# libraries are not built is skipped. fuzzers.txt in the build directory lists
# the harnesses for scripts/fuzz.sh.
set(SURF2D_FUZZ_LIST ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt)
file(WRITE ${SURF2D_FUZZ_LIST} "")
add_custom_target(surf2d_fuzzers)  # every harness (make fuzz-build builds this target only)

function(surf2d_fuzzer name)
  cmake_parse_arguments(ARG "" "DICT" "LIBS;SEEDS;SOURCES" ${ARGN})
  foreach(lib IN LISTS ARG_LIBS)
    if(NOT TARGET ${lib})
      message(STATUS "fuzz: ${name} skipped (${lib} is not built)")
      return()
    endif()
  endforeach()
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  foreach(glob IN LISTS ARG_SEEDS)
    file(GLOB matched ${PROJECT_SOURCE_DIR}/${glob})
    list(APPEND seeds ${matched})
  endforeach()
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  # The harness once, for both executables.
  add_library(surf2d_fuzz_${name}_objects OBJECT fuzz_${name}.cpp ${ARG_SOURCES})
  target_link_libraries(surf2d_fuzz_${name}_objects PUBLIC ${ARG_LIBS})
  target_include_directories(surf2d_fuzz_${name}_objects PUBLIC ${PROJECT_SOURCE_DIR})
  surf2d_warnings(surf2d_fuzz_${name}_objects)
  if(SURF2D_BUILD_TESTS)
    add_executable(surf2d_fuzz_replay_${name} replay_main.cpp $<TARGET_OBJECTS:surf2d_fuzz_${name}_objects>)
    target_link_libraries(surf2d_fuzz_replay_${name} PRIVATE ${ARG_LIBS})
    add_test(NAME fuzz_replay.${name} COMMAND surf2d_fuzz_replay_${name} ${seeds} ${regressions})
    set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 600)
  endif()
  if(SURF2D_FUZZ)
    add_executable(surf2d_fuzz_${name} $<TARGET_OBJECTS:surf2d_fuzz_${name}_objects>)
    target_link_libraries(surf2d_fuzz_${name} PRIVATE ${ARG_LIBS})
    target_link_options(surf2d_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(surf2d_fuzzers surf2d_fuzz_${name})
    set(dict "")
    if(ARG_DICT)
      set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${ARG_DICT}.dict)
    endif()
    string(REPLACE ";" " " seed_text "${seeds}")
    file(APPEND ${SURF2D_FUZZ_LIST} "${name}|${CMAKE_CURRENT_BINARY_DIR}/surf2d_fuzz_${name}|${dict}|${regressions}|${seed_text}\n")
  endif()
endfunction()

surf2d_fuzzer(obj LIBS surf2d_halfedge DICT obj)
surf2d_fuzzer(ply LIBS surf2d_halfedge DICT ply)
surf2d_fuzzer(off LIBS surf2d_halfedge DICT off)
surf2d_fuzzer(mesh_json LIBS surf2d_halfedge DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(mesh_file LIBS surf2d_edits DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(edits LIBS surf2d_edits DICT mesh_json)
surf2d_fuzzer(drawing LIBS surf2d_offset DICT drawing SEEDS examples/curves/*.json)
surf2d_fuzzer(viewer_script LIBS surf2d_viewer DICT viewer_script)  # (the script language is the viewer's table of actions)
surf2d_fuzzer(png LIBS surf2d_gradmesh SEEDS tests/apps/golden/*.png)
surf2d_fuzzer(check LIBS surf2d_cli DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(render LIBS surf2d_cli DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(offset LIBS surf2d_cli DICT drawing SEEDS examples/curves/*.json)
surf2d_fuzzer(svg LIBS surf2d_svg DICT svg SEEDS tests/svg/data/*.svg)
surf2d_fuzzer(svg_values LIBS surf2d_svg)
surf2d_fuzzer(svg_mesh LIBS surf2d_interchange DICT svg_mesh SEEDS tests/interchange/data/*.svg)
surf2d_fuzzer(lieng_off LIBS surf2d_interchange SEEDS tests/interchange/data/*.off)
surf2d_fuzzer(fash_obj LIBS surf2d_interchange SEEDS tests/interchange/data/*.obj)
