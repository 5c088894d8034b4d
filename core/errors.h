#pragma once
// surf2d's exception hierarchy. Every message says what went wrong, where
// (file:line, or the vertex / face / edge index) and, where it helps, what to
// do about it. Nothing in surf2d fails silently or returns a bool for failure.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace surf2d {

/// `text` as a message may show it: control characters (echoed from a file,
/// e.g. a JSON key "\u001b[2J") written as \xNN, so that a message never
/// carries them to a terminal. Newlines and tabs stay; UTF-8 stays. O(size).
inline std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  static const char hex[] = "0123456789abcdef";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) {
      out.append("\\x").push_back(hex[u >> 4]);
      out.push_back(hex[u & 15]);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

/// What quoted_text() keeps of bytes outside ASCII.
enum class QuoteBytes {
  Utf8,   ///< kept (names and text a user typed)
  Ascii,  ///< written as \xNN too (tokens of formats that are ASCII, where such a byte is binary garbage)
};

/// The user's `text` in single quotes for a message: at most `max` bytes of it
/// (then "..."), control characters, the backslash and the single quote
/// written as \xNN, so that the quoted part ends where it seems to (a value
/// a'b would otherwise read as 'a'b') and a message never carries raw binary
/// to the terminal. UTF-8 stays unless `bytes` is Ascii. O(max).
inline std::string quoted_text(std::string_view text, std::size_t max = 40, QuoteBytes bytes = QuoteBytes::Utf8) {
  std::string out = "'";
  static const char hex[] = "0123456789abcdef";
  for (const char c : text.substr(0, max)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || (u > 0x7f && bytes == QuoteBytes::Ascii) || c == '\\' || c == '\'') {
      out.append("\\x").push_back(hex[u >> 4]);
      out.push_back(hex[u & 15]);
    } else {
      out.push_back(c);
    }
  }
  if (text.size() > max) out += "...";
  return out + "'";
}

/// Base of every surf2d exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input data: a malformed file, an invalid mesh, a NaN, a crossing curve.
/// The command-line tool maps it to exit code 1.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A file could not be parsed. what() is "FILE:LINE: message", with control
/// characters of the message (echoed from the file: a JSON key "\u001b[2J")
/// written as \xNN, so that an error never carries them to a terminal.
class ParseError : public InputError {
 public:
  ParseError(const std::string& file, long line, const std::string& message)
      : InputError(compose(file, line, message)), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

 private:
  static std::string compose(const std::string& file, long line, const std::string& message) {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    return s.append(": ").append(printable(message));
  }
  std::string file_;
  long line_;
};

/// The mesh is not a valid gradient mesh (non-manifold, degenerate face, ...).
class TopologyError : public InputError {
 public:
  using InputError::InputError;
};

/// A file could not be opened, read or written (permissions, disk full, ...).
class IoError : public Error {
 public:
  using Error::Error;
};

/// An API function was called with arguments outside its contract.
class ArgumentError : public Error {
 public:
  using Error::Error;
};

/// Non-fatal diagnostics (unused vertices dropped, folds, weights that fold).
/// Functions that can warn append human-readable lines here.
using Warnings = std::vector<std::string>;

}  // namespace surf2d
