#include "edits/mesh_file.h"

#include <fstream>
#include <set>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "edits/edits_json.h"
#include "halfedge/io.h"
#include "halfedge/validate.h"

namespace surf2d {
namespace {

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read error");
  return bytes;
}

// A SAX pass that rejects a key repeated within one JSON object (nlohmann's
// DOM would keep only the last value: a silently different mesh or edit).
class DuplicateKeyCheck : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}
  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    stack_.push_back({true, {}, {}, 0});
    return true;
  }
  bool key(string_t& k) override {
    Frame& top = stack_.back();
    if (!top.keys.insert(k).second) {
      std::string where;
      for (size_t i = 0; i + 1 < stack_.size(); ++i) where += selector(stack_[i], where.empty());
      if (!where.empty()) where += '.';
      where += k;
      throw ParseError(file_, 0, where + ": duplicate key \"" + k +
                                     "\" (JSON readers would silently keep only one of the values); remove one");
    }
    top.key = k;
    return true;
  }
  bool end_object() override { return end(); }
  bool start_array(std::size_t) override {
    stack_.push_back({false, {}, {}, 0});
    return true;
  }
  bool end_array() override { return end(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // the DOM parse reports syntax errors with their position
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;  // object: the current key
    size_t index;     // array: the current element
  };
  static std::string selector(const Frame& f, bool first) {
    std::string s;
    if (!f.object) {
      s.push_back('[');
      s.append(std::to_string(f.index));
      s.push_back(']');
    } else {
      if (!first) s.push_back('.');
      s.append(f.key);
    }
    return s;
  }
  bool value() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
    return true;
  }
  bool end() {
    stack_.pop_back();
    return value();
  }
  std::string file_;
  std::vector<Frame> stack_;
};

}  // namespace

void check_duplicate_keys(const std::string& json_text, const std::string& file) {
  DuplicateKeyCheck duplicates(file);
  nlohmann::json::sax_parse(json_text, &duplicates, nlohmann::json::input_format_t::json, /*strict=*/true);
}

MeshWithEdits read_mesh_with_edits(const std::filesystem::path& path, Warnings* warnings) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) return {read_mesh(path, warnings), Edits{}};
  const std::string bytes = read_bytes(path);
  check_duplicate_keys(bytes, path.string());
  nlohmann::json root = nlohmann::json::parse(bytes, nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object() || !root.contains("edits"))
    return {read_mesh(path, warnings), Edits{}};  // halfedge reports any syntax error itself

  MeshWithEdits out;
  out.edits = edits_from_json(root["edits"], path.string());
  // halfedge's reader rejects unknown keys: hand it the file without "edits".
  root.erase("edits");
  out.mesh = parse_mesh_string(root.dump(), FileFormat::Json, path.string(), warnings);
  const int before = out.mesh.num_vertices();
  validate(out.mesh, path.string(), warnings);
  if (out.mesh.num_vertices() != before && !out.edits.empty())
    throw InputError(path.string() + ": validation removed " + std::to_string(before - out.mesh.num_vertices()) +
                     " unused vertices, which renumbers the vertices the file's " + std::to_string(out.edits.size()) +
                     " edits refer to; remove the unused vertices and their edits by hand");
  return out;
}

std::string format_mesh_with_edits(const Mesh& mesh, const Edits& edits) {
  std::string text = format_mesh(mesh, FileFormat::Json);
  if (edits.empty()) return text;
  const std::string tail = "\n}\n";
  if (text.size() < tail.size() || text.compare(text.size() - tail.size(), tail.size(), tail) != 0)
    throw Error("format_mesh_with_edits: unexpected end of the native JSON text");
  text.resize(text.size() - tail.size());
  text += ",\n  \"edits\": " + format_edits_json(edits) + tail;
  return text;
}

void write_mesh_with_edits(const Mesh& mesh, const Edits& edits, const std::filesystem::path& path) {
  const FileFormat format = format_from_path(path);
  if (format != FileFormat::Json) {
    if (!edits.empty())
      throw ArgumentError("'" + path.string() + "': only the native *.gmesh.json format can store the " +
                          std::to_string(edits.size()) + " multi-resolution edits; save as *.gmesh.json");
    write_mesh(mesh, path);
    return;
  }
  write_bytes_atomic(path, format_mesh_with_edits(mesh, edits));
}

}  // namespace surf2d
