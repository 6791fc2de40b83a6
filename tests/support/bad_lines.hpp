#pragma once
// Bad-input tables for text-file parsers: a good file with one line replaced, and the one-line
// InputError it must give ("FILE:LINE: key…: problem").
#include "steadyhand/base/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace sh::test {

/// `text` with its line `line` (1-based) replaced by `replacement`.
inline std::string with_line(const std::string& text, int line, const std::string& replacement) {
  std::string out;
  std::size_t pos = 0;
  for (int l = 1; pos < text.size(); ++l) {
    const std::size_t end = text.find('\n', pos);
    out += (l == line ? replacement : text.substr(pos, end - pos)) + "\n";
    pos = end + 1;
  }
  return out;
}

struct BadLine {
  int line;
  std::string text;
  std::string where;    ///< the message starts with it: "FILE:LINE: key"
  std::string problem;  ///< and holds it
};

/// For each case: parse(good with the case's line replaced) throws an InputError of one line that
/// starts with `where` and holds `problem`.
template <class Parse>
void expect_bad_lines(const std::string& good, const std::vector<BadLine>& cases, Parse parse) {
  for (const BadLine& c : cases) {
    try {
      parse(with_line(good, c.line, c.text));
      ADD_FAILURE() << "no error for line " << c.line << ": " << c.text;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_THAT(msg, ::testing::StartsWith(c.where)) << c.text;
      EXPECT_THAT(msg, ::testing::HasSubstr(c.problem)) << c.text;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

}  // namespace sh::test
