// Runs the volray program as a user does, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#ifndef VOLRAY_EXE
#error "VOLRAY_EXE must be defined by the build"
#endif

namespace volray::test {

struct Result {
  int status;
  std::string output;  // stdout and stderr together
};

inline Result run(const std::string& args) {
  std::string cmd = std::string(VOLRAY_EXE) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace volray::test
