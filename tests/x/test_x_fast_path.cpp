// The text fast path for numeric arrays (Lexer::fast_reals / fast_dwords) must
// give what the token path gives: values bit-identical to std::from_chars (then
// narrowed to float), every separator and comment form read past, and the
// token path's diagnostics, at the same line:column, wherever it falls back.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "asekit/x/parser.h"
#include "x_test_util.h"

namespace asekit::test {
namespace {

std::string txt(const std::string& body) { return "xof 0303txt 0032\n" + body; }

// What the token path makes of one number: from_chars to double (a leading
// '+' skipped), saturated to ±inf beyond float range, narrowed.
float reference(const std::string& s) {
  const char* b = s.data() + (s[0] == '+' ? 1 : 0);
  double v = 0.0;
  const auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  EXPECT_TRUE(ec == std::errc() || ec == std::errc::result_out_of_range) << s;
  EXPECT_EQ(p, s.data() + s.size()) << s;
  if (ec == std::errc::result_out_of_range) v = s[0] == '-' ? -HUGE_VAL : HUGE_VAL;
  if (std::abs(v) > std::numeric_limits<float>::max() && std::isfinite(v))
    return v < 0 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

// A decimal with `int_digits` digits before the '.' and `decimals` after (none: no '.').
std::string random_decimal(std::mt19937& rng, int int_digits, int decimals) {
  std::string s;
  const unsigned sign = rng() % 4;
  if (sign == 0) s += '-';
  if (sign == 1 && int_digits > 0) s += '+';
  for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + rng() % 10);
  if (decimals > 0) {
    s += '.';
    for (int i = 0; i < decimals; ++i) s += static_cast<char>('0' + rng() % 10);
  }
  return s;
}

const char* const kGaps[] = {";", ",", ";,\n    ", " ; ", "\t,", "\r\n;", ";// comment, 1.5;\n", "# 2;3\n,",
                             ";;", ",  ", "\f;\v", ";\n\n\n  "};

TEST(XFastPath, VerticesAgreeWithFromCharsBitForBit) {
  std::mt19937 rng(20240611);
  constexpr int kVertices = 100000;
  std::vector<std::string> numbers;
  numbers.reserve(3 * kVertices);
  for (int i = 0; i < 3 * kVertices; ++i) {
    // Mostly exporter-like (1-4 digits, 6 decimals), then every length the
    // fast path takes and some it refuses (20+ digits, 23+ decimals).
    const unsigned shape = rng() % 4;
    const int int_digits = shape < 2 ? 1 + static_cast<int>(rng() % 4) : 1 + static_cast<int>(rng() % 21);
    const int decimals = shape < 2 ? 6 : static_cast<int>(rng() % 25);
    numbers.push_back(random_decimal(rng, int_digits, decimals));
  }
  numbers[7] = "9007199254740993";  // 2^53 + 1: from_chars decides
  numbers[8] = "9007199254740992";  // 2^53: exact
  numbers[9] = "1e5";
  numbers[10] = "-0.0";
  numbers[11] = "0.0000000000000000000001";  // 22 decimals
  numbers[12] = "1.5E-3";
  std::string body = "Mesh {\n" + std::to_string(kVertices) + ";\n";
  for (std::size_t i = 0; i < numbers.size(); ++i) body += numbers[i] + kGaps[rng() % std::size(kGaps)];
  body += ";\n0;;\n}\n";
  const auto p = parse_x(txt(body));
  EXPECT_EQ(p.diags.entries().size(), 0u) << diag_text(p.diags);
  ASSERT_EQ(p.doc.meshes.size(), 1u);
  const auto& v = p.doc.meshes[0].vertices;
  ASSERT_EQ(v.size(), static_cast<std::size_t>(kVertices));
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const float got = v[i / 3][static_cast<int>(i % 3)];
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got), std::bit_cast<std::uint32_t>(reference(numbers[i])))
        << "number " << i << ": " << numbers[i];
  }
}

TEST(XFastPath, DwordsAndFacesAcrossEveryForm) {
  // "+5", "5.0" and "4294967295" are DWORDs to the token path; the fast path
  // takes the first and last and leaves "5.0" to it.
  const auto p = parse_x(txt("Mesh {\n3; 0;0;0;, 1;1;1;, 2;2;2;;\n2;\n3;0,1,2;,\n+3; 2.0, 1 # c\n,0;;\n"
                             "MeshMaterialList { 1; 2; 4294967295, 0;; }\n}\n"));
  EXPECT_EQ(p.diags.entries().size(), 0u) << diag_text(p.diags);
  ASSERT_EQ(p.doc.meshes.size(), 1u);
  const auto& m = p.doc.meshes[0];
  EXPECT_EQ(m.faces.face_sizes, (std::vector<std::uint32_t>{3, 3}));
  EXPECT_EQ(m.faces.face_indices, (std::vector<std::uint32_t>{0, 1, 2, 2, 1, 0}));
  EXPECT_EQ(m.material_list.face_materials, (std::vector<std::uint32_t>{4294967295u, 0}));
}

