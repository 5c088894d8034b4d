#pragma once
// Private: one reader and one writer per file format (io_json.cpp, io_obj.cpp,
// io_ply.cpp, io_off.cpp). Readers check syntax, numbers and index ranges;
// parse_mesh_string() adds the empty-file and no-faces checks.
#include <ostream>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/errors.h"
#include "halfedge/mesh.h"

namespace surf2d::detail {

Mesh parse_json(std::string_view text, const std::string& file, Warnings* warnings);
Mesh mesh_from_json(const nlohmann::json& root, std::string_view text, const std::string& file, Warnings* warnings);
Mesh parse_obj(std::string_view text, const std::string& file, Warnings* warnings);
Mesh parse_ply(std::string_view text, const std::string& file, Warnings* warnings);
Mesh parse_off(std::string_view text, const std::string& file, Warnings* warnings);

void write_json(const Mesh& mesh, std::ostream& out);
void write_obj(const Mesh& mesh, std::ostream& out);
void write_ply(const Mesh& mesh, std::ostream& out, bool binary);
void write_off(const Mesh& mesh, std::ostream& out);

}  // namespace surf2d::detail
