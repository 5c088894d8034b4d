# viewer/: the interactive viewer `surf2d-view` (GLFW, OpenGL 3.3 core via
# GLEW, Dear ImGui from Debian's libimgui-dev). The ImGui GLFW and OpenGL 3
# backends ship as example sources only; they are compiled into this target
# from SURF2D_IMGUI_BACKENDS (decompressed into the build dir if gzipped).
set(_viewer_needs surf2d_halfedge surf2d_subdivide surf2d_gradmesh surf2d_edits)
foreach(t IN LISTS _viewer_needs)
  if(NOT TARGET ${t})
    message(STATUS "viewer: skipped (${t} is missing)")
    return()
  endif()
endforeach()

find_package(glfw3 CONFIG QUIET)
find_package(OpenGL QUIET)
find_package(GLEW QUIET)
find_package(CLI11 CONFIG QUIET)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
find_library(IMGUI_LIBRARY imgui)
find_library(STB_LIBRARY stb)  # libimgui.a uses stb_truetype / stb_rect_pack from libstb
set(SURF2D_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Folder with imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp (plain or .gz)")
if(NOT TARGET glfw OR NOT TARGET OpenGL::GL OR NOT TARGET GLEW::GLEW OR NOT IMGUI_INCLUDE_DIR OR NOT IMGUI_LIBRARY OR NOT STB_LIBRARY
   OR NOT TARGET CLI11::CLI11)
  message(STATUS "viewer: skipped (needs GLFW, OpenGL, GLEW, CLI11 and libimgui-dev)")
  return()
endif()

set(_backend_sources)
foreach(name imgui_impl_glfw imgui_impl_opengl3)
  if(EXISTS ${SURF2D_IMGUI_BACKENDS}/${name}.cpp)
    list(APPEND _backend_sources ${SURF2D_IMGUI_BACKENDS}/${name}.cpp)
  elseif(EXISTS ${SURF2D_IMGUI_BACKENDS}/${name}.cpp.gz)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/imgui_backends/${name}.cpp)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/imgui_backends)
    execute_process(COMMAND gzip -dc ${SURF2D_IMGUI_BACKENDS}/${name}.cpp.gz OUTPUT_FILE ${out} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(STATUS "viewer: skipped (cannot decompress ${name}.cpp.gz)")
      return()
    endif()
    list(APPEND _backend_sources ${out})
  else()
    message(STATUS "viewer: skipped (${name}.cpp not found in SURF2D_IMGUI_BACKENDS=${SURF2D_IMGUI_BACKENDS})")
    return()
  endif()
endforeach()

# Third-party backend code, compiled into surf2d_viewer without warnings.
set_source_files_properties(${_backend_sources} PROPERTIES COMPILE_OPTIONS "-w")

surf2d_library(viewer
  SOURCES
    document.cpp
    script.cpp
    gl_renderer.cpp
    fold_tracker.cpp
    app.cpp
    ${_backend_sources}
  PUBLIC_DEPS surf2d_edits surf2d_gradmesh surf2d_subdivide surf2d_halfedge nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${IMGUI_LIBRARY} ${STB_LIBRARY} GLEW::GLEW glfw OpenGL::GL)
target_include_directories(surf2d_viewer PRIVATE ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)

add_executable(surf2d-view main.cpp)
target_link_libraries(surf2d-view PRIVATE surf2d_viewer CLI11::CLI11)
surf2d_warnings(surf2d-view)
install(TARGETS surf2d-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `surf2d offset`'s control meshes open coloured by height (document.cpp).
target_link_libraries(surf2d_viewer PUBLIC surf2d_offset)
