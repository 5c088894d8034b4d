#include "core/json_read.h"

#include <cctype>
#include <cmath>
#include <optional>
#include <vector>

#include "core/errors.h"

namespace surf2d {
namespace {

using nlohmann::json;

/// A JSON path for messages, shortened in the middle when very deep.
std::string shorten_path(const std::string& path) {
  if (path.size() <= 96) return path;
  // Cut at element boundaries: "$.a[0][0][0]...(57 more)...[0][0]".
  size_t head = path.find_last_of(".[", 40);
  size_t tail = path.find_first_of(".[", path.size() - 32);
  if (head == std::string::npos || tail == std::string::npos || tail <= head) return path;
  int skipped = 0;
  for (size_t i = head; i < tail; ++i) skipped += path[i] == '.' || path[i] == '[';
  return path.substr(0, head) + "...(" + std::to_string(skipped) + " more levels)..." + path.substr(tail);
}

/// "syntax error while parsing object key - unexpected '}'; expected string
/// literal" -> "in an object key: unexpected '}'; expected a string".
std::string user_terms(std::string detail) {
  const std::string prefix = "syntax error while parsing ";
  std::string context;
  if (detail.compare(0, prefix.size(), prefix) == 0) {
    detail.erase(0, prefix.size());
    const size_t dash = detail.find(" - ");
    if (dash != std::string::npos) {
      context = detail.substr(0, dash);
      detail.erase(0, dash + 3);
    }
  }
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t at = detail.find(from); at != std::string::npos; at = detail.find(from, at + to.size()))
      detail.replace(at, from.size(), to);
  };
  replace_all("string literal", "a string");
  replace_all("<end of input>", "the end of the file");
  replace_all("last read:", "read");
  // The token nlohmann read, echoed raw between quotes (a token holding a
  // quote, "a'b", would end the quoted part early): quoted as every echo of
  // the user's text is (core/errors.h).
  const std::string lead = "read '";
  if (const size_t at = detail.find(lead); at != std::string::npos) {
    const size_t start = at + lead.size();
    // The token ends where nlohmann's own ending begins: "'" at the end of
    // the message, or "'; expected X" with X one of its token names (the
    // token itself may hold either text).
    size_t end = std::string::npos;
    static const char* const expected[] = {"a string", "the end of the file", "number literal", "true literal",
                                           "false literal", "null literal", "'['", "'{'", "']'", "'}'", "':'",
                                           "','", "'[', '{', or a literal", "<uninitialized>", "<parse error>",
                                           "unknown token", "end of input"};
    for (const char* x : expected) {
      const std::string tail = std::string("'; expected ") + x;
      if (detail.size() >= start + tail.size() && detail.compare(detail.size() - tail.size(), tail.size(), tail) == 0)
        end = detail.size() - tail.size();
    }
    if (end == std::string::npos && detail.size() > start && detail.back() == '\'') end = detail.size() - 1;
    if (end != std::string::npos)
      detail.replace(at + lead.size() - 1, end + 1 - (at + lead.size() - 1),
                     quoted_text(std::string_view(detail).substr(start, end - start), 60));
  }
  std::string out = "invalid JSON";
  if (!context.empty()) {
    const bool vowel = std::string("aeiou").find(context[0]) != std::string::npos;
    out += std::string(" in ") + (vowel ? "an " : "a ") + context;
  }
  out += ": " + detail;
  if (detail.find("unexpected end of input") != std::string::npos) out += " (is the file truncated?)";
  return out;
}

/// Builds the DOM from nlohmann's SAX events, enforcing the depth limit and
/// unique keys, and keeps what is needed to report an error.
class Builder : public nlohmann::json_sax<json> {
 public:
  json root;
  // Set when parsing stopped: either nlohmann's error (position known) or ours.
  std::optional<size_t> error_position;
  std::string error_message;
  bool too_deep = false;
  std::string duplicate_path;  // unshortened only when short: then it can be located

