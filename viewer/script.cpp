#include "viewer/script.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "core/errors.h"
#include "core/file_kind.h"
#include "core/json_read.h"

namespace surf2d::viewer {
namespace {

// The table's fields by action name (sorted).
const std::map<std::string, std::vector<std::string>>& action_fields() {
  static const std::map<std::string, std::vector<std::string>> fields = [] {
    std::map<std::string, std::vector<std::string>> f;
    for (const ScriptActionSpec& a : script_action_specs()) f.emplace(a.name, a.fields);
    return f;
  }();
  return fields;
}

}  // namespace

const nlohmann::json& ActionCall::need(const char* key) const {
  if (!j.contains(key)) throw ArgumentError(where + ": missing \"" + key + "\"");
  return j[key];
}

Vec2 ActionCall::vec2(const char* key) const {
  const auto& v = need(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw ArgumentError(where + ": \"" + key + "\" must be [x, y]");
  return Vec2{v[0].get<double>(), v[1].get<double>()};
}

const std::vector<std::string>& script_action_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : action_fields()) n.push_back(k);
    return n;
  }();
  return names;
}

std::vector<ScriptAction> parse_script(const std::string& text, const std::string& name) {
  return parse_script(text, name, script_action_specs());
}

std::vector<ScriptAction> parse_script(const std::string& text, const std::string& name,
                                       const std::vector<ScriptActionSpec>& specs) {
  std::map<std::string, std::vector<std::string>> fields;
  for (const ScriptActionSpec& a : specs) fields.emplace(a.name, a.fields);
  // depth, repeated keys, numbers and syntax: core/json_read.h
  const nlohmann::json root = parse_json_text(text, name);
  if (!root.is_array()) throw ParseError(name, 0, "a script is a JSON array of actions");
  std::vector<ScriptAction> out;
  for (size_t i = 0; i < root.size(); ++i) {
    const std::string where = "action " + std::to_string(i);
    auto fail = [&](const std::string& what) {
      throw ParseError(name, line_of_json_path(text, "[" + std::to_string(i) + "]"), what);
    };
    const auto& a = root[i];
    if (!a.is_object() || !a.contains("action") || !a["action"].is_string())
      fail(where + ": expected an object with an \"action\" string");
    const std::string act = a["action"].get<std::string>();
    auto it = fields.find(act);
    if (it == fields.end()) {
      std::string list;
      for (const auto& [n, f] : fields) list += (list.empty() ? "" : ", ") + n;
      fail(where + ": unknown action \"" + act + "\" (known: " + list + ")");
    }
    for (auto f = a.begin(); f != a.end(); ++f) {
      if (f.key() == "action") continue;
      if (std::find(it->second.begin(), it->second.end(), f.key()) == it->second.end())
        fail(where + " (" + act + "): unknown field \"" + f.key() + "\"");
    }
    out.push_back({act, a, static_cast<int>(i)});
  }
  return out;
}

std::vector<ScriptAction> read_script(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open the script");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return parse_script(text, path.string());
  } catch (const InputError&) {
    // a mesh or a drawing given as the script: say so (core/file_kind.h)
    const FileKind kind = detect_file_kind(text);
    if (kind == FileKind::Unknown || kind == FileKind::ViewerScript) throw;
    throw InputError(wrong_kind_message(path.string(), kind, "a viewer script (a JSON list of actions)"));
  }
}

}  // namespace surf2d::viewer
