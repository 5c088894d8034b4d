# fuzz/: one libFuzzer harness per reader or command (fuzz/README.md).
#
#   surf2d_fuzzer(NAME LIBS lib... [DICT dict] [SEEDS glob...])
#
# builds fuzz_NAME.cpp. With SURF2D_FUZZ (make fuzz): the libFuzzer binary
# surf2d_fuzz_NAME. Otherwise (every build with tests, the sanitizer build
# included): surf2d_fuzz_replay_NAME and the ctest fuzz_replay.NAME, which runs
# the harness once on every seed (fuzz/corpus/NAME/, SEEDS) and every saved
# finding (fuzz/regressions/NAME/). DICT names fuzz/dict/DICT.dict; SEEDS are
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
  if(SURF2D_FUZZ)
    set(target surf2d_fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp ${ARG_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target surf2d_fuzz_replay_${name})
    add_executable(${target} fuzz_${name}.cpp ${ARG_SOURCES} replay_main.cpp)
    add_test(NAME fuzz_replay.${name} COMMAND ${target} ${seeds} ${regressions})
    set_tests_properties(fuzz_replay.${name} PROPERTIES TIMEOUT 600)
  endif()
  add_dependencies(surf2d_fuzzers ${target})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  surf2d_warnings(${target})
  set(dict "")
  if(ARG_DICT)
    set(dict ${CMAKE_CURRENT_SOURCE_DIR}/dict/${ARG_DICT}.dict)
  endif()
  string(REPLACE ";" " " seed_text "${seeds}")
  file(APPEND ${SURF2D_FUZZ_LIST} "${name}|${CMAKE_CURRENT_BINARY_DIR}/${target}|${dict}|${regressions}|${seed_text}\n")
endfunction()

surf2d_fuzzer(obj LIBS surf2d_halfedge DICT obj)
surf2d_fuzzer(ply LIBS surf2d_halfedge DICT ply)
surf2d_fuzzer(off LIBS surf2d_halfedge DICT off)
surf2d_fuzzer(mesh_json LIBS surf2d_halfedge DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(mesh_file LIBS surf2d_edits DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(edits LIBS surf2d_edits DICT mesh_json)
surf2d_fuzzer(drawing LIBS surf2d_offset DICT drawing SEEDS examples/curves/*.json)
surf2d_fuzzer(viewer_script LIBS surf2d_halfedge DICT viewer_script SOURCES ${PROJECT_SOURCE_DIR}/viewer/script.cpp)
surf2d_fuzzer(png LIBS surf2d_gradmesh SEEDS tests/apps/golden/*.png)
surf2d_fuzzer(check LIBS surf2d_cli DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(render LIBS surf2d_cli DICT mesh_json SEEDS examples/*.gmesh.json)
surf2d_fuzzer(offset LIBS surf2d_cli DICT drawing SEEDS examples/curves/*.json)
