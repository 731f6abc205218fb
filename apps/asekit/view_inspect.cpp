// The viewer's inspection tools (docs/viewer.md): framing into the part of
// the window no panel covers, bone picking, frame selected, camera presets,
// turntable, the up axis, background colour, the node filter, the curves
// panel and the loop-match list. The math lives in the library
// (asekit/render/camera.h, asekit/render/picking.h, asekit/anim/loop_match.h);
// this file only calls it and draws.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/quaternion.hpp>

#include "asekit/anim/loop_match.h"
#include "asekit/anim/pose.h"
#include "asekit/core/text.h"
#include "asekit/render/picking.h"
#include "cli_common.h"
#include "view_app.h"
#include "view_character.h"

namespace asekit::view {

namespace {

constexpr float kCurvesHeight = 230.f;
constexpr float kLoopPanelWidth = 320.f;
constexpr int kCurveSamples = 121;
constexpr float kTurntableRadPerS = 0.6f;
const ImVec4 kWorstColour(0.3f, 1.f, 0.35f, 1.f);  // the loop-match list's worst row and its marker

// The height the stats overlay takes below the menu bar (one line of text).
float stats_bottom() {
  const ImGuiStyle& st = ImGui::GetStyle();
  return ImGui::GetFrameHeight() + 10.f + ImGui::GetTextLineHeight() + 2.f * st.WindowPadding.y + 4.f;
}

// One curve plot: `values[c][i]` over `times`, keys as ticks, the current time.
struct Plot {
  const char* title;
  std::vector<std::vector<float>> channels;
  std::vector<const char*> names;
  std::vector<float> keys;  // key times (s)
};

void draw_plot(const Plot& p, const std::vector<double>& times, double now_s, ImVec2 size) {
  static const ImU32 kColours[] = {IM_COL32(240, 90, 80, 255), IM_COL32(110, 220, 100, 255),
                                   IM_COL32(100, 150, 255, 255), IM_COL32(230, 230, 230, 255)};
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::Dummy(size);  // the plot's whole area, so plots side by side line up
  // Title and channel names on one line above the plot, clipped to its width.
  dl->PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
  float x = o.x;
  dl->AddText(ImVec2(x, o.y), IM_COL32(220, 220, 225, 255), p.title);
  x += ImGui::CalcTextSize(p.title).x + 8.f;
  for (std::size_t c = 0; c < p.names.size(); ++c) {
    dl->AddText(ImVec2(x, o.y), kColours[c % 4], p.names[c]);
    x += ImGui::CalcTextSize(p.names[c]).x + 6.f;
  }
  dl->PopClipRect();
  const ImVec2 a(o.x, o.y + ImGui::GetTextLineHeightWithSpacing()), b(o.x + size.x, o.y + size.y);
  dl->AddRectFilled(a, b, IM_COL32(25, 27, 31, 255));
  dl->AddRect(a, b, IM_COL32(90, 90, 100, 255));
  float lo = 1e30f, hi = -1e30f;
  for (const auto& ch : p.channels) {
    for (float v : ch) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!(hi >= lo)) lo = 0.f, hi = 1.f;
  // Rounding noise on a constant channel must not fill the plot.
  const float min_span = std::max(1e-3f, 0.02f * std::max(std::abs(lo), std::abs(hi)));
  if (hi - lo < min_span) {
    const float mid = 0.5f * (lo + hi);
    lo = mid - 0.5f * min_span, hi = mid + 0.5f * min_span;
  }
  const double t0 = times.empty() ? 0.0 : times.front(), t1 = times.empty() ? 1.0 : times.back();
  const double span = t1 > t0 ? t1 - t0 : 1.0;
  auto px = [&](double t) { return a.x + 4.f + static_cast<float>((t - t0) / span) * (b.x - a.x - 8.f); };
  auto py = [&](float v) { return b.y - 6.f - (v - lo) / (hi - lo) * (b.y - a.y - 12.f); };
  for (std::size_t c = 0; c < p.channels.size(); ++c) {
    std::vector<ImVec2> pts;
    for (std::size_t i = 0; i < p.channels[c].size() && i < times.size(); ++i) pts.emplace_back(px(times[i]), py(p.channels[c][i]));
    if (pts.size() > 1) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), kColours[c % 4], 0, 1.5f);
  }
  for (float k : p.keys) {
    if (k < t0 - 1e-6 || k > t1 + 1e-6) continue;
    dl->AddLine(ImVec2(px(k), b.y - 5.f), ImVec2(px(k), b.y), IM_COL32(255, 210, 60, 255), 2.f);
  }
  dl->AddLine(ImVec2(px(now_s), a.y), ImVec2(px(now_s), b.y), IM_COL32(255, 255, 255, 200), 1.f);
  dl->AddText(ImVec2(a.x + 3.f, a.y + 1.f), IM_COL32(160, 160, 170, 255), fmt::format("{:.4g}", hi).c_str());
  dl->AddText(ImVec2(a.x + 3.f, b.y - ImGui::GetTextLineHeight() - 6.f), IM_COL32(160, 160, 170, 255),
              fmt::format("{:.4g}", lo).c_str());
}

