// The one error of the project's code that ends a glio command: bad user input (scenario files,
// --set, --seed, datasets, trajectory and report files, options), one line naming the file, line
// or option, the key and what was expected, with exit code 2; or a run that failed its own
// checks or its I/O midway, exit code 1. main maps it once: it prints "error: <what()>" (nothing
// for an empty message) and exits with exit_code() (exit codes: DESIGN.md).
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace glio {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, int exit_code = 2)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// `text` as one printable line: newlines, tabs and other control bytes as escapes (\n, \t,
// \xNN), cut to `max_chars` with the count of what was left out (a 10 MB value echoed by an
// error message stays one short line).
inline std::string OneLine(const std::string& text, std::size_t max_chars = 2000) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_chars) {
      out += "... (" + std::to_string(text.size() - i) + " more bytes)";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  return out;
}

}  // namespace glio
