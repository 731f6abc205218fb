// asekit_text: code page choice and conversion; core/text.h UTF-8 helpers.
// Expected byte strings are what Python's codecs (and `iconv`) give for the
// same text, written out here by hand, never asekit's own output.
#include <gtest/gtest.h>

#include "asekit/core/diagnostics.h"
#include "asekit/core/text.h"
#include "asekit/text/encoding.h"

namespace {

using asekit::TextEncoding;
using asekit::text::choose_encoding;
using asekit::text::EncodingChoice;
using asekit::text::EncodingSource;
using asekit::text::TextDecoder;

// "받침대" in CP949 ('받침대'.encode('cp949')).
constexpr const char* kBatchimdaeCp949 = "\xB9\xDE\xC4\xA7\xB4\xEB";
// "C:\프로젝트\텍스처\램프.png" in CP949.
constexpr const char* kPathCp949 = "C:\\\xC7\xC1\xB7\xCE\xC1\xA7\xC6\xAE\\\xC5\xD8\xBD\xBA\xC3\xB3\\\xB7\xA5\xC7\xC1.png";
// "日本語" in Shift-JIS.
constexpr const char* kNihongoSjis = "\x93\xFA\x96\x7B\x8C\xEA";

EncodingChoice named(const char* name) {
  EncodingChoice c;
  c.name = name;
  c.source = EncodingSource::kOverride;
  return c;
}

TEST(TextDecoder, ConvertsCodePagesToUtf8) {
  EXPECT_EQ(TextDecoder(named("CP949")).decode(kBatchimdaeCp949).utf8, "받침대");
  EXPECT_EQ(TextDecoder(named("CP949")).decode(kPathCp949).utf8, "C:\\프로젝트\\텍스처\\램프.png");
  EXPECT_EQ(TextDecoder(named("CP932")).decode(kNihongoSjis).utf8, "日本語");
  EXPECT_EQ(TextDecoder(named("CP1252")).decode("Caf\xE9").utf8, "Café");
  EXPECT_EQ(TextDecoder(named("CP1251")).decode("\xD1\xF2\xEE\xEB").utf8, "Стол");
  EXPECT_EQ(TextDecoder(named("CP936")).decode("\xD7\xC0\xD7\xD3").utf8, "桌子");
}

TEST(TextDecoder, BadBytesBecomeReplacementCharactersAndAreCounted) {
  // C7 0F: a lead byte without its trail byte; FF: no CP949 byte at all.
  const asekit::text::Decoded d = TextDecoder(named("CP949")).decode("a\xC7\x0F" "b\xFF");
  EXPECT_EQ(d.utf8, "a\xEF\xBF\xBD\x0F" "b\xEF\xBF\xBD");
  EXPECT_EQ(d.bad_bytes, 2u);
  EXPECT_TRUE(asekit::is_valid_utf8(d.utf8));
  // A lead byte cut off by the end of the string.
  const asekit::text::Decoded cut = TextDecoder(named("CP949")).decode("x\xB9");
  EXPECT_EQ(cut.utf8, "x\xEF\xBF\xBD");
  EXPECT_EQ(cut.bad_bytes, 1u);
  // Without conversion (UTF-8 file), invalid sequences are marked the same way.
  const asekit::text::Decoded u = TextDecoder(named("UTF-8")).decode("\xE2\x82" "A");
  EXPECT_EQ(u.bad_bytes, 2u);
  EXPECT_EQ(u.utf8, "\xEF\xBF\xBD\xEF\xBF\xBD" "A");
}

TEST(ChooseEncoding, FollowsTheDocumentedOrder) {
  EXPECT_EQ(choose_encoding({"Box01", "Material"}, TextEncoding::kBytes, "").source, EncodingSource::kAscii);
  const EncodingChoice u8 = choose_encoding({"Box01", "받침대"}, TextEncoding::kBytes, "");
  EXPECT_EQ(u8.name, "UTF-8");
  EXPECT_TRUE(u8.guessed());
  const EncodingChoice bom = choose_encoding({kBatchimdaeCp949}, TextEncoding::kUtf16BE, "CP1252");
  EXPECT_EQ(bom.name, "UTF-16BE");
  EXPECT_FALSE(bom.guessed());
  EXPECT_FALSE(bom.converts());
  const EncodingChoice over = choose_encoding({kBatchimdaeCp949}, TextEncoding::kBytes, "CP1252");
  EXPECT_EQ(over.name, "CP1252");
  EXPECT_FALSE(over.guessed());
  // An unknown override is ignored, not trusted.
  EXPECT_EQ(choose_encoding({"Box01"}, TextEncoding::kBytes, "NO-SUCH-CODEPAGE").source, EncodingSource::kAscii);
}

TEST(ChooseEncoding, DetectsKoreanAndJapaneseFromAFilesStrings) {
  const EncodingChoice ko = choose_encoding(
      {kBatchimdaeCp949, kPathCp949, "\xB7\xA5\xC7\xC1\xC0\xE7\xC1\xFA" /* 램프재질 */}, TextEncoding::kBytes, "");
  EXPECT_EQ(ko.name, "CP949") << ko.detector_said;
  EXPECT_EQ(ko.source, EncodingSource::kDetected);
  EXPECT_TRUE(ko.guessed());
  const EncodingChoice ja = choose_encoding(
      {"\x83\x4A\x83\x5E\x83\x4A\x83\x69" "2" /* カタカナ2 */, kNihongoSjis, "\x91\xAB\x8F\xEA" /* 足場 */,
       "C:\\\x83\x65\x83\x4E\x83\x58\x83\x60\x83\x83\\\x96\xD8\x96\xDA.png" /* C:\テクスチャ\木目.png */},
      TextEncoding::kBytes, "");
  EXPECT_EQ(ja.name, "CP932") << ja.detector_said;
}

TEST(ChooseEncoding, WithoutAHintTheCandidateThatConvertsMostWins) {
  // 0x81 is undefined in CP1252 but a CP949 lead byte: only the multi-byte
  // code pages convert "\x81\x41"; CP949 is the first of them.
  const EncodingChoice c = choose_encoding({"\x81\x41"}, TextEncoding::kBytes, "");
  if (c.detector_said.empty()) {
    EXPECT_EQ(c.name, "CP949");
  }
  EXPECT_EQ(TextDecoder(c).decode("\x81\x41").bad_bytes, 0u);
}

TEST(KnownEncoding, AsksIconv) {
  EXPECT_TRUE(asekit::text::is_known_encoding("CP949"));
  EXPECT_TRUE(asekit::text::is_known_encoding("shift_jis"));
  EXPECT_FALSE(asekit::text::is_known_encoding("NO-SUCH-CODEPAGE"));
  EXPECT_FALSE(asekit::text::is_known_encoding(""));
}

TEST(Utf8, SequenceRulesAndHelpers) {
  EXPECT_TRUE(asekit::is_valid_utf8("받침대 カタカナ2 Café"));
  EXPECT_FALSE(asekit::is_valid_utf8("\xC0\x80"));          // overlong NUL
  EXPECT_FALSE(asekit::is_valid_utf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(asekit::is_valid_utf8("\xF4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(asekit::is_valid_utf8(kBatchimdaeCp949));
  EXPECT_EQ(asekit::fold_case("ÉTÉ.PNG"), "été.png");
  EXPECT_EQ(asekit::fold_case("СТОЛ"), "стол");
  EXPECT_EQ(asekit::fold_case("램프.PNG"), "램프.png");
  // urllib.parse.quote('램프 1.png') == '%EB%9E%A8%ED%94%84%201.png'
  EXPECT_EQ(asekit::percent_encode_uri("램프 1.png"), "%EB%9E%A8%ED%94%84%201.png");
  EXPECT_EQ(asekit::percent_encode_uri("a/b-c_d.~e"), "a/b-c_d.~e");
}

TEST(Printable, KeepsUtf8EscapesEverythingElse) {
  EXPECT_EQ(asekit::printable("받침대"), "받침대");
  // "받" in CP949 is no UTF-8; bytes that happen to form UTF-8 (C4 A7 = "ħ")
  // would be shown as that character: documents are decoded before printing.
  EXPECT_EQ(asekit::printable("a\xB9\xDE\n"), "a\\xB9\\xDE\\x0A");
  EXPECT_EQ(asekit::printable("\xC2\x85"), "\\xC2\\x85");  // C1 control NEL
}

}  // namespace
