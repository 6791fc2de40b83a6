#pragma once
// The damaged-recording steps the CLI tests share: a recording cut off at a byte, `info` of a
// damaged file, and `repair` of it to a new file.
#include "support/run_binary.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <string_view>

namespace sh::test {

/// Writes `bytes` to `path`, replacing what was there (a recording cut off, damaged or restored).
inline void write_bytes(const std::string& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// `steadyhand info FILE` of a damaged recording: exit code 2, and `says` in what it printed.
inline void expect_info_of_damaged(const std::string& file, const std::string& says) {
  const Output info = run("info " + file);
  EXPECT_EQ(info.code, 2) << info.text;
  EXPECT_NE(info.text.find(says), std::string::npos) << info.text;
}

/// `steadyhand repair FILE --out OUT`, which must succeed: what it printed.
inline std::string repair_to(const std::string& file, const std::string& out) {
  const Output rep = run("repair " + file + " --out " + out);
  EXPECT_EQ(rep.code, 0) << rep.text;
  return rep.text;
}

}  // namespace sh::test