  bool null() override { return put(json(nullptr)); }
  bool boolean(bool v) override { return put(json(v)); }
  bool number_integer(number_integer_t v) override { return put(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return put(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return put(json(v)); }
  bool string(string_t& v) override { return put(json(std::move(v))); }
  bool binary(binary_t& v) override { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    if (f.node->contains(k)) {
      duplicate_path = path_with(k);
      error_message = path_with(k) + ": duplicate key \"" + k +
                      "\" (JSON readers would silently keep only one of the values); remove one";
      return false;
    }
    f.key = k;
    slot_ = &(*f.node)[k];
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) override {
    error_position = position;
    if (ex.id == 406) {  // number overflow: the lexer's token is the number; point at its start
      error_position = position >= last_token.size() ? position - last_token.size() + 1 : 1;
      error_message = "the number " + last_token + " is out of range (a double holds magnitudes up to 1.8e308)";
      return false;
    }
    std::string what = ex.what();
    const size_t column = what.find(", column ");
    const size_t colon = column == std::string::npos ? what.find("] ") : what.find(": ", column);
    if (colon != std::string::npos) what.erase(0, colon + 2);
    error_message = user_terms(what);
    return false;
  }

 private:
  struct Frame {
    json* node;
    std::string key;  // object: the current key
    long count = 0;   // array: elements so far
  };

  std::string path_with(const std::string& last_key = {}) const {
    // (appended piecewise: GCC 12 warns falsely, -Wrestrict, on "." + std::string)
    std::string p = "$";
    auto index = [&p](long i) {
      p += '[';
      p += std::to_string(i);
      p += ']';
    };
    for (size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const bool last = i + 1 == frames_.size();
      if (f.node->is_object()) {
        if (!last || !last_key.empty()) {
          p += '.';
          p += last ? last_key : f.key;
        }
      } else if (!last) {
        index(f.count - 1);
      } else if (last_key.empty()) {
        index(f.count);
      }
    }
    return shorten_path(p);
  }

  json* place(json&& v) {
    if (frames_.empty()) {
      root = std::move(v);
      return &root;
    }
    Frame& f = frames_.back();
    if (f.node->is_array()) {
      auto& a = f.node->get_ref<json::array_t&>();
      a.push_back(std::move(v));
      ++f.count;
      return &a.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }
  bool put(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& container) {
    if (static_cast<int>(frames_.size()) + 1 > kMaxJsonDepth) {
      too_deep = true;
      std::string p = path_with();
      if (!frames_.empty() && frames_.back().node->is_object()) p = path_with(frames_.back().key);
      error_message = shorten_path(p) + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                      " arrays/objects, surf2d's limit for JSON files (no surf2d format needs more than 6); "
                      "flatten or remove that data";
      return false;
    }
    json* node = place(std::move(container));
    frames_.push_back({node, {}, 0});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  std::vector<Frame> frames_;
  json* slot_ = nullptr;
};

/// Byte offset of the first '[' or '{' that opens nesting level `depth`
/// (the root container is level 1), outside strings; npos when none.
size_t opening_at_depth(std::string_view t, int depth) {
  int d = 0;
  for (size_t p = 0; p < t.size(); ++p) {
    const char c = t[p];
    if (c == '"') {
      for (++p; p < t.size() && t[p] != '"'; ++p)
        if (t[p] == '\\') ++p;
    } else if (c == '[' || c == '{') {
      if (++d == depth) return p;
    } else if (c == ']' || c == '}') {
      --d;
    }
  }
  return std::string_view::npos;
}

std::string read_key(std::string_view t, size_t& p) {  // at '"'; escapes kept as the escaped character
  std::string out;
  for (++p; p < t.size() && t[p] != '"'; ++p) {
    if (t[p] == '\\' && p + 1 < t.size()) ++p;
    out += t[p];
  }
  ++p;
  return out;
}

}  // namespace

double json_dom_bytes(std::string_view t) {
  // nlohmann on 64-bit libstdc++: a value is 16 bytes; an array a heap vector
  // (24 + malloc's 16) of 16-byte slots whose capacity is the next power of
  // two (push_back), ~1.5x the elements on average; an object a heap map (48
  // + 16) and per key a tree node (32 + a 32-byte string + the 16-byte value
  // + 16); a string longer than 15 bytes its own block.
  double commas = 0, colons = 0, arrays = 0, objects = 0, nonempty = 0, long_strings = 0;
  for (size_t p = 0; p < t.size(); ++p) {
    const char c = t[p];
    if (c == '"') {
      const size_t start = p;
      for (++p; p < t.size() && t[p] != '"'; ++p)
        if (t[p] == '\\') ++p;
      const double len = static_cast<double>(p - start - 1);
      if (len > 15) long_strings += len + 1 + 16;
    } else if (c == ',') {
      ++commas;
    } else if (c == ':') {
      ++colons;
    } else if (c == '[' || c == '{') {
      (c == '[' ? arrays : objects) += 1;
      size_t q = p + 1;
      while (q < t.size() && std::isspace(static_cast<unsigned char>(t[q]))) ++q;
      if (q < t.size() && t[q] != ']' && t[q] != '}') ++nonempty;
    }
  }
  const double values = 1 + commas + nonempty;
  const double elements = std::max(0.0, values - colons - 1);
  return 16 + arrays * 40 + elements * 24 + objects * 64 + colons * 96 + long_strings;
}

std::string json_member_path(std::string_view parent, const std::string& key) {
  bool plain = !key.empty() && !std::isdigit(static_cast<unsigned char>(key[0]));
  for (char c : key) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  std::string out(parent);
  if (plain) return out + (out.empty() ? "" : ".") + key;
  return out + "[" + nlohmann::json(key).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "]";
}

size_t find_json_path(std::string_view t, std::string_view target, int occurrence) {
  if (target.substr(0, 2) == "$.") target.remove_prefix(2);
  else if (target.substr(0, 1) == "$") target.remove_prefix(1);  // "$" (the root) or "$[\"key\"]"
  struct Frame {
    bool object;
    long index;
    size_t base;  // path length of the container itself
  };
  std::vector<Frame> stack;
  std::string path;
  size_t p = 0;
  auto ws = [&] {
    while (p < t.size() && std::isspace(static_cast<unsigned char>(t[p]))) ++p;
  };
  for (;;) {
    // At a value whose path is `path`.
    ws();
    if (p >= t.size()) return std::string_view::npos;
    if (path == target && --occurrence <= 0) return p;
    const char c = t[p];
    if (c == '{' || c == '[') {
      stack.push_back({c == '{', -1, path.size()});
      ++p;
    } else if (c == '"') {
      read_key(t, p);
    } else {
      const size_t start = p;
      while (p < t.size() && t[p] != ',' && t[p] != ']' && t[p] != '}' && t[p] != ':' &&
             !std::isspace(static_cast<unsigned char>(t[p])))
        ++p;
      if (p == start) return std::string_view::npos;  // not a value: malformed text
    }
    // Move to the next value.
    for (;;) {
      if (stack.empty()) return std::string_view::npos;
      Frame& f = stack.back();
      ws();
      if (p >= t.size()) return std::string_view::npos;
      const char close = f.object ? '}' : ']';
      if (t[p] == close) {
        ++p;
        path.resize(f.base);
        stack.pop_back();
        continue;
      }
      if (f.index >= 0) {
        if (t[p] != ',') return std::string_view::npos;
        ++p;
        ws();
      }
      ++f.index;
      path.resize(f.base);
      if (f.object) {
        if (p >= t.size() || t[p] != '"') return std::string_view::npos;
        const std::string key = read_key(t, p);
        ws();
        if (p >= t.size() || t[p] != ':') return std::string_view::npos;
        ++p;
        const std::string parent = path;
        path = json_member_path(parent, key);
      } else {
        path += '[';
        path += std::to_string(f.index);
        path += ']';
      }
      break;
    }
  }
}

long line_of_json_path(std::string_view text, std::string_view path, int occurrence) {
  const size_t at = find_json_path(text, path, occurrence);
  return at == std::string_view::npos ? 0 : line_and_column(text, at).first;
}

std::pair<long, long> line_and_column(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  long line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return {line, static_cast<long>(offset - line_start) + 1};
}

json parse_json_text(std::string_view text, const std::string& name) {
  Builder b;
  const bool ok = json::sax_parse(text.begin(), text.end(), &b, json::input_format_t::json, /*strict=*/true);
  if (ok) return std::move(b.root);
  std::optional<size_t> at = b.error_position;
  if (at && *at > 0) *at -= 1;  // nlohmann counts the character it stopped after
  if (!at && b.too_deep) at = opening_at_depth(text, kMaxJsonDepth + 1);
  if (!at && !b.duplicate_path.empty()) {
    const size_t second = find_json_path(text, b.duplicate_path, 2);
    if (second != std::string_view::npos) at = second;
  }
  if (at && *at != std::string_view::npos) {
    const auto [line, column] = line_and_column(text, *at);
    throw ParseError(name, line, "column " + std::to_string(column) + ": " + b.error_message);
  }
  throw ParseError(name, 0, b.error_message);
}

}  // namespace surf2d
