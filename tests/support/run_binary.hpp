#pragma once
// Runs the real `steadyhand` binary with arguments, as a user would, and collects what it printed.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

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

/// Bad input as the program must answer it: exit code 2 and one line of text that contains `part`.
inline ::testing::AssertionResult one_line_error(const Output& o, const std::string& part) {
  if (o.code != 2) return ::testing::AssertionFailure() << "exit code " << o.code << ", not 2: " << o.text;
  if (std::count(o.text.begin(), o.text.end(), '\n') != 1 || o.text.back() != '\n')
    return ::testing::AssertionFailure() << "not one line: " << o.text;
  if (o.text.find(part) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << part << "' not in: " << o.text;
  return ::testing::AssertionSuccess();
}

}  // namespace sh::test
