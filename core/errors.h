#pragma once
// surf2d's exception hierarchy. Every message says what went wrong, where
// (file:line, or the vertex / face / edge index) and, where it helps, what to
// do about it. Nothing in surf2d fails silently or returns a bool for failure.
#include <stdexcept>
#include <string>
#include <vector>

namespace surf2d {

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
    s.append(": ");
    for (char c : message) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\n' && c != '\t') || u == 0x7f) {
        static const char hex[] = "0123456789abcdef";
        s.append("\\x").push_back(hex[u >> 4]);
        s.push_back(hex[u & 15]);
      } else {
        s.push_back(c);
      }
    }
    return s;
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
