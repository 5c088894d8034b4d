#pragma once
// The one JSON parser every surf2d JSON reader uses (meshes, edits, drawings,
// viewer scripts, and any new reader): nlohmann's parser behind designed
// limits and messages in the user's terms.
//
// What it refuses, each with a ParseError naming the file, the line and
// column, and the JSON path where one exists:
//  * invalid JSON: "file:3: column 17: invalid JSON in an object key:
//    unexpected '}'; expected a string" (never nlohmann's exception text);
//  * nesting deeper than kMaxJsonDepth arrays/objects (the path of the element
//    that goes too deep, shortened);
//  * a number that does not fit a double ("1e999");
//  * a key repeated within one object (JSON readers would keep only one of
//    the values: a silently different file).
// The parser is iterative and the depth limit keeps every recursive consumer
// (dump(), the readers' own walks) far from the stack's end. Cost: O(text);
// memory: the DOM, 8-30 bytes per byte of text (json_dom_bytes() estimates it
// before parsing, for the memory guards).
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace surf2d {

/// Deepest nesting of arrays and objects (the root counts as 1) any reader
/// accepts. surf2d's formats need at most 6; the limit leaves room for
/// comments and other tools' extra data while keeping recursion shallow.
inline constexpr int kMaxJsonDepth = 64;


/// Parses `text` (`name` is used in messages) under the limits above.
nlohmann::json parse_json_text(std::string_view text, const std::string& name);

/// The memory parse_json_text() will allocate for `text`'s DOM (malloc
/// overhead and vector growth included), from one pass counting values,
/// containers, keys and long strings. O(text), no allocation.
double json_dom_bytes(std::string_view text);

/// The JSON path of member `key` of the object at `parent`, as every reader
/// writes paths: "parent.key" for a key of letters, digits and '_' (not
/// starting with a digit), otherwise parent["key"] with the key escaped as a
/// JSON string, so that a key such as "a[1].b" cannot be read as a path and
/// the user's text stays quoted. An empty `parent` (the root) gives the key
/// alone.
std::string json_member_path(std::string_view parent, const std::string& key);

/// Byte offset of the `occurrence`-th value (1 = the first) at JSON path
/// `path` in `text`, npos when there is none. Paths are written as the
/// readers write them: "vertices[12].xy[0]", "$.curves[2].points[5]" ("$."
/// optional, "$" or "" the root), members by json_member_path(). Tolerates malformed text (npos). O(text).
size_t find_json_path(std::string_view text, std::string_view path, int occurrence = 1);
/// The line of that value, 0 when not found: for messages.
long line_of_json_path(std::string_view text, std::string_view path, int occurrence = 1);

/// Line (1-based) and column (1-based, in bytes) of byte `offset` of `text`.
std::pair<long, long> line_and_column(std::string_view text, size_t offset);

}  // namespace surf2d
