// InputError's one-line message names the file and the line or offset, and keeps each part apart.
#include "steadyhand/base/errors.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(InputError, AnOptionProblemIsItsOwnText) {
  const InputError e("--theta: must be >= 0");
  EXPECT_STREQ(e.what(), "--theta: must be >= 0");
  EXPECT_EQ(e.file(), "");
  EXPECT_FALSE(e.line().has_value());
  EXPECT_FALSE(e.offset().has_value());
}

TEST(InputError, AWholeFileProblemNamesTheFile) {
  const InputError e("a.toml", "cannot open the settings file");
  EXPECT_STREQ(e.what(), "a.toml: cannot open the settings file");
  EXPECT_EQ(e.file(), "a.toml");
  EXPECT_EQ(e.problem(), "cannot open the settings file");
}

TEST(InputError, ATextFileProblemNamesTheLine) {
  const InputError e = InputError::at_line("p.toml", 7, "tension: must be in [0, 1)");
  EXPECT_STREQ(e.what(), "p.toml:7: tension: must be in [0, 1)");
  EXPECT_EQ(e.line(), 7u);
  EXPECT_FALSE(e.offset().has_value());
}

TEST(InputError, ADecoderProblemGetsItsOffsetFromTheStartOfTheFile) {
  const InputError e("g.shreplay", 36, Problem{"configuration checksum mismatch", 4});
  EXPECT_STREQ(e.what(), "g.shreplay: offset 40: configuration checksum mismatch");
  EXPECT_EQ(e.offset(), 40u);
  EXPECT_EQ(e.problem(), "configuration checksum mismatch");
  const InputError at_start("g.shreplay", 0, Problem{"not a steadyhand replay", std::nullopt});
  EXPECT_STREQ(at_start.what(), "g.shreplay: offset 0: not a steadyhand replay");
}

TEST(InputError, QuotedUserTextCannotBreakTheLine) {
  // Every constructor escapes control characters: a name with a line end in it, quoted in a
  // message, stays on the message's one line.
  const InputError option("unknown method 'a\nb\x01' (expected UC)");
  EXPECT_STREQ(option.what(), "unknown method 'a\\nb\\x01' (expected UC)");
  const InputError file("x\ty.toml", "name 'c\rd'");
  EXPECT_STREQ(file.what(), "x\\ty.toml: name 'c\\rd'");
  EXPECT_EQ(file.problem(), "name 'c\\rd'");
  const InputError line = InputError::at_line("p.toml", 3, "'e\nf'");
  EXPECT_STREQ(line.what(), "p.toml:3: 'e\\nf'");
  // Escaping twice changes nothing: an escape is printable.
  EXPECT_EQ(InputError(option.what()).what(), std::string(option.what()));
  EXPECT_EQ(one_line("caf\xc3\xa9 \x7f"), "caf\xc3\xa9 \\x7f");
}

}  // namespace
}  // namespace sh
