// The viewer's fonts: Dear ImGui's default font plus a CJK font merged in
// with exactly the glyphs the open file's names, paths and messages use
// (docs/viewer.md, docs/encodings.md).
#include "view_app.h"

#include <epoxy/gl.h>

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <cstdlib>
#include <filesystem>

namespace asekit::view {

namespace {

// Debian's fonts-noto-cjk and fonts-nanum; ASEKIT_CJK_FONT names another.
constexpr const char* kCjkFonts[] = {
    "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc",
    "/usr/share/fonts/truetype/nanum/NanumGothic.ttf",
};
constexpr float kFontSizePx = 13.f;  // ImGui's default font's size

std::string cjk_font_path() {
  if (const char* env = std::getenv("ASEKIT_CJK_FONT"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  for (const char* p : kCjkFonts) {
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  return {};
}

}  // namespace

void Viewer::update_fonts() {
  if (!fonts_dirty_) return;
  fonts_dirty_ = false;
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  ImFontGlyphRangesBuilder b;
  auto add = [&](const std::string& s) { b.AddText(s.c_str(), s.c_str() + s.size()); };
  add(printable(path_));
  add(status_);
  for (const Diagnostic& d : diags_.entries()) add(d.message);
  if (model_) {
    const Scene& s = *model_->scene;
    for (const Node& n : s.nodes) add(n.name);
    for (const Material& m : s.materials) {
      add(m.name);
      add(m.material_class);
      for (const TextureMap& t : m.maps) add(t.path + printable(t.resolved));
    }
    for (const Clip& c : s.animation.clips) add(c.name);
  }
  // Latin-1 is in the default font; only what lies beyond needs the CJK one.
  bool beyond = false;
  for (ImWchar c = 0x100; c != 0 && !beyond; ++c) beyond = b.GetBit(c);
  if (!beyond && glyph_ranges_.empty()) return;
  ImVector<ImWchar> ranges;
  b.AddRanges(atlas.GetGlyphRangesDefault());
  b.BuildRanges(&ranges);
  std::vector<ImWchar> wanted(ranges.begin(), ranges.end());
  if (wanted == glyph_ranges_) return;
  const std::string font = cjk_font_path();
  std::error_code ec;
  if (font.empty() || !std::filesystem::is_regular_file(font, ec)) {
    if (!font_warned_) {
      report(Severity::kWarning, {}, "view.font", "no CJK font (install fonts-nanum or fonts-noto-cjk): names beyond Latin-1 show as '?'");
      font_warned_ = true;
    }
    return;
  }
  glyph_ranges_ = std::move(wanted);
  atlas.Clear();
  atlas.AddFontDefault();
  ImFontConfig cfg;
  cfg.MergeMode = true;
  cfg.OversampleH = 1;  // thousands of glyphs: keep the atlas small
  if (atlas.AddFontFromFileTTF(font.c_str(), kFontSizePx, &cfg, glyph_ranges_.data()) == nullptr && !font_warned_) {
    report(Severity::kWarning, font, "view.font", "cannot read this CJK font: names beyond Latin-1 show as '?'");
    font_warned_ = true;
  }
  atlas.Build();
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  ImGui_ImplOpenGL3_CreateFontsTexture();
}

}  // namespace asekit::view
