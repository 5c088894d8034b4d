#pragma once
// What every harness of fuzz/ shares (fuzz/README.md says how to add one).
//
// A harness is one file fuzz/fuzz_NAME.cpp defining
//   SURF2D_FUZZ_TARGET(std::string_view data) { ... }
// and one line surf2d_fuzzer(NAME LIBS ...) in fuzz/CMakeLists.txt. The body
// feeds `data` to one reader (or one whole command) and states what must hold
// for ANY input; a violated expectation aborts, so libFuzzer keeps the input
// as a crash. Beyond the sanitizers' reports (memory errors, undefined
// behaviour, leaks), libFuzzer's timeout (a hang) and RSS limit (exhausted
// memory), a finding is:
//   * an exception other than surf2d::InputError from a reader (a bad file is
//     bad input: exit 1, never "usage", never "unexpected failure");
//   * a message that does not name the input, that is empty, or that leaks
//     library internals (nlohmann's "[json.exception...", "std::", "nan"...);
//   * a broken round trip where the format promises one (checked by the
//     harness itself with expect()).
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"

namespace surf2d::fuzz {

/// The name every harness gives its input; messages must contain it.
inline const std::string kInputName = "fuzz-input";

/// Reports a finding and aborts (libFuzzer saves the input).
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "\n==surf2d fuzz finding== %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void expect(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

/// `message` without its quoted parts ('...' and "..."), which echo the
/// user's own text and may contain anything. Each quoted part leaves a
/// separator (0x1f) so that the text around it is not glued into a fragment
/// neither side has: `edits.scheunexpecte'd failure...` (a JSON path echoing a
/// key with a quote in it) is no "unexpected failure" (a fuzz finding of
/// session 8, fuzz/regressions/edits/).
inline std::string unquoted(std::string_view message) {
  std::string out;
  char open = 0;
  for (char c : message) {
    if (open) {
      if (c == open) open = 0;
    } else if (c == '\'' || c == '"') {
      open = c;
      out += '\x1f';
    } else {
      out += c;
    }
  }
  return out;
}

/// The input being run (set by SURF2D_FUZZ_TARGET): a fragment the input
/// itself contains is an echo of the user's text, not a leak.
inline std::string_view& current_input() {
  static std::string_view input;
  return input;
}

/// Fragments that must never reach a user outside quotes: library exception
/// texts, C++ type names, unprintable numbers (unless the input has them:
/// a message may quote an OBJ statement "'bad_alloc" that opens a quote).
inline const char* leaked_internal(std::string_view quoted_message) {
  const std::string message = unquoted(quoted_message);
  static const char* const bad[] = {"json.exception", "[json.", "nlohmann", "std::", "basic_string", "vector::",
                                    "unexpected failure", "internal error", "bad_alloc", "stoi", "stod", "what():"};
  for (const char* b : bad)
    if (message.find(b) != std::string::npos && current_input().find(b) == std::string_view::npos) return b;
  // A NaN printed as a number: "(-nan, inf)", "= nan".
  for (size_t at = message.find("nan"); at != std::string::npos; at = message.find("nan", at + 1)) {
    const char before = at == 0 ? ' ' : message[at - 1], after = at + 3 < message.size() ? message[at + 3] : ' ';
    if (std::string_view(" (-=,[").find(before) != std::string_view::npos &&
        std::string_view(" ,);]").find(after) != std::string_view::npos)
      return "nan";
  }
  return nullptr;
}

/// A user-facing message: non-empty, printable (no control characters: the
/// user's text is echoed escaped), names `name` (the file), leaks nothing.
inline void check_message(std::string_view message, const std::string& name = kInputName) {
  if (message.empty()) finding("an empty error message");
  for (char c : message)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') || c == 0x7f)
      finding("message contains control character " + std::to_string(static_cast<unsigned char>(c)) + ": " +
              std::string(message));
  if (const char* b = leaked_internal(message))
    finding("message leaks internals ('" + std::string(b) + "'): " + std::string(message));
  if (!name.empty() && message.find(name) == std::string_view::npos)
    finding("message does not name the input '" + name + "': " + std::string(message));
}

/// Runs a reader on bad input: only surf2d::InputError (ParseError,
/// TopologyError, ...) may come out, with a good message. Returns true when
/// `f` returned normally.
template <class F>
bool expect_input_errors(F&& f, const std::string& name = kInputName) {
  try {
    f();
    return true;
  } catch (const InputError& e) {
    check_message(e.what(), name);
  } catch (const std::bad_alloc&) {
    finding("out of memory (std::bad_alloc): a size limit or the memory guard is missing");
  } catch (const Error& e) {
    finding(std::string("a reader threw a surf2d error that is not an InputError (bad input must be exit 1): ") +
            e.what());
  } catch (const std::exception& e) {
    finding(std::string("a reader let a non-surf2d exception escape: ") + e.what());
  }
  return false;
}

/// A scratch directory of this process, created on first use and removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                              ("surf2d-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    static struct Cleanup {
      std::filesystem::path d;
      ~Cleanup() {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    } cleanup{d};
    return d;
  }();
  return dir;
}

/// Writes `data` to scratch_dir()/name and returns the path.
inline std::filesystem::path write_scratch(const std::string& name, std::string_view data) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) finding("cannot write the scratch file " + p.string());
  return p;
}

/// The mesh file extension for `data`, guessed from its first bytes as a user's
/// file would be named: "ply" -> .ply, "OFF"/"COFF" -> .off, '{' -> .gmesh.json,
/// anything else -> .obj.
inline std::string mesh_extension(std::string_view data) {
  size_t i = 0;
  while (i < data.size() && (data[i] == ' ' || data[i] == '\n' || data[i] == '\r' || data[i] == '\t')) ++i;
  const std::string_view s = data.substr(i);
  if (s.substr(0, 3) == "ply") return ".ply";
  if (s.substr(0, 3) == "OFF" || s.substr(0, 4) == "COFF") return ".off";
  if (s.substr(0, 1) == "{") return ".gmesh.json";
  return ".obj";
}

/// A small deterministic choice from the input (so that a saved input
/// reproduces the same run): byte `k` of a hash of `data`.
inline unsigned choice(std::string_view data, unsigned k) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  return static_cast<unsigned>((h >> (8 * (k % 8))) & 0xff);
}

}  // namespace surf2d::fuzz

/// Defines the harness body: `void body(std::string_view data)`.
#define SURF2D_FUZZ_TARGET(param)                                                        \
  static void surf2d_fuzz_body(param);                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {   \
    const std::string_view input(reinterpret_cast<const char*>(bytes), size);            \
    surf2d::fuzz::current_input() = input;                                               \
    surf2d_fuzz_body(input);                                                             \
    return 0;                                                                            \
  }                                                                                      \
  static void surf2d_fuzz_body(param)
