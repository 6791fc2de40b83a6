// The check before toml++ (toml_text.hpp): non-ASCII bytes are fine inside strings and comments
// and refused, with their line, anywhere else.
#include "steadyhand/base/toml_text.hpp"

#include "steadyhand/base/errors.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(TomlText, NonAsciiInsideStringsAndCommentsIsFine) {
  EXPECT_EQ(toml_non_ascii_line("# caf\xe2\x82\xac\nname = \"caf\xe2\x82\xac\"\ncite = 'M\xe2\x80\x93ller'\n"), 0u);
  EXPECT_EQ(toml_non_ascii_line("a = \"\"\"one\n\xe2\x82\xac \\\"\"\" still\n\"\"\"\nb = '''x\n\xe2\x82\xac'''\n"), 0u);
  EXPECT_EQ(toml_non_ascii_line("a = \"esc \\\" \xe2\x82\xac\"  # \xe2\x80\x94\n"), 0u);
  EXPECT_EQ(toml_non_ascii_line("\"k\xe2\x82\xacy\" = 1\n"), 0u);  // a quoted key is a string
}

TEST(TomlText, ACharacterTomlCannotReadSafelyIsRefusedEvenInAString) {
  // fuzz_params_toml's second finding: toml++'s error path tested U+00E1 inside a string.
  EXPECT_EQ(toml_non_ascii_line("a = 1\nb = \"caf\xc3\xa1\"\n"), 2u);
  EXPECT_EQ(toml_non_ascii_line("# M\xc3\xbcller\n"), 1u);
  EXPECT_EQ(toml_non_ascii_line("a = 'x\xe3\x80\x80'\n"), 0u);  // U+3000, which it knows
}

TEST(TomlText, AnEscapedCharacterTomlCannotReadSafelyIsRefusedToo) {
  // fuzz_params_toml's third finding: a backslash before U+FEFE in a multi-line string (toml++
  // tests whether the escaped character is whitespace); the check skipped the escaped byte.
  EXPECT_EQ(toml_non_ascii_line("a = 1\nb = \"\"\"x\\\xef\xbb\xbe\"\"\"\n"), 2u);
  EXPECT_EQ(toml_non_ascii_line("b = \"x\\\xef\xbb\xbe\"\n"), 1u);
  EXPECT_EQ(toml_non_ascii_line("b = \"x\\\xc3\xa1\"\n"), 1u);
  EXPECT_EQ(toml_non_ascii_line("b = \"x\\\xe2\x82\xac\"\n"), 0u);  // the euro sign is readable
}

TEST(TomlText, NonAsciiBetweenTokensIsFoundWithItsLine) {
  EXPECT_EQ(toml_non_ascii_line("a = 1\nb =\xc2\xa1 2\n"), 2u);
  EXPECT_EQ(toml_non_ascii_line("a = \"x\"\xe2\x82\xac\n"), 1u);  // after the string closed
  EXPECT_EQ(toml_non_ascii_line("a = '''\n\n'''\n\xef\xba\xbf = 1\n"), 4u);
  EXPECT_EQ(toml_non_ascii_line("a = \"open\n\xe2\x82\xac\n"), 2u);  // a line end ends a one-line string
}

TEST(TomlText, TheFuzzersInputIsAnInputErrorNamingTheLine) {
  // What fuzz_params_toml found: U+FEBF where a key may start sent toml++ 3.3.0 into
  // __builtin_unreachable.
  const std::string found = "fma_t0 \xef\xba\xbf.0= 0\x01";
  try {
    check_toml_text(found, "p.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p.toml:1: a non-ASCII character outside a string or a comment");
  }
}

TEST(TomlText, AnErrorDescriptionBecomesOneLine) {
  // toml++ quotes what it saw as it is, e.g. "expected 'true', saw 't<line end>'".
  EXPECT_EQ(toml_error_text("saw 't\n'"), "saw 't\\n'");
  EXPECT_EQ(toml_error_text(std::string("a\0b\tc\x7f", 6)), "a\\x00b\\tc\\x7f");
  EXPECT_EQ(toml_error_text("caf\xe2\x82\xac"), "caf\xe2\x82\xac");
}

}  // namespace
}  // namespace sh
