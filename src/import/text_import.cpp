// The document → Scene decoding step (text_import.h).
#include "text_import.h"

#include <unordered_set>

#include "asekit/core/text.h"

namespace asekit {

namespace {
// The bytes as written: every non-ASCII byte as \xNN (printable() would show
// bytes that happen to form UTF-8 as characters).
std::string raw_bytes(std::string_view s) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7F) {
      out.push_back(static_cast<char>(c));
    } else {
      out += "\\x";
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  return out;
}
}  // namespace

text::TextDecoder prepare_text(const std::vector<RawText>& strings, TextEncoding file_encoding,
                               const std::string& override_name, Scene& scene, Diagnostics& diags) {
  std::vector<std::string_view> views;
  views.reserve(strings.size());
  for (const RawText& r : strings) views.push_back(r.bytes);
  text::TextDecoder decoder(text::choose_encoding(views, file_encoding, override_name));
  const text::EncodingChoice& c = decoder.choice();
  scene.text.encoding = c.name;
  scene.text.decided_by = text::to_string(c.source);
  scene.text.guessed = c.guessed();
  scene.text.detector = c.detector_said;
  std::unordered_set<std::string_view> warned;
  for (const RawText& r : strings) {
    if (is_ascii(r.bytes) || warned.count(r.bytes)) continue;
    const text::Decoded d = decoder.decode(r.bytes);
    if (d.bad_bytes == 0) continue;
    warned.insert(r.bytes);
    ++scene.text.undecodable;
    std::string msg = std::string(r.what) + " \"" + raw_bytes(r.bytes) + "\" is not valid " + c.name + ": " +
                      std::to_string(d.bad_bytes) + " byte(s) kept as U+FFFD (\"" + d.utf8 + "\")";
    if (r.byte_offset >= 0) {
      diags.report_at_byte(Severity::kWarning, "scene.encoding", r.byte_offset, std::move(msg));
    } else {
      diags.warning("scene.encoding", r.loc, std::move(msg));
    }
  }
  return decoder;
}

void decode_scene_text(Scene& scene, const text::TextDecoder& decoder) {
  auto conv = [&](std::string& s) {
    if (!is_ascii(s)) s = decoder.decode(s).utf8;
  };
  for (Node& n : scene.nodes) conv(n.name);
  for (Material& m : scene.materials) {
    conv(m.name);
    conv(m.material_class);
    for (TextureMap& t : m.maps) conv(t.path);
  }
  for (Helper& h : scene.helpers) conv(h.helper_class);
  for (Clip& c : scene.animation.clips) conv(c.name);
}

}  // namespace asekit