// The position, rotation and scale plots of a node's local transforms.
std::array<Plot, 3> curve_plots(const std::vector<Mat4>& locals, bool quaternion) {
  Plot pos{"position", {{}, {}, {}}, {"x", "y", "z"}, {}};
  Plot rot{quaternion ? "rotation (quaternion)" : "rotation (Euler XYZ, deg)", {}, {}, {}};
  rot.channels.resize(quaternion ? 4 : 3);
  rot.names = quaternion ? std::vector<const char*>{"x", "y", "z", "w"} : std::vector<const char*>{"x", "y", "z"};
  Plot scl{"scale", {{}, {}, {}}, {"x", "y", "z"}, {}};
  glm::quat prev(1.f, 0.f, 0.f, 0.f);
  for (const Mat4& m : locals) {
    const TransformParts parts = decompose(m);
    // decompose() keeps asekit's rotation convention; glm's quaternion of the matrix is its conjugate.
    glm::quat q = glm::conjugate(parts.rotation);
    if (glm::dot(q, prev) < 0.f) q = -q;  // one hemisphere: no sign flips in the plot
    prev = q;
    for (int c = 0; c < 3; ++c) pos.channels[c].push_back(m[3][c]);
    for (int c = 0; c < 3; ++c) scl.channels[c].push_back(parts.scale[c]);
    if (quaternion) {
      rot.channels[0].push_back(q.x), rot.channels[1].push_back(q.y), rot.channels[2].push_back(q.z);
      rot.channels[3].push_back(q.w);
    } else {
      const Vec3 e = glm::degrees(glm::eulerAngles(q));
      for (int c = 0; c < 3; ++c) rot.channels[c].push_back(e[c]);
    }
  }
  return {std::move(pos), std::move(rot), std::move(scl)};
}

}  // namespace

render::ScreenRect Viewer::free_viewport() const {
  int ww = 1, wh = 1;
  if (ctx_) glfwGetWindowSize(ctx_->window(), &ww, &wh);
  const float w = static_cast<float>(std::max(1, ww)), h = static_cast<float>(std::max(1, wh));
  render::ScreenRect r{0.f, 0.f, w, h};
  if (ImGui::GetCurrentContext()) r.y0 = stats_bottom();
  if (show_panels_) {
    r.x0 = std::min(scene_panel_width_, w * 0.6f);
    r.y1 = h - kTimelineHeight - (show_curves_ ? curves_height_ : 0.f);
  }
  if (show_loop_match_) r.x1 = std::max(r.x0 + 1.f, w - kLoopPanelWidth);
  if (show_panels_ && character_) r.x1 = std::max(r.x0 + 1.f, std::min(r.x1, w - kCharacterPanelWidth));
  r.y1 = std::max(r.y0 + 1.f, r.y1);
  return r;
}

void Viewer::request_frame(std::int32_t node) {
  frame_pending_ = true;
  frame_node_ = node;
}

