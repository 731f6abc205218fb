// asekit/text/encoding.h — the strings of a model file, from its code page to UTF-8.
//
// ASE and X files written by 3ds Max and the DirectX exporters hold names and
// paths in the code page of the Windows that wrote them (CP949 in Korea, CP932
// in Japan, CP1252 in Western Europe, ...), and nothing in the file says which.
// This is the one place asekit decides that and converts (docs/encodings.md):
//
//   choose_encoding(): once per file, from ALL of its strings together:
//     1. a BOM / UTF-16 file (core/text.h already transcoded it) → UTF-8;
//     2. an override name (the CLI's --encoding) → that code page;
//     3. every string ASCII → "ASCII"; every string valid UTF-8 → "UTF-8";
//     4. otherwise libuchardet's guess over the strings joined by newlines,
//        mapped to one of kCandidates (Korean → CP949, Japanese → CP932,
//        Chinese → CP936, Cyrillic → CP1251, Western → CP1252), even when a
//        few strings do not convert in it (each is reported); when it names
//        none of them, the first of kCandidates that converts the most strings.
//     Short files are a weak sample: a single short Hangul or kanji name is
//     often guessed CP1252. The choice is reported (Scene::text) so that the
//     user can correct it with --encoding.
//   TextDecoder::decode(): one string through glibc iconv; bytes that do not
//     convert become U+FFFD (one per byte) and are counted, never dropped.
//
// Names are iconv's (glibc): "CP949", "CP932", "CP936", "CP1251", "CP1252",
// "UTF-8", and any other iconv knows for an override.
// Thread safety: a TextDecoder is not shareable between threads (it owns an
// iconv descriptor); everything else is reentrant.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/text.h"

namespace asekit::text {

// The code pages detection chooses from, in the order ties are broken.
inline constexpr std::array<const char*, 5> kCandidates = {"CP949", "CP932", "CP936", "CP1252", "CP1251"};

// How the encoding was decided (choose_encoding steps 1–4).
enum class EncodingSource : std::uint8_t { kBom, kOverride, kAscii, kUtf8, kDetected };
const char* to_string(EncodingSource s);  // "bom", "option", "ascii", "utf-8", "detected"

struct EncodingChoice {
  // iconv name; "ASCII", "UTF-8" and (kBom) "UTF-16LE" / "UTF-16BE" / "UTF-8"
  // mean the strings are UTF-8 already.
  std::string name = "ASCII";
  EncodingSource source = EncodingSource::kAscii;
  std::string detector_said;   // libuchardet's answer in step 4 ("UHC", ""), for the report
  // Not read from a BOM or given by the user: asekit inferred it.
  bool guessed() const { return source == EncodingSource::kUtf8 || source == EncodingSource::kDetected; }
  bool converts() const { return source != EncodingSource::kBom && name != "ASCII" && name != "UTF-8"; }
};

// True when iconv can convert from `name` to UTF-8 (for validating --encoding).
bool is_known_encoding(const std::string& name);

// `file_encoding` is what core/text.h found (a BOM); `strings` are the file's
// raw strings (names, paths) and `override_name` the user's choice (empty:
// none; it must be is_known_encoding(), else it is ignored like an empty one).
EncodingChoice choose_encoding(const std::vector<std::string_view>& strings, TextEncoding file_encoding,
                               const std::string& override_name);

struct Decoded {
  std::string utf8;           // always valid UTF-8
  std::size_t bad_bytes = 0;  // input bytes that did not convert (each became U+FFFD)
};

// Converts strings of one file with one EncodingChoice.
class TextDecoder {
 public:
  explicit TextDecoder(EncodingChoice choice = {});
  ~TextDecoder();
  TextDecoder(TextDecoder&&) noexcept;
  TextDecoder& operator=(TextDecoder&&) noexcept;

  const EncodingChoice& choice() const { return choice_; }
  // For "ASCII" / "UTF-8": the bytes when valid UTF-8, invalid sequences as U+FFFD.
  Decoded decode(std::string_view raw) const;

 private:
  struct Iconv;
  EncodingChoice choice_;
  std::unique_ptr<Iconv> iconv_;
};

}  // namespace asekit::text
