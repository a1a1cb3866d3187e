// SPDX-License-Identifier: MIT
// Runs the ctex-bake executable (CTEX_BAKE_EXE, set by tests/CMakeLists.txt) the way a user or a
// build pipeline does, for the tests of the CLI.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace ctex::bake::test {

/// What one ctex-bake run printed and how it exited.
struct CommandResult {
  int exit_code = -1;  ///< -1 when it could not be started or did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// Runs `ctex-bake <arguments>` through the shell (arguments are quoted by the caller).
inline CommandResult RunBake(const std::string& arguments) {
  const std::string command = std::string(CTEX_BAKE_EXE) + " " + arguments + " 2>&1";
  CommandResult run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace ctex::bake::test
