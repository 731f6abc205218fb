#include <gtest/gtest.h>

#include "asekit/core/text.h"

using namespace asekit;

namespace {
std::string utf16(std::u16string_view s, bool le) {
  std::string out = le ? std::string("\xFF\xFE", 2) : std::string("\xFE\xFF", 2);
  for (char16_t c : s) {
    const char lo = static_cast<char>(c & 0xFF), hi = static_cast<char>(c >> 8);
    if (le) { out.push_back(lo); out.push_back(hi); } else { out.push_back(hi); out.push_back(lo); }
  }
  return out;
}
}  // namespace

TEST(Text, PlainBytesAreAView) {
  std::string s = "*3DSMAX_ASCIIEXPORT 200\n";
  DecodedText d = decode_text(s);
  EXPECT_EQ(d.encoding, TextEncoding::kBytes);
  EXPECT_EQ(d.text.data(), s.data());
}

TEST(Text, Utf16BothEndiannessDecodeToSameText) {
  const std::u16string src = u"*NODE_NAME \"Box\"\r\n*X 1";
  DecodedText le = decode_text(utf16(src, true));
  DecodedText be = decode_text(utf16(src, false));
  EXPECT_EQ(le.encoding, TextEncoding::kUtf16LE);
  EXPECT_EQ(be.encoding, TextEncoding::kUtf16BE);
  EXPECT_EQ(le.text, "*NODE_NAME \"Box\"\r\n*X 1");
  EXPECT_EQ(be.text, le.text);
}

TEST(Text, ColumnsCountCharactersOfTheOriginal) {
  // "\"상자\" *X": the two Hangul syllables take 3 UTF-8 bytes each.
  const std::u16string src = u"\"\uC0C1\uC790\" *X";
  DecodedText d = decode_text(utf16(src, true));
  const std::size_t star = d.text.find('*');
  ASSERT_NE(star, std::string_view::npos);
  EXPECT_EQ(star, 9u);                       // bytes
  EXPECT_EQ(original_column(d, 0, star), 6u);  // characters, 1-based
}

TEST(Text, OddByteAndLoneSurrogateAreFlagged) {
  std::string s = utf16(u"A", true);
  s.push_back('\x00');
  EXPECT_TRUE(decode_text(s).odd_trailing_byte);
  std::u16string lone;
  lone.push_back(static_cast<char16_t>(0xD800));
  lone.push_back(u'B');
  DecodedText d = decode_text(utf16(lone, true));
  EXPECT_TRUE(d.invalid_surrogates);
  EXPECT_EQ(d.text, "\xEF\xBF\xBD" "B");
}

// The one ASCII case-insensitive comparison (format keywords, X template names,
// URI schemes, "none" texture paths): only 'A'..'Z' fold, whatever the locale.
TEST(Text, QuotedTokenIsFoundInTheText) {
  const std::string_view text = "{\"a\": 1, \"b\": 9E999}";
  EXPECT_EQ(quoted_token_offset("number overflow parsing '9E999'", text), 14u);  // counted by hand: after '{"a": 1, "b": '
  EXPECT_EQ(quoted_token_offset("no quotes here", text), std::string_view::npos);
  EXPECT_EQ(quoted_token_offset("empty '' token", text), std::string_view::npos);
  EXPECT_EQ(quoted_token_offset("only 'one quote", text), std::string_view::npos);
  EXPECT_EQ(quoted_token_offset("'7E7' is not there", text), std::string_view::npos);
}

TEST(Text, AsciiCaseFoldsLettersOnly) {
  static_assert(iequals_ascii("Template", "tEMPLATE"));
  static_assert(!iequals_ascii("template", "templates"));
  EXPECT_TRUE(iequals_ascii("", ""));
  EXPECT_TRUE(iequals_ascii("MeshNormals", "meshnormals"));
  EXPECT_FALSE(iequals_ascii("a[b", "a{b"));      // '[' + 32 would be '{': not letters
  EXPECT_FALSE(iequals_ascii("\xC9", "\xE9"));     // Latin-1 É / é are not ASCII
  EXPECT_FALSE(iequals_ascii("\xC3\x89", "\xC3\xA9"));  // neither are UTF-8 É / é
  EXPECT_EQ(to_lower_ascii("DATA:Image/PNG;\xC3\x89"), "data:image/png;\xC3\x89");
  for (int c = 0; c < 256; ++c) {
    const char ch = static_cast<char>(c);
    const char want = (c >= 'A' && c <= 'Z') ? static_cast<char>(c + ('a' - 'A')) : ch;
    EXPECT_EQ(to_lower_ascii(ch), want) << c;
  }
  EXPECT_TRUE(istarts_with_ascii("DATA:application/octet-stream", "data:"));
  EXPECT_FALSE(istarts_with_ascii("dat", "data:"));
  EXPECT_TRUE(istarts_with_ascii("anything", ""));
}
