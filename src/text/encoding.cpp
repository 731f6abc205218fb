// Code page detection and conversion (asekit/text/encoding.h).
#include "asekit/text/encoding.h"

#include <uchardet/uchardet.h>

#include <algorithm>
#include <cerrno>
#include <iconv.h>
#include <string_view>

namespace asekit::text {

namespace {

const iconv_t kNoIconv = reinterpret_cast<iconv_t>(-1);

// libuchardet's answer → the candidate code page of that script. Its ISO and
// Mac variants name the same scripts as the Windows code pages that 3ds Max
// and the DirectX exporters wrote; everything else gives no hint.
const char* candidate_for(std::string_view detected) {
  struct Family {
    std::string_view prefix;
    const char* candidate;
  };
  static constexpr Family kFamilies[] = {
      {"UHC", "CP949"},          {"EUC-KR", "CP949"},        {"ISO-2022-KR", "CP949"},
      {"SHIFT_JIS", "CP932"},    {"EUC-JP", "CP932"},        {"ISO-2022-JP", "CP932"},
      {"GB18030", "CP936"},      {"GB2312", "CP936"},        {"HZ-GB-2312", "CP936"},
      {"WINDOWS-1251", "CP1251"}, {"ISO-8859-5", "CP1251"},  {"KOI8-R", "CP1251"},
      {"IBM855", "CP1251"},      {"IBM866", "CP1251"},       {"MAC-CYRILLIC", "CP1251"},
      {"WINDOWS-125", "CP1252"}, {"ISO-8859-", "CP1252"},    {"MAC-CENTRALEUROPE", "CP1252"},
      {"IBM852", "CP1252"},
  };
  for (const Family& f : kFamilies) {
    if (detected.substr(0, f.prefix.size()) == f.prefix) return f.candidate;
  }
  return nullptr;
}

std::string detect(const std::vector<std::string_view>& strings) {
  uchardet_t u = uchardet_new();
  if (u == nullptr) return {};
  for (std::string_view s : strings) {
    if (is_ascii(s)) continue;  // ASCII says nothing about the code page
    uchardet_handle_data(u, s.data(), s.size());
    uchardet_handle_data(u, "\n", 1);
  }
  uchardet_data_end(u);
  std::string out = uchardet_get_charset(u);
  uchardet_delete(u);
  return out;
}

std::size_t failures(const TextDecoder& d, const std::vector<std::string_view>& strings) {
  std::size_t n = 0;
  for (std::string_view s : strings) {
    if (!is_ascii(s) && d.decode(s).bad_bytes != 0) ++n;
  }
  return n;
}

}  // namespace

const char* to_string(EncodingSource s) {
  switch (s) {
    case EncodingSource::kBom: return "bom";
    case EncodingSource::kOverride: return "option";
    case EncodingSource::kAscii: return "ascii";
    case EncodingSource::kUtf8: return "utf-8";
    case EncodingSource::kDetected: return "detected";
  }
  return "detected";
}

bool is_known_encoding(const std::string& name) {
  if (name.empty()) return false;
  const iconv_t cd = iconv_open("UTF-8", name.c_str());
  if (cd == kNoIconv) return false;
  iconv_close(cd);
  return true;
}

EncodingChoice choose_encoding(const std::vector<std::string_view>& strings, TextEncoding file_encoding,
                               const std::string& override_name) {
  EncodingChoice c;
  if (file_encoding != TextEncoding::kBytes) {
    c.name = file_encoding == TextEncoding::kUtf16LE   ? "UTF-16LE"
             : file_encoding == TextEncoding::kUtf16BE ? "UTF-16BE"
                                                       : "UTF-8";
    c.source = EncodingSource::kBom;
    return c;
  }
  if (is_known_encoding(override_name)) {
    c.name = override_name;
    c.source = EncodingSource::kOverride;
    return c;
  }
  if (std::all_of(strings.begin(), strings.end(), [](std::string_view s) { return is_ascii(s); })) return c;
  if (std::all_of(strings.begin(), strings.end(), [](std::string_view s) { return is_valid_utf8(s); })) {
    c.name = "UTF-8";
    c.source = EncodingSource::kUtf8;
    return c;
  }
  c.source = EncodingSource::kDetected;
  c.detector_said = detect(strings);
  // The detector sees byte statistics of the whole file, so its answer wins
  // even where a few strings do not convert (they are reported, one by one);
  // only without one is the candidate that converts the most strings taken.
  if (const char* hint = candidate_for(c.detector_said)) {
    c.name = hint;
    return c;
  }
  std::size_t best = static_cast<std::size_t>(-1);
  for (const char* name : kCandidates) {
    EncodingChoice trial = c;
    trial.name = name;
    const std::size_t f = failures(TextDecoder(trial), strings);
    if (f < best) {
      best = f;
      c.name = name;
    }
    if (best == 0) break;
  }
  return c;
}

struct TextDecoder::Iconv {
  iconv_t cd = kNoIconv;
  ~Iconv() {
    if (cd != kNoIconv) iconv_close(cd);
  }
};

TextDecoder::TextDecoder(EncodingChoice choice) : choice_(std::move(choice)) {
  if (!choice_.converts()) return;
  iconv_ = std::make_unique<Iconv>();
  iconv_->cd = iconv_open("UTF-8", choice_.name.c_str());
}

TextDecoder::~TextDecoder() = default;
TextDecoder::TextDecoder(TextDecoder&&) noexcept = default;
TextDecoder& TextDecoder::operator=(TextDecoder&&) noexcept = default;

Decoded TextDecoder::decode(std::string_view raw) const {
  Decoded out;
  if (is_ascii(raw)) {
    out.utf8.assign(raw);
    return out;
  }
  if (!iconv_ || iconv_->cd == kNoIconv) {
    // No conversion: keep well-formed UTF-8, mark the rest.
    for (std::size_t i = 0; i < raw.size();) {
      const std::size_t n = utf8_sequence_length(raw, i);
      if (n == 0) {
        append_utf8(out.utf8, 0xFFFD);
        ++out.bad_bytes;
        ++i;
      } else {
        out.utf8.append(raw.substr(i, n));
        i += n;
      }
    }
    return out;
  }
  iconv_t cd = iconv_->cd;
  iconv(cd, nullptr, nullptr, nullptr, nullptr);  // initial shift state
  // One source byte never takes more than 4 UTF-8 bytes (a U+FFFD takes 3).
  std::string buf(raw.size() * 4 + 4, '\0');
  char* in = const_cast<char*>(raw.data());  // iconv's signature; it does not write
  std::size_t in_left = raw.size();
  char* dst = buf.data();
  std::size_t dst_left = buf.size();
  while (in_left > 0) {
    if (iconv(cd, &in, &in_left, &dst, &dst_left) != static_cast<std::size_t>(-1)) break;
    if (errno == E2BIG) break;  // cannot happen with the size above; keep what converted
    // EILSEQ (a byte that is no character) or EINVAL (a sequence cut short):
    // U+FFFD for that one byte, then go on after it.
    std::string fffd;
    append_utf8(fffd, 0xFFFD);
    if (dst_left < fffd.size()) break;
    dst = std::copy(fffd.begin(), fffd.end(), dst);
    dst_left -= fffd.size();
    ++in;
    --in_left;
    ++out.bad_bytes;
    iconv(cd, nullptr, nullptr, nullptr, nullptr);
  }
  iconv(cd, nullptr, nullptr, &dst, &dst_left);  // flush a pending shift sequence
  buf.resize(buf.size() - dst_left);
  out.bad_bytes += in_left;
  out.utf8 = std::move(buf);
  return out;
}

}  // namespace asekit::text