std::string first_diag(const Parsed& p) {
  return p.diags.entries().empty() ? std::string() : format(p.diags.entries()[0]);
}

TEST(XFastPath, FallbacksReportWhereTheTokenPathDoes) {
  // A bad DWORD: the token path reports at the first token pending before
  // it, the separator right after the previous number, not at the number.
  auto a = parse_x(txt("Mesh {\n2;\n0;0;0;,\n1;1;1;;\n  -3;\n}\n"), "a.x");
  EXPECT_EQ(first_diag(a), "a.x:5:6: error: expected a non-negative integer, found -3");
  // 4294967296 does not fit a DWORD.
  auto b = parse_x(txt("Mesh {\n1;\n0;0;0;;\n1;\n3;0,1,4294967296;;\n}\n"), "b.x");
  EXPECT_EQ(first_diag(b), "b.x:6:6: error: expected a non-negative integer, found 4294967296");
  // A short vertex list ends at the '}' (after a comment line).
  auto c = parse_x(txt("Mesh {\n3;\n0;0;0;,\n// one vertex only\n  1;1;1;;\n }\n"), "c.x");
  EXPECT_EQ(first_diag(c), "c.x:7:2: error: Mesh declares 3 vertices, 2 read (object at 2:1)");
  // A malformed number in the middle of a list is the lexer's error.
  auto d = parse_x(txt("Mesh {\n2;\n0;0.5.1;0;,\n1;1;1;;\n}\n"), "d.x");
  EXPECT_EQ(first_diag(d), "d.x:4:3: error: malformed number '0.5.1'");
  // A name glued to digits is a name, not a number.
  auto e = parse_x(txt("Mesh {\n1;\n0;1_x;0;;\n}\n"), "e.x");
  EXPECT_EQ(first_diag(e), "e.x:4:3: error: Mesh declares 1 vertices, 0 read (object at 2:1)");
}

TEST(XFastPath, AnimationKeyDiagnosticsKeepTheirPlace) {
  // The key's location is where the token path peeked before reading it: the
  // separator after the previous number.
  const std::string body =
      "Frame F {}\nAnimationSet { Animation { {F}\nAnimationKey { 0; 2;\n"
      "  0; 3; 1,2,3;;,\n  10; 4; 1,0,0,0;;;\n} } }\n";
  auto p = parse_x(txt(body), "k.x");
  EXPECT_EQ(first_diag(p),
            "k.x:4:20: error: key 0 of type 0 has 3 values, 4 expected; such keys are dropped");
  ASSERT_EQ(p.doc.animation_sets.size(), 1u);
  const auto& k = p.doc.animation_sets[0].animations[0].keys[0];
  EXPECT_EQ(k.ticks, (std::vector<std::uint32_t>{10}));
  EXPECT_EQ(k.values, (std::vector<float>{1.f, 0.f, 0.f, 0.f}));
  auto q = parse_x(txt("Frame F {}\nAnimationSet { Animation { {F}\nAnimationKey { 2; 1;\n 5; 99999999; 1;;;\n} } }\n"),
                   "q.x");
  EXPECT_EQ(first_diag(q), "q.x:4:20: error: key 0 claims 99999999 values, more than the file holds");
}

TEST(XFastPath, EndsOfInputAreNotOverrun) {
  // Every prefix of a small mesh: the eight-byte loads must stay inside the
  // buffer (the sanitizer build checks) and nothing may crash.
  const std::string full = txt("Mesh {\n3;\n 12345678.123456;-0.000001;7;,\n1;1;1;,\n2;2;2;;\n1;\n3;0,1,2;;\n}\n");
  for (std::size_t n = 16; n <= full.size(); ++n) {
    const std::string cut(full.data(), n);  // an exact-size heap copy
    const auto p = parse_x(cut);
    if (n == full.size()) {
      EXPECT_EQ(p.diags.entries().size(), 0u) << diag_text(p.diags);
    }
  }
}

}  // namespace
}  // namespace asekit::test
