#pragma once
// --script FILE: a JSON list of actions run in order, one per frame, for
// tests and demos (docs/edits.md lists every action and its fields):
//   [{"action": "open", "path": "examples/x.gmesh.json"},
//    {"action": "set_level", "level": 2}, {"action": "select", "vertex": 17},
//    {"action": "move", "delta": [0.5, 0]}, {"action": "set_color", "color": "#ff8000", "mode": "pin"},
//    {"action": "set_weight", "from": 0, "to": 1, "d": 1.2}, {"action": "undo"}, {"action": "redo"},
//    {"action": "save", "path": "out.gmesh.json"}, {"action": "screenshot", "path": "shot.png"},
//    {"action": "set_scheme", "scheme": "binary"}, {"action": "stats", "label": "..."},
//    {"action": "request_close"}, {"action": "answer_close", "answer": "save"},
//    {"action": "expect", "error_contains": "...", "redraw": "partial"}, {"action": "quit"}]
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.h"

namespace surf2d::viewer {

/// One action being run: its fields, and the checks the handlers share
/// (messages name the action by its index in the script). ArgumentError for
/// a missing field or a malformed point.
struct ActionCall {
  const nlohmann::json& j;
  std::string where;
  const nlohmann::json& need(const char* key) const;
  Vec2 vec2(const char* key) const;
};

struct ScriptAction {
  std::string name;       ///< the "action" field
  nlohmann::json args;    ///< the whole object
  int index = 0;          ///< position in the file, for messages
};

/// One action of the script language: its name and the fields it takes
/// besides "action".
struct ScriptActionSpec {
  std::string name;
  std::vector<std::string> fields;
};
/// The script language: the viewer's table of actions (script_actions.cpp,
/// where each row also has the action's handler).
const std::vector<ScriptActionSpec>& script_action_specs();

/// Every action name a script may use, sorted.
const std::vector<std::string>& script_action_names();

/// Reads and checks a script: a JSON array of objects with a known "action"
/// and only that action's fields. Throws ParseError naming the file and the
/// action index.
std::vector<ScriptAction> read_script(const std::filesystem::path& path);
/// Same, from text.
std::vector<ScriptAction> parse_script(const std::string& text, const std::string& name);
/// Same against another table of actions (the shading mode's,
/// viewer/shading_viewer.h).
std::vector<ScriptAction> parse_script(const std::string& text, const std::string& name,
                                       const std::vector<ScriptActionSpec>& specs);

}  // namespace surf2d::viewer
