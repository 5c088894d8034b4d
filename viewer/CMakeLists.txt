# viewer/: the interactive viewer `surf2d-view` (GLFW, OpenGL 3.3 core via
# GLEW, Dear ImGui from Debian's libimgui-dev). The ImGui GLFW and OpenGL 3
# backends ship as example sources only; they are compiled into this target
# from SURF2D_IMGUI_BACKENDS (decompressed into the build dir if gzipped).
set(_viewer_needs surf2d_halfedge surf2d_subdivide surf2d_gradmesh surf2d_edits surf2d_shading surf2d_strokes)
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
# The OpenGL 3 backend loads GL through GLEW (initialised in window.cpp before
# ImGui_ImplOpenGL3_Init), not its bundled gl3w loader: Debian's 1.86 loader
# lists 54 functions for a 53-entry table and writes one pointer past it
# (UBSan: "index 53 out of bounds for type 'GL3WglProc[53]'", loader.h:751).
foreach(src IN LISTS _backend_sources)
  if(src MATCHES "imgui_impl_opengl3\\.cpp$")
    set_source_files_properties(${src} PROPERTIES COMPILE_OPTIONS "-w;-include;GL/glew.h"
                                COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
  endif()
endforeach()

# The shaders are viewer/shaders/*.glsl, embedded at build time as string
# constants (generated/viewer/shaders_glsl.h, namespace surf2d::viewer::shaders).
set(_shaders surface.vert surface.frag flat.vert flat.frag point.vert point.frag picture.vert picture.frag photo.vert photo.frag)
set(_shader_files)
foreach(s IN LISTS _shaders)
  list(APPEND _shader_files ${CMAKE_CURRENT_SOURCE_DIR}/shaders/${s}.glsl)
endforeach()
string(REPLACE ";" "|" _shader_names "${_shaders}")
set(_shader_header ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer/shaders_glsl.h)
add_custom_command(OUTPUT ${_shader_header}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_shader_header} -DSHADER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/shaders
          -DNAMES=${_shader_names} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${_shader_files} ${CMAKE_CURRENT_SOURCE_DIR}/shaders/view.glsl ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding the viewer's shaders (viewer/shaders/*.glsl)"
  VERBATIM)

# Layers (detail/viewer.h lists them): document and script (no OpenGL), the
# renderer (gl_program, gl_renderer, renderer_surface, renderer_overlay), the
# window, and the application (app, input, actions, script_actions, panels,
# edit_overlay).
surf2d_library(viewer
  SOURCES
    document.cpp
    script.cpp
    fold_tracker.cpp
    gl_program.cpp
    gl_renderer.cpp
    renderer_surface.cpp
    renderer_overlay.cpp
    window.cpp
    app.cpp
    input.cpp
    actions.cpp
    script_actions.cpp
    panels.cpp
    edit_overlay.cpp
    shading_session.cpp
    shading_over.cpp
    shading_overlay.cpp
    mode_shell.cpp
    picture_layers.cpp
    shading_viewer.cpp
    shading_panel.cpp
    shading_script.cpp
    cornsweet_session.cpp
    cornsweet_viewer.cpp
    cornsweet_panel.cpp
    cornsweet_script.cpp
    ${_shader_header}
    ${_backend_sources}
  PUBLIC_DEPS surf2d_strokes surf2d_shading surf2d_edits surf2d_gradmesh surf2d_subdivide surf2d_halfedge nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${IMGUI_LIBRARY} ${STB_LIBRARY} GLEW::GLEW glfw OpenGL::GL)
target_include_directories(surf2d_viewer PRIVATE ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends
  ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(surf2d-view main.cpp)
target_link_libraries(surf2d-view PRIVATE surf2d_viewer CLI11::CLI11)
surf2d_warnings(surf2d-view)
install(TARGETS surf2d-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `surf2d offset`'s control meshes open coloured by height (document.cpp).
target_link_libraries(surf2d_viewer PUBLIC surf2d_offset)
# The research tools' dialects and SVG mesh gradients open as meshes (document.cpp).
if(TARGET surf2d_interchange)
  target_link_libraries(surf2d_viewer PUBLIC surf2d_interchange)
  target_compile_definitions(surf2d_viewer PUBLIC SURF2D_VIEWER_HAVE_INTERCHANGE=1)
endif()
