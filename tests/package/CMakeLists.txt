# The exported CMake package: install the build into a scratch prefix, then
# move it, run the installed surf2d, then configure, build and run a small
# consumer that uses find_package(surf2d) (run_consumer.cmake).
if(NOT TARGET surf2d_gradmesh)
  return()
endif()
# The consumer is built with this build's compiler; against an instrumented
# build (make test-sanitize) it links the same sanitizer runtimes.
set(consumer_link_flags "")
if(SURF2D_SANITIZE)
  set(consumer_link_flags "-fsanitize=address,undefined")
  if(SURF2D_FUZZ)
    string(APPEND consumer_link_flags " -fsanitize=fuzzer-no-link")
  endif()
endif()
add_test(NAME Package.InstalledToAMovedPrefixRunsAndConsumerBuilds
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DMESH=${PROJECT_SOURCE_DIR}/examples/grid.gmesh.json
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DLINK_FLAGS=${consumer_link_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(Package.InstalledToAMovedPrefixRunsAndConsumerBuilds PROPERTIES TIMEOUT 600)