void Viewer::apply_frame_request() {
  if (!frame_pending_) return;
  frame_pending_ = false;
  Bounds b;
  if (model_) b = crowd_ ? crowd_->box : model_->bounds;
  if (model_ && frame_node_ != kNone) {
    Bounds nb = render::node_bounds(*model_->scene, model_->instance->worlds(), frame_node_);
    if (!nb.empty()) {
      // A joint alone is a point: frame at least a twentieth of the model.
      const float min_half = b.empty() ? 0.05f : glm::length(b.max - b.min) * 0.025f;
      const Vec3 c = (nb.min + nb.max) * 0.5f;
      nb.add(c - Vec3(min_half));
      nb.add(c + Vec3(min_half));
      b = nb;
    }
  }
  int ww = 1, wh = 1;
  glfwGetWindowSize(ctx_->window(), &ww, &wh);
  orbit_.frame_in(b, static_cast<float>(std::max(1, ww)), static_cast<float>(std::max(1, wh)), free_viewport());
  if (camera_mode_ != CameraMode::kOrbit) camera_mode_ = CameraMode::kOrbit;
}

void Viewer::pick_at(double x, double y) {
  if (!model_) return;
  int ww = 1, wh = 1;
  glfwGetWindowSize(ctx_->window(), &ww, &wh);
  const float w = static_cast<float>(std::max(1, ww)), h = static_cast<float>(std::max(1, wh));
  const render::ViewCamera cam = current_camera(w / h);
  const render::Pick p = render::pick_node(*model_->scene, model_->instance->worlds(), cam, w, h,
                                           static_cast<float>(x), static_cast<float>(y), overlays_.skeleton);
  if (p.node == kNone) return;
  overlays_.selected = p.node;
  scroll_to_selected_ = true;
  const char* how = p.source == render::PickSource::kMesh ? "mesh" : p.source == render::PickSource::kJoint ? "joint" : "bone";
  status(fmt::format("picked {} ({})", printable(model_->scene->nodes[static_cast<std::size_t>(p.node)].name), how));
}

void Viewer::camera_preset(int preset) {
  static const char* kNames[] = {"front", "side", "top", "reset"};
  if (preset < 0 || preset > 3) return;
  // Front looks along −Z (the renderer's front view), side along −X, top down.
  // Reset: the angles a new OrbitCamera starts with.
  const render::OrbitCamera start;
  const float yaw[] = {0.f, 1.5707963f, 0.f, start.yaw};
  const float pitch[] = {0.f, 0.f, 1.55f, start.pitch};
  orbit_.yaw = yaw[preset];
  orbit_.pitch = pitch[preset];
  turntable_ = false;
  request_frame();
  status(std::string("camera: ") + kNames[preset]);
}

void Viewer::toggle_up_axis() {
  // The file's own up, or the other axis (ASE is stored Z-up, X and glTF Y-up).
  const bool ase = model_ && model_->scene->format == SourceFormat::kAse;
  opt_.up = opt_.up.empty() ? (ase ? "y" : "z") : std::string();
  if (!path_.empty()) open(path_);
  request_frame();
  status(opt_.up.empty() ? std::string("up axis: the file's own") : "up axis: the file's " + opt_.up);
}

void Viewer::turntable(double dt_s) {
  if (turntable_ && camera_mode_ == CameraMode::kOrbit) orbit_.orbit(static_cast<float>(dt_s) * kTurntableRadPerS, 0.f);
}

bool Viewer::inspect_key(const KeyEvent& e) {
  const bool shift = (e.mods & GLFW_MOD_SHIFT) != 0;
  const bool ctrl = (e.mods & GLFW_MOD_CONTROL) != 0;
  if (ctrl) {
    switch (e.key) {
      case GLFW_KEY_1: camera_preset(0); return true;
      case GLFW_KEY_3: camera_preset(1); return true;
      case GLFW_KEY_7: camera_preset(2); return true;
      case GLFW_KEY_0: camera_preset(3); return true;
      default: return false;
    }
  }
  switch (e.key) {
    case GLFW_KEY_PERIOD: request_frame(overlays_.selected); return true;
    case GLFW_KEY_F:
      if (!shift) return false;
      request_frame(overlays_.selected);
      return true;
    case GLFW_KEY_T:
      turntable_ = !turntable_;
      if (turntable_ && camera_mode_ != CameraMode::kOrbit) camera_mode_ = CameraMode::kOrbit;
      return true;
    case GLFW_KEY_U: toggle_up_axis(); return true;
    case GLFW_KEY_Y:
      show_curves_ = !show_curves_;
      return true;
    case GLFW_KEY_J:
      show_loop_match_ = !show_loop_match_;
      return true;
    default: return false;
  }
}

