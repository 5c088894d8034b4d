// printable() and quoted_text(): what messages echo of the user's text.
#include <gtest/gtest.h>

#include <string>

#include "core/errors.h"

namespace surf2d {
namespace {

/// The message without its single-quoted parts, read as a user reads them.
std::string outside_quotes(const std::string& m) {
  std::string out;
  bool open = false;
  for (char c : m) {
    if (c == '\'') open = !open;
    else if (!open) out += c;
  }
  return out;
}

TEST(Errors, PrintableWritesControlCharactersAsHexAndKeepsTheRest) {
  EXPECT_EQ(printable("a\x1b[2Jb"), "a\\x1b[2Jb");
  EXPECT_EQ(printable(std::string("nul\0!", 5)), "nul\\x00!");
  EXPECT_EQ(printable("del\x7f"), "del\\x7f");
  EXPECT_EQ(printable("line\nand\ttab \xc3\xa9"), "line\nand\ttab \xc3\xa9");  // newline, tab and UTF-8 stay
}

TEST(Errors, QuotedTextEndsWhereItSeemsTo) {
  EXPECT_EQ(quoted_text("abc"), "'abc'");
  EXPECT_EQ(quoted_text("a'b"), "'a\\x27b'");
  EXPECT_EQ(quoted_text("a\\b"), "'a\\x5cb'");
  EXPECT_EQ(quoted_text("\x01"), "'\\x01'");
  // Whatever the text, the message outside the quotes is only what we wrote.
  for (const std::string text : {"x' nan '", "'", "''nan", "\\'", "it's = nan, isn't it"}) {
    const std::string m = "value " + quoted_text(text) + " is bad";
    EXPECT_EQ(outside_quotes(m), "value  is bad") << m;
  }
}

TEST(Errors, QuotedTextIsShortenedWithAnEllipsis) {
  const std::string long_text(100, 'x');
  EXPECT_EQ(quoted_text(long_text), "'" + std::string(40, 'x') + "...'");
  EXPECT_EQ(quoted_text(long_text, 5), "'xxxxx...'");
  EXPECT_EQ(quoted_text(std::string(40, 'y')), "'" + std::string(40, 'y') + "'");
}

TEST(Errors, ParseErrorNamesFileAndLineAndEscapes) {
  const ParseError e("in.obj", 7, "bad \x1b token");
  EXPECT_STREQ(e.what(), "in.obj:7: bad \\x1b token");
  EXPECT_EQ(e.file(), "in.obj");
  EXPECT_EQ(e.line(), 7);
  EXPECT_STREQ(ParseError("in.obj", 0, "empty").what(), "in.obj: empty");
}

}  // namespace
}  // namespace surf2d
