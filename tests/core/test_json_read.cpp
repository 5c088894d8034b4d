// The shared JSON paths (core/json_read.h): members are written so that a
// user's key cannot read as part of a path, and find_json_path() locates
// every path json_member_path() writes.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "core/errors.h"
#include "core/json_read.h"

using surf2d::find_json_path;
using surf2d::json_member_path;

TEST(JsonPath, PlainKeysAreDottedOthersQuoted) {
  EXPECT_EQ(json_member_path("", "faces"), "faces");
  EXPECT_EQ(json_member_path("vertices[2]", "xy"), "vertices[2].xy");
  EXPECT_EQ(json_member_path("$", "curves"), "$.curves");
  EXPECT_EQ(json_member_path("edits", "_a9"), "edits._a9");
  EXPECT_EQ(json_member_path("edits", "s[nan]x"), "edits[\"s[nan]x\"]");
  EXPECT_EQ(json_member_path("edits", "9lives"), "edits[\"9lives\"]");
  EXPECT_EQ(json_member_path("", "a.b"), "[\"a.b\"]");
  EXPECT_EQ(json_member_path("$", "a b"), "$[\"a b\"]");
  EXPECT_EQ(json_member_path("x", ""), "x[\"\"]");
  EXPECT_EQ(json_member_path("x", "say \"hi\"\n"), "x[\"say \\\"hi\\\"\\n\"]");
}

TEST(JsonPath, FindsEveryPathTheMembersWrite) {
  const std::string_view text = R"({"a": {"x[0].y": 5, "b": [7, {"say \"hi\"": 9}]}, "c d": 3, "e": 4})";
  auto value_at = [&](const std::string& path) {
    const size_t at = find_json_path(text, path);
    return at == std::string_view::npos ? std::string("npos") : std::string(text.substr(at, 1));
  };
  EXPECT_EQ(value_at(json_member_path("a", "x[0].y")), "5");
  EXPECT_EQ(value_at("a.b[0]"), "7");
  EXPECT_EQ(value_at(json_member_path("a.b[1]", "say \"hi\"")), "9");
  EXPECT_EQ(value_at(json_member_path("", "c d")), "3");
  EXPECT_EQ(value_at(json_member_path("$", "c d")), "3");
  EXPECT_EQ(value_at("$.e"), "4");
  // The raw key is no path any more: it cannot be mistaken for a member chain.
  EXPECT_EQ(value_at("a.x[0].y"), "npos");
  EXPECT_EQ(value_at("c d"), "npos");
}

// The token nlohmann stopped at is echoed quoted as a whole, even when it
// holds the text that follows it in the message (mesh_file 10-minute fuzz
// run: a key "r'; expected nan,... ended the quoted part early, and the rest
// of the user's text read as the message's own).
TEST(JsonPath, EchoedTokenHoldingTheMessagesOwnWordsStaysQuoted) {
  auto error_of = [](const std::string& text) {
    try {
      (void)surf2d::parse_json_text(text, "f.json");
    } catch (const surf2d::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  std::string m = error_of("{\"r'; expected nan,1}\n");
  EXPECT_NE(m.find("read '\"r\\x27; expected nan,1}"), std::string::npos) << m;
  EXPECT_EQ(m.find("'; expected nan"), std::string::npos) << m;
  EXPECT_NE(m.find("'; expected a string"), std::string::npos) << m;
  // The same token where nlohmann names nothing expected (the message ends
  // with the token).
  m = error_of("[\"r'; expected nan,2{");
  EXPECT_NE(m.find("read '\"r\\x27; expected nan,2{'"), std::string::npos) << m;
  EXPECT_EQ(m.find("'; expected nan"), std::string::npos) << m;
  // And where it expects the end of the input after a complete value.
  m = error_of("\"r'; expected nan,3\"fP");
  EXPECT_NE(m.find("\\x27; expected nan,3"), std::string::npos) << m;
  EXPECT_EQ(m.find("'; expected nan"), std::string::npos) << m;
}