void Viewer::ui_view_menu_items() {
  ImGui::MenuItem("Curves of the selected node", "Y", &show_curves_);
  ImGui::MenuItem("Loop match", "J", &show_loop_match_);
}

void Viewer::ui_camera_menu_items() {
  if (ImGui::MenuItem("Frame selected", "Shift+F / .", false, overlays_.selected != kNone)) request_frame(overlays_.selected);
  if (ImGui::MenuItem("Front", "Ctrl+1")) camera_preset(0);
  if (ImGui::MenuItem("Side", "Ctrl+3")) camera_preset(1);
  if (ImGui::MenuItem("Top", "Ctrl+7")) camera_preset(2);
  if (ImGui::MenuItem("Reset view", "Ctrl+0")) camera_preset(3);
  ImGui::MenuItem("Turntable", "T", &turntable_);
  const bool ase = model_ && model_->scene->format == SourceFormat::kAse;
  const std::string other = ase ? "Y" : "Z";
  if (ImGui::MenuItem(("File stored " + other + "-up").c_str(), "U", !opt_.up.empty())) toggle_up_axis();
  ImGui::ColorEdit3("Background", &background_.x, ImGuiColorEditFlags_NoInputs);
}

bool Viewer::ui_node_filter() {
  ImGui::SetNextItemWidth(-1.f);
  ImGui::InputTextWithHint("##nodefilter", "filter nodes (name contains)", node_filter_, sizeof node_filter_);
  filter_box_ = ImVec4(ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                       ImGui::GetItemRectMax().y);
  const std::string f = to_lower_ascii(node_filter_);
  filter_matches_ = 0;
  if (f.empty() || !model_) return false;
  const Scene& sc = *model_->scene;
  ImGui::BeginChild("##matches", ImVec2(0.f, std::min(300.f, ImGui::GetContentRegionAvail().y * 0.5f + 60.f)), true,
                    ImGuiWindowFlags_HorizontalScrollbar);
  for (std::size_t i = 0; i < sc.nodes.size(); ++i) {
    const Node& n = sc.nodes[i];
    if (to_lower_ascii(n.name).find(f) == std::string::npos) continue;
    ++filter_matches_;
    const auto node = static_cast<std::int32_t>(i);
    const std::string label = fmt::format("{} [{}]##f{}", printable(n.name), to_string(n.kind), i);
    if (ImGui::Selectable(label.c_str(), overlays_.selected == node)) {
      overlays_.selected = overlays_.selected == node ? kNone : node;
    }
    if (ImGui::IsItemHovered() && n.parent != kNone) {
      ImGui::SetTooltip("parent: %s", printable(sc.nodes[static_cast<std::size_t>(n.parent)].name).c_str());
    }
  }
  if (filter_matches_ == 0) ImGui::TextDisabled("no node matches");
  ImGui::EndChild();
  return true;
}

// The node's local transform over the clip, sampled once per node, clip and scene.
void Viewer::sample_source_curve(const Clip& clip, std::int32_t node) {
  const Scene& sc = *model_->scene;
  if (curve_node_ == node && curve_clip_ == model_->clip_index && curve_scene_ == &sc) return;
  curve_node_ = node, curve_clip_ = model_->clip_index, curve_scene_ = &sc;
  const anim::PoseBindings& bind = model_->model->bindings();
  std::vector<std::uint32_t> cache(bind.cache_size());
  std::vector<Mat4> locals(sc.nodes.size()), worlds(sc.nodes.size());
  curve_times_.clear();
  curve_locals_.clear();
  for (int i = 0; i < kCurveSamples; ++i) {
    const double t = clip.start_s + (clip.end_s - clip.start_s) * i / (kCurveSamples - 1);
    anim::PoseJob job{&sc, &clip, &bind, t, cache, locals, worlds};
    if (!job.Run()) break;
    curve_times_.push_back(t);
    curve_locals_.push_back(locals[static_cast<std::size_t>(node)]);
  }
}

