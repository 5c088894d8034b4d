#pragma once
// Key checks of the JSON readers (meshes, edits): a file's object may hold
// only the keys its format defines, so a misspelt key is an error, not a
// silently ignored value. O(keys * allowed).
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace surf2d {

/// The first key of `obj` (an object) that is not in `allowed`, or nullptr.
inline const std::string* unknown_json_key(const nlohmann::json& obj, std::initializer_list<const char*> allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) return &it.key();
  }
  return nullptr;
}

/// `unknown key "KEY" (allowed: "a", "b", ...)`.
inline std::string unknown_json_key_message(const std::string& key, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + "\"" + a + "\"";
  return "unknown key \"" + key + "\" (allowed: " + list + ")";
}

}  // namespace surf2d
