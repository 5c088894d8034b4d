#include "viewer/script.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "core/errors.h"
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

const std::vector<std::string>& script_action_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : action_fields()) n.push_back(k);
    return n;
  }();
  return names;
}

std::vector<ScriptAction> parse_script(const std::string& text, const std::string& name) {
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
    auto it = action_fields().find(act);
    if (it == action_fields().end()) {
      std::string list;
      for (const auto& n : script_action_names()) list += (list.empty() ? "" : ", ") + n;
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
  return parse_script(text, path.string());
}

}  // namespace surf2d::viewer
