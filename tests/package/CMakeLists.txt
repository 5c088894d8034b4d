# The exported CMake package: install the build into a scratch prefix, then
# move it, run the installed surf2d, then configure, build and run a small
# consumer that uses find_package(surf2d) (run_consumer.cmake).
if(NOT TARGET surf2d_gradmesh)
  return()
endif()
add_test(NAME Package.InstalledToAMovedPrefixRunsAndConsumerBuilds
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DMESH=${PROJECT_SOURCE_DIR}/examples/grid.gmesh.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(Package.InstalledToAMovedPrefixRunsAndConsumerBuilds PROPERTIES TIMEOUT 600)
