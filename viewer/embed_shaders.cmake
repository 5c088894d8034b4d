# Run by viewer/CMakeLists.txt at build time:
#   cmake -DOUTPUT=FILE.h -DSHADER_DIR=DIR "-DNAMES=a.vert|a.frag|..." -P embed_shaders.cmake
# writes FILE.h with one `inline constexpr char NAME[]` per DIR/NAME.glsl
# (NAME with '.' as '_': surface.frag -> surface_frag), the file's text as a
# raw string literal, in namespace surf2d::viewer::shaders. A line
# `#include "FILE"` is replaced by DIR/FILE (GLSL has no includes; the
# vertex shaders share view.glsl this way).
string(REPLACE "|" ";" names "${NAMES}")
set(text "// Generated from viewer/shaders/*.glsl by viewer/embed_shaders.cmake; do not edit.\n#pragma once\n\nnamespace surf2d::viewer::shaders {\n")
foreach(name IN LISTS names)
  file(READ "${SHADER_DIR}/${name}.glsl" glsl)
  string(REGEX MATCHALL "#include \"[^\"]+\"\n" includes "${glsl}")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "#include \"([^\"]+)\"\n" "\\1" file "${line}")
    file(READ "${SHADER_DIR}/${file}" included)
    string(REPLACE "${line}" "${included}" glsl "${glsl}")
  endforeach()
  string(FIND "${glsl}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${SHADER_DIR}/${name}.glsl contains )glsl\" and cannot be embedded as a raw string")
  endif()
  string(REPLACE "." "_" id "${name}")
  string(APPEND text "\ninline constexpr char ${id}[] = R\"glsl(${glsl})glsl\";\n")
endforeach()
string(APPEND text "\n}  // namespace surf2d::viewer::shaders\n")
# Rewrite only when the text changed (no rebuild of its includers otherwise).
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
