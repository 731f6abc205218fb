// Unit tests for the private ASE tokenizer (src/ase/lexer.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "asekit/core/text.h"
#include "lexer.h"

namespace {

using asekit::ase::detail::Lexer;
using asekit::ase::detail::Token;
using asekit::ase::detail::TokenKind;

std::vector<Token> all(std::string_view text) {
  Lexer lex(text);
  std::vector<Token> out;
  for (;;) {
    Token t = lex.next();
    if (t.kind == TokenKind::kEnd) break;
    out.push_back(t);
  }
  return out;
}

TEST(AseLexer, KeywordsBracesWordsStrings) {
  const auto t = all("*GEOMOBJECT {\n\t*NODE_NAME \"Box 01\"\n\t*TM_ROW0 1.0\t-2e-3 nan\n}");
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0].kind, TokenKind::kKeyword);
  EXPECT_EQ(t[0].text, "GEOMOBJECT");
  EXPECT_EQ(t[1].kind, TokenKind::kOpen);
  EXPECT_FALSE(t[1].newline_before);
  EXPECT_EQ(t[2].kind, TokenKind::kKeyword);
  EXPECT_TRUE(t[2].newline_before);
  EXPECT_EQ(t[3].kind, TokenKind::kString);
  EXPECT_EQ(t[3].text, "Box 01");
  EXPECT_EQ(t[4].text, "TM_ROW0");
  EXPECT_EQ(t[5].kind, TokenKind::kWord);
  EXPECT_EQ(t[5].text, "1.0");
  EXPECT_EQ(t[6].text, "-2e-3");
  EXPECT_EQ(t[7].text, "nan");
  EXPECT_EQ(t[8].kind, TokenKind::kClose);
  EXPECT_TRUE(t[8].newline_before);
}

TEST(AseLexer, LineAndColumnAreOneBased) {
  Lexer lex("*A 1\n  *B\t\"x\"\r\n   }");
  Token a = lex.next();
  EXPECT_EQ(lex.loc(a).line, 1u);
  EXPECT_EQ(lex.loc(a).column, 1u);
  lex.next();
  Token b = lex.next();
  EXPECT_EQ(lex.loc(b).line, 2u);
  EXPECT_EQ(lex.loc(b).column, 3u);
  Token s = lex.next();
  EXPECT_EQ(lex.loc(s).column, 6u);
  Token c = lex.next();
  EXPECT_EQ(c.kind, TokenKind::kClose);
  EXPECT_EQ(lex.loc(c).line, 3u);
  EXPECT_EQ(lex.loc(c).column, 4u);
}

TEST(AseLexer, CrLfAndLoneCrEndLines) {
  const auto t = all("*A\r\n*B\r*C");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].line, 1u);
  EXPECT_EQ(t[1].line, 2u);
  EXPECT_EQ(t[2].line, 3u);
  EXPECT_TRUE(t[2].newline_before);
}

TEST(AseLexer, FaceLineWordsWithColons) {
  const auto t = all("*MESH_FACE    0:    A:    0 B:\t1 C: 2 AB: *MESH_SMOOTHING 1,2,5 *MESH_MTLID 0");
  std::vector<std::string> texts;
  for (const auto& x : t) texts.emplace_back(x.text);
  EXPECT_EQ(texts, (std::vector<std::string>{"MESH_FACE", "0:", "A:", "0", "B:", "1", "C:", "2", "AB:",
                                             "MESH_SMOOTHING", "1,2,5", "MESH_MTLID", "0"}));
}

TEST(AseLexer, UnterminatedStringEndsAtLineEnd) {
  const auto t = all("*NODE_NAME \"abc\r\n*NEXT");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1].kind, TokenKind::kString);
  EXPECT_TRUE(t[1].unterminated);
  EXPECT_EQ(t[1].text, "abc");
  EXPECT_EQ(t[2].text, "NEXT");
  EXPECT_TRUE(t[2].newline_before);
}

TEST(AseLexer, StringsKeepRawBytesAndBraces) {
  const auto t = all("*BITMAP \"d:\\\xc7\xd1{}.jpg\"");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].text, "d:\\\xc7\xd1{}.jpg");
}

TEST(AseLexer, GluedBracesAndNoFinalNewline) {
  const auto t = all("*MESH{*X 1}");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].text, "MESH");
  EXPECT_EQ(t[1].kind, TokenKind::kOpen);
  EXPECT_EQ(t[3].text, "1");
  EXPECT_EQ(t[4].kind, TokenKind::kClose);
}

TEST(AseLexer, PeekDoesNotConsume) {
  Lexer lex("*A *B");
  EXPECT_EQ(lex.peek().text, "A");
  EXPECT_EQ(lex.peek().text, "A");
  EXPECT_EQ(lex.next().text, "A");
  EXPECT_EQ(lex.next().text, "B");
  EXPECT_EQ(lex.next().kind, TokenKind::kEnd);
  EXPECT_EQ(lex.next().kind, TokenKind::kEnd);
}

TEST(AseLexer, NulBytesAreBlanks) {
  const std::string s("*A\0\0 1", 6);
  const auto t = all(s);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].text, "1");
}

TEST(AseLexer, Utf16ColumnsAreCharacterColumns) {
  // "*N \"é\" *K" in UTF-16 LE: the 'é' takes two UTF-8 bytes but one column.
  std::string u16 = "\xFF\xFE";
  const char16_t chars[] = u"*N \"\u00e9\" *K";
  for (char16_t c : std::u16string_view(chars)) {
    u16.push_back(static_cast<char>(c & 0xFF));
    u16.push_back(static_cast<char>(c >> 8));
  }
  const asekit::DecodedText d = asekit::decode_text(u16);
  Lexer lex(d.text, &d);
  lex.next();
  lex.next();
  const Token k = lex.next();
  EXPECT_EQ(k.text, "K");
  EXPECT_EQ(lex.loc(k).column, 8u);
}

}  // namespace
