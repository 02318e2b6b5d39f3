// Runs the built glio binary as a child process for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace app_test {

struct ProcessResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr, interleaved
};

inline std::string GlioPath() { return std::string(GLIO_BINARY_DIR) + "/glio"; }

// Runs a shell command line; its stdout (and whatever it redirects there) and exit code.
inline ProcessResult RunCommand(const std::string& command) {
  ProcessResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// Runs `env <env> glio <args>` (args already shell-quoted where needed) from the source
// directory; `env` holds NAME=value words for glio's environment (or is empty).
inline ProcessResult RunGlioWithEnv(const std::string& env, const std::string& args) {
  return RunCommand("cd '" + std::string(GLIO_SOURCE_DIR) + "' && " +
                    (env.empty() ? "" : "env " + env + " ") + "'" + GlioPath() + "' " + args +
                    " 2>&1");
}

// Runs `glio <args>` (args already shell-quoted where needed) from the source directory.
inline ProcessResult RunGlio(const std::string& args) { return RunGlioWithEnv("", args); }

// A fresh scratch folder for one test.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(GLIO_BINARY_DIR) / "test_scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The whole file, byte for byte (empty when it cannot be read).
inline std::string Bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The number of '\n' in `text`.
inline int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A short stretch of the quick scenario (its standstill covers the core's default 3 s IMU
// calibration, which a replay without --config uses).
inline constexpr const char* kTinyRun =
    " --set duration_s=4.5 --set world.rows=2 --set world.row_length_m=10 --quiet";

}  // namespace app_test
