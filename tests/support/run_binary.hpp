#pragma once
// Runs the real `steadyhand` binary with arguments, as a user would, and collects what it printed.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace sh::test {

struct Output {
  int code;
  std::string text;  // stdout and stderr together
};

inline Output run(const std::string& args) {
  const std::string cmd = std::string(STEADYHAND_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string s;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) s.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), s};
}

}  // namespace sh::test
