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

// A shell command line; "volray" in it is replaced by the program's path.
inline Result shell(std::string cmd) {
  for (std::size_t at = 0; (at = cmd.find("volray ", at)) != std::string::npos;) {
    cmd.replace(at, 6, VOLRAY_EXE);
    at += std::string(VOLRAY_EXE).size();
  }
  cmd = "bash -c '" + cmd + "' 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline Result run(const std::string& args) {
  return shell("volray " + args);
}

}  // namespace volray::test
