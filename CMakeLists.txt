cmake_minimum_required(VERSION 3.20)
project(surf2d VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SURF2D_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SURF2D_BUILD_BENCH "Build the benchmarks (needs the peer libraries)" ON)
option(SURF2D_BUILD_VIEWER "Build the GLFW/OpenGL viewer" ON)

# ccache, when installed, speeds up rebuilds (optional; CI builds without it).
find_program(SURF2D_CCACHE ccache)
if(SURF2D_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SURF2D_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${SURF2D_CCACHE})
endif()

include(cmake/sanitizers.cmake)  # SURF2D_SANITIZE, SURF2D_FUZZ
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Installed binaries find the installed libraries relative to themselves, so
# an install runs from any prefix (and after the prefix is moved): bin/ looks
# in $ORIGIN/../lib, the libraries in their own directory. The build tree
# keeps CMake's absolute build RPATH.
file(RELATIVE_PATH _surf2d_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_surf2d_bin_to_lib};$ORIGIN")

# Warnings for our own targets only.
function(surf2d_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-sign-compare)
endfunction()

# surf2d_library(NAME SOURCES... DEPS...) — one library per module, exported as
# surf2d::NAME; headers of module M are included as "M/header.h".
# surf2d_library(NAME [NO_HEADERS] SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...):
# the library surf2d_NAME (surf2d::NAME), installed and exported with its
# directory's headers (NO_HEADERS: a second library of a directory whose
# headers the first one installs).
function(surf2d_library name)
  cmake_parse_arguments(ARG "NO_HEADERS" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(surf2d_${name} ${ARG_SOURCES})
  add_library(surf2d::${name} ALIAS surf2d_${name})
  set_target_properties(surf2d_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME surf2d_${name})
  target_include_directories(surf2d_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/surf2d>)
  target_link_libraries(surf2d_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  surf2d_warnings(surf2d_${name})
  install(TARGETS surf2d_${name} EXPORT surf2dTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(NOT ARG_NO_HEADERS)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/surf2d/${name}
      FILES_MATCHING PATTERN "*.h" PATTERN "detail" EXCLUDE)
  endif()
endfunction()

find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
# libdeflate (Debian libdeflate-dev) compresses the PNGs gradmesh writes.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)

# Modules, in dependency order. Each one that exists is built.
foreach(module core png_glue halfedge svg distance offset subdivide edits gradmesh shading photo cornsweet strokes interchange apps viewer)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    if(module STREQUAL "viewer" AND NOT SURF2D_BUILD_VIEWER)
      continue()
    endif()
    add_subdirectory(${module})
  endif()
endforeach()

if(SURF2D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# fuzz/: libFuzzer harnesses (SURF2D_FUZZ) and, in every build with tests,
# the replay of their seed corpora and regression inputs as a ctest.
if(SURF2D_FUZZ OR SURF2D_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
if(SURF2D_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# CMake package: find_package(surf2d) gives surf2d::core, surf2d::halfedge, ...
install(EXPORT surf2dTargets NAMESPACE surf2d:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surf2d)
configure_package_config_file(cmake/surf2dConfig.cmake.in
  ${PROJECT_BINARY_DIR}/surf2dConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surf2d)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/surf2dConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/surf2dConfig.cmake ${PROJECT_BINARY_DIR}/surf2dConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surf2d)