void Viewer::ui_curves() {
  curves_height_ = 0.f;
  if (!show_curves_ || !show_panels_) return;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  curves_height_ = kCurvesHeight;
  const float left = std::min(scene_panel_width_, ds.x * 0.6f);
  ImGui::SetNextWindowPos(ImVec2(left, ds.y - kTimelineHeight - kCurvesHeight), ImGuiCond_Always);
  const float right = show_loop_match_ ? ds.x - kLoopPanelWidth : ds.x;
  ImGui::SetNextWindowSize(ImVec2(std::max(200.f, right - left), kCurvesHeight), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin("Curves", &show_curves_, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const Clip* clip = model_ ? model_->model->clip() : nullptr;
  const std::int32_t node = overlays_.selected;
  if (!model_ || node == kNone || !clip) {
    ImGui::TextDisabled(!model_ ? "no model" : !clip ? "the file has no animation" : "select a node (tree or click)");
    ImGui::End();
    return;
  }
  const Scene& sc = *model_->scene;
  sample_source_curve(*clip, node);
  const CharacterTool::BlendedCurve* blended = character_ ? character_->blended_curve(node, kCurveSamples) : nullptr;
  curves_showing_blended_ = blended && curves_blended_;
  const std::vector<double>& times = curves_showing_blended_ ? blended->times_s : curve_times_;
  const std::vector<Mat4>& locals = curves_showing_blended_ ? blended->locals : curve_locals_;
  std::array<Plot, 3> plots = curve_plots(locals, curves_quaternion_);
  auto& [pos, rot, scl] = plots;
  const std::int32_t track = model_->model->bindings().track_of_node(static_cast<std::size_t>(node));
  if (!curves_showing_blended_ && track >= 0 && static_cast<std::size_t>(track) < clip->tracks.size()) {
    const NodeTracks& t = clip->tracks[static_cast<std::size_t>(track)];
    pos.keys = t.position.times_s, rot.keys = t.rotation.times_s, scl.keys = t.scale.times_s;
  }
  ImGui::Checkbox("quaternion", &curves_quaternion_);
  if (blended) {
    ImGui::SameLine();
    if (ImGui::RadioButton("source clip", !curves_blended_)) curves_blended_ = false;
    ImGui::SameLine();
    if (ImGui::RadioButton("blended result", curves_blended_)) curves_blended_ = true;
    curves_blended_box_ = ImVec4(ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectMax().x,
                                 ImGui::GetItemRectMax().y);
  }
  ImGui::SameLine();
  const std::string node_label = printable(sc.nodes[static_cast<std::size_t>(node)].name);
  if (curves_showing_blended_) {
    ImGui::Text("%s, the runtime's result (%s): local transform; line: now", node_label.c_str(), printable(blended->label).c_str());
  } else {
    ImGui::Text("%s, clip %s (%.2f..%.2fs): local transform; ticks: keys, line: now", node_label.c_str(),
                clip->name.empty() ? "(unnamed)" : printable(clip->name).c_str(), clip->start_s, clip->end_s);
  }
  const float w = (ImGui::GetContentRegionAvail().x - 2.f * ImGui::GetStyle().ItemSpacing.x) / 3.f;
  const float h = ImGui::GetContentRegionAvail().y - 4.f;
  const double now = curves_showing_blended_ ? character_->time_s() : model_->instance->clock().time_s();
  draw_plot(pos, times, now, ImVec2(w, h));
  ImGui::SameLine();
  draw_plot(rot, times, now, ImVec2(w, h));
  ImGui::SameLine();
  draw_plot(scl, times, now, ImVec2(w, h));
  ImGui::End();
}

void Viewer::ui_loop_match() {
  if (!show_loop_match_) return;
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  const float top = stats_bottom();
  ImGui::SetNextWindowPos(ImVec2(ds.x - kLoopPanelWidth, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kLoopPanelWidth, std::max(120.f, ds.y - top - (show_panels_ ? kTimelineHeight : 0.f))),
                           ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.9f);
  ImGui::Begin("Loop match", &show_loop_match_, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const Clip* clip = model_ ? model_->model->clip() : nullptr;
  if (!clip) {
    loop_list_.clear();
    ImGui::TextDisabled(model_ ? "the file has no animation" : "no model");
    ImGui::End();
    return;
  }
  const Scene& sc = *model_->scene;
  if (loop_scene_ != &sc || loop_clip_ != model_->clip_index) {
    loop_scene_ = &sc, loop_clip_ = model_->clip_index;
    loop_list_.clear();
    for (const anim::LoopMismatch& m : anim::loop_mismatch(sc, clip)) {
      loop_list_.emplace_back(m.node, Vec2(m.position_distance, m.rotation_angle));
    }
  }
  ImGui::TextWrapped("Last frame vs first (%.2fs vs %.2fs), local transforms, worst first%s.", clip->end_s, clip->start_s,
                     play_mode_ == anim::PlayMode::kLoop ? "" : " (the clock does not loop now: L)");
  const bool exact = loop_list_.empty() || (loop_list_.front().second.x == 0.f && loop_list_.front().second.y == 0.f);
  if (exact) ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1.f), "The clip closes exactly: every difference is 0.");
  if (ImGui::BeginTable("loop", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("node");
    ImGui::TableSetupColumn("rotation");
    ImGui::TableSetupColumn("position");
    ImGui::TableHeadersRow();
    for (std::size_t k = 0; k < loop_list_.size(); ++k) {
      const auto& [node, d] = loop_list_[k];
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      const std::string label = fmt::format("{}##loop{}", printable(sc.nodes[static_cast<std::size_t>(node)].name), node);
      const bool worst = k == 0 && !exact;
      if (worst) ImGui::PushStyleColor(ImGuiCol_Text, kWorstColour);
      if (ImGui::Selectable(label.c_str(), overlays_.selected == node, ImGuiSelectableFlags_SpanAllColumns)) {
        overlays_.selected = node;
      }
      if (worst) ImGui::PopStyleColor();
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%.2f deg", static_cast<double>(glm::degrees(d.y)));
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%.4g", static_cast<double>(d.x));
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void Viewer::inspect_overlay_lines(render::FrameSettings& fs) const {
  fs.background = background_;
  if (!show_loop_match_ || !model_ || loop_list_.empty() || loop_scene_ != model_->scene.get()) return;
  if (loop_list_.front().second == Vec2(0.f)) return;  // closes exactly: nothing is worst
  const auto worst = static_cast<std::size_t>(loop_list_.front().first);
  const auto worlds = model_->instance->worlds();
  if (worst >= worlds.size()) return;
  // A star around the worst joint, in the colour of its row.
  const Vec3 c(worlds[worst][3]);
  const float r = model_->bounds.empty() ? 0.1f : glm::length(model_->bounds.max - model_->bounds.min) * 0.04f;
  for (const Vec3 d : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.577f, 0.577f, 0.577f),
                       Vec3(-0.577f, 0.577f, 0.577f), Vec3(0.577f, -0.577f, 0.577f), Vec3(0.577f, 0.577f, -0.577f)}) {
    fs.lines.emplace_back(c - d * r, c + d * r);
  }
  fs.lines_color = Vec4(kWorstColour.x, kWorstColour.y, kWorstColour.z, 1.f);
}

void Viewer::inspect_state_json(nlohmann::json& j) const {
  const render::ScreenRect v = free_viewport();
  j["viewport"] = {v.x0, v.y0, v.x1, v.y1};
  j["scene_panel_width"] = scene_panel_width_;
  j["node_filter"] = std::string(node_filter_);
  j["filter_box"] = {filter_box_.x, filter_box_.y, filter_box_.z, filter_box_.w};
  j["filter_matches"] = filter_matches_;
  j["turntable"] = turntable_;
  j["up"] = opt_.up.empty() ? "file" : opt_.up;
  j["background"] = {background_.x, background_.y, background_.z};
  j["orbit"] = {{"yaw", orbit_.yaw}, {"pitch", orbit_.pitch}, {"distance", orbit_.distance},
                {"target", {orbit_.target.x, orbit_.target.y, orbit_.target.z}}};
  j["curves"] = show_curves_;
  j["curves_blended_box"] = {curves_blended_box_.x, curves_blended_box_.y, curves_blended_box_.z, curves_blended_box_.w};
  nlohmann::json rows_of_tree = nlohmann::json::object();
  for (const auto& [name, r] : tree_rows_) rows_of_tree[name] = {r.x, r.y, r.z, r.w};
  j["tree_rows"] = std::move(rows_of_tree);
  j["browser_open"] = show_browser_;
  nlohmann::json rows = nlohmann::json::object();
  if (show_browser_) {
    for (const auto& [name, r] : browser_rows_) rows[name] = {r.x, r.y, r.z, r.w};
  }
  j["browser_rows"] = std::move(rows);
  j["loop_match"] = show_loop_match_;
  if (!model_) return;
  const Scene& sc = *model_->scene;
  if (overlays_.selected != kNone) j["selected_name"] = sc.nodes[static_cast<std::size_t>(overlays_.selected)].name;
  // Where the framed box lands now (window coordinates), for the framing checks.
  int ww = 1, wh = 1;
  glfwGetWindowSize(ctx_->window(), &ww, &wh);
  const float w = static_cast<float>(std::max(1, ww)), h = static_cast<float>(std::max(1, wh));
  const render::ViewCamera cam = current_camera(w / h);
  const Bounds& b = model_->bounds;
  if (!b.empty()) {
    float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
    for (int i = 0; i < 8; ++i) {
      const Vec3 c((i & 1) ? b.max.x : b.min.x, (i & 2) ? b.max.y : b.min.y, (i & 4) ? b.max.z : b.min.z);
      const Vec3 p = render::project_to_image(cam, w, h, c);
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    j["model_box_on_screen"] = {x0, y0, x1, y1};
  }
  // Named nodes' joints on screen (tests click them).
  nlohmann::json joints = nlohmann::json::object();
  const auto worlds = model_->instance->worlds();
  for (std::size_t i = 0; i < sc.nodes.size() && i < worlds.size(); ++i) {
    const Vec3 p = render::project_to_image(cam, w, h, Vec3(worlds[i][3]));
    joints[sc.nodes[i].name] = {p.x, p.y, p.z};
  }
  j["joints_on_screen"] = std::move(joints);
  nlohmann::json loop = nlohmann::json::array();
  for (std::size_t k = 0; k < loop_list_.size() && k < 8; ++k) {
    loop.push_back({{"node", sc.nodes[static_cast<std::size_t>(loop_list_[k].first)].name},
                    {"position", loop_list_[k].second.x},
                    {"rotation_deg", glm::degrees(loop_list_[k].second.y)}});
  }
  j["loop_worst"] = std::move(loop);
  curves_state_json(j);
}

// What the curves panel plots now: the source clip's or the blended result's
// local transforms of the selected node (rows as `sample --json` writes them).
void Viewer::curves_state_json(nlohmann::json& j) const {
  if (!show_curves_ || !model_ || overlays_.selected == kNone) return;
  const bool blended = curves_showing_blended_ && character_;
  const std::vector<double>& times = blended ? character_->last_blended_curve().times_s : curve_times_;
  const std::vector<Mat4>& locals = blended ? character_->last_blended_curve().locals : curve_locals_;
  nlohmann::json ls = nlohmann::json::array();
  for (const Mat4& m : locals) ls.push_back(cli::matrix_json(m));
  j["curves_plotted"] = {{"mode", blended ? "blended" : "source"},
                         {"node", model_->scene->nodes[static_cast<std::size_t>(overlays_.selected)].name},
                         {"label", blended ? character_->last_blended_curve().label : std::string()},
                         {"times_s", times},
                         {"locals", std::move(ls)}};
}

}  // namespace asekit::view
