# apps/: the `surf2d` command-line tool. Every apps/cmd_*.cpp registers one
# subcommand (see command.h) and is picked up by the glob below, so a new
# subcommand needs no edit here. A command source that needs modules beyond
# halfedge names them in a line of the form
#   // surf2d-modules: subdivide gradmesh
# and is left out (with a status message) while one of them is missing.
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO IMPORTED_TARGET cairo)

if(NOT TARGET surf2d_halfedge OR NOT TARGET surf2d_edits)
  message(STATUS "surf2d tool: skipped (surf2d_halfedge or surf2d_edits is missing)")
  return()
endif()

file(GLOB SURF2D_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
set(command_sources)
set(command_libs surf2d_halfedge surf2d_edits)  # common.cpp reads edits too
foreach(src IN LISTS SURF2D_COMMAND_SOURCES)
  file(STRINGS ${src} requires REGEX "^// surf2d-modules:" LIMIT_COUNT 1)
  set(ok TRUE)
  set(libs)
  if(requires)
    string(REGEX REPLACE "^// surf2d-modules:[ ]*" "" requires "${requires}")
    string(REGEX REPLACE "[ ,]+" ";" requires "${requires}")
    foreach(m IN LISTS requires)
      if(m STREQUAL "cairo")
        if(TARGET PkgConfig::CAIRO)
          list(APPEND libs PkgConfig::CAIRO)
        else()
          set(ok FALSE)
        endif()
      elseif(TARGET surf2d_${m})
        list(APPEND libs surf2d_${m})
      else()
        set(ok FALSE)
      endif()
    endforeach()
  endif()
  get_filename_component(name ${src} NAME)
  if(ok)
    list(APPEND command_sources ${src})
    list(APPEND command_libs ${libs})
  else()
    message(STATUS "surf2d tool: ${name} left out (needs: ${requires})")
  endif()
endforeach()
list(REMOVE_DUPLICATES command_libs)

set(support_sources cli.cpp common.cpp memory_guard.cpp progress.cpp command_progress.cpp)
if(TARGET surf2d_subdivide)
  list(APPEND support_sources refine_args.cpp)
  list(APPEND command_libs surf2d_subdivide)
endif()
if(TARGET surf2d_interchange)
  # Mesh loading recognises the research tools' dialects and SVG mesh gradients.
  list(APPEND command_libs surf2d_interchange)
endif()
# The whole command as objects (apps/cli.h: run_cli), linked into the
# executable and into the fuzz harnesses that run commands in-process.
add_library(surf2d_cli OBJECT ${support_sources} ${command_sources})
target_link_libraries(surf2d_cli PUBLIC ${command_libs} CLI11::CLI11 TBB::tbb)
target_include_directories(surf2d_cli PUBLIC ${PROJECT_SOURCE_DIR})
surf2d_warnings(surf2d_cli)
add_executable(surf2d main.cpp)
target_link_libraries(surf2d PRIVATE surf2d_cli)
if(TARGET surf2d_interchange)
  target_compile_definitions(surf2d_cli PUBLIC SURF2D_HAVE_INTERCHANGE=1)
endif()
surf2d_warnings(surf2d)
install(TARGETS surf2d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The generator of examples/*.gmesh.json (the committed JSON files are the
# source of truth; rerun `surf2d_make_examples examples/` after changing it).
add_executable(surf2d_make_examples ${PROJECT_SOURCE_DIR}/examples/make_examples.cpp)
target_link_libraries(surf2d_make_examples PRIVATE surf2d_halfedge)
surf2d_warnings(surf2d_make_examples)
