// The character tool's panels (view_character.h): the Character window, the
// character timeline, the unsaved-changes prompt and the mask overlay.
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "view_character.h"

namespace asekit::view {

namespace character = asekit::character;

namespace {

constexpr ImU32 kMaskColour = IM_COL32(80, 220, 255, 255);
constexpr ImU32 kGizmoAxisColours[3] = {IM_COL32(235, 64, 52, 255), IM_COL32(70, 210, 70, 255),
                                        IM_COL32(60, 120, 255, 255)};
constexpr ImU32 kGizmoRingColour = IM_COL32(255, 255, 255, 200);
constexpr float kGizmoRingPx = 1.25f * kGizmoAxisPx;  // Ctrl + right drag turns an attachment

void copy_to(char* field, std::size_t size, const std::string& s) {
  std::snprintf(field, size, "%s", s.c_str());
}

// A text field that commits when editing ends (Enter or leaving it).
bool commit_text(const char* label, char* buf, std::size_t size) {
  ImGui::InputText(label, buf, size);
  return ImGui::IsItemDeactivatedAfterEdit();
}

}  // namespace

void CharacterTool::remember(const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_rect(name, a, ImVec2(b.x - a.x, b.y - a.y));
}

void CharacterTool::widgets_rect(const std::string& name, ImVec2 at, ImVec2 size) {
  for (auto& [n, r] : widgets_) {
    if (n == name) {
      r = {at.x, at.y, size.x, size.y};
      return;
    }
  }
  widgets_.push_back({name, {at.x, at.y, size.x, size.y}});
}

// Holds the history open for the item just drawn while it is being dragged.
void CharacterTool::coalesce_item() {
  if (ImGui::IsItemActivated()) history_.begin_coalescing();
  if (ImGui::IsItemDeactivated()) history_.end_coalescing();
}

std::string CharacterTool::node_name(std::int32_t node) const {
  const Scene& sc = *loaded_->model;
  return node >= 0 && static_cast<std::size_t>(node) < sc.nodes.size() ? sc.nodes[static_cast<std::size_t>(node)].name
                                                                        : std::string();
}

void CharacterTool::ui_panel(const ToolFrame& f) {
  const float top = ImGui::GetFrameHeight() + 40.f;
  ImGui::SetNextWindowPos(ImVec2(f.width - kCharacterPanelWidth, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kCharacterPanelWidth, std::max(120.f, f.height - top - f.timeline_height)), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.88f);
  ImGui::Begin("Character", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ui_file();
  const bool clips = ImGui::CollapsingHeader("Clips", ImGuiTreeNodeFlags_DefaultOpen);
  remember("clips.header");
  if (clips) ui_clips();
  const bool attachments = ImGui::CollapsingHeader("Attachments", ImGuiTreeNodeFlags_DefaultOpen);
  remember("attachments.header");
  if (attachments) ui_attachments(f);
  const bool events = ImGui::CollapsingHeader("Events", ImGuiTreeNodeFlags_DefaultOpen);
  remember("events.header");
  if (events) ui_events(f);
  const bool volumes = ImGui::CollapsingHeader("Hit volumes");
  remember("hit_volumes.header");
  if (volumes) ui_hit_volumes(f);
  const bool masks = ImGui::CollapsingHeader("Masks");
  remember("masks.header");
  if (masks) ui_masks(f);
  const bool transitions = ImGui::CollapsingHeader("Transitions and layers");
  remember("transitions.header");
  if (transitions) {
    ui_transitions();
    ImGui::Separator();
    ui_layer();
  }
  if (!diags_.entries().empty() &&
      ImGui::CollapsingHeader(fmt::format("Character diagnostics ({})###chdiag", diags_.entries().size()).c_str())) {
    for (const Diagnostic& d : diags_.entries()) ImGui::TextWrapped("%s", printable(format(d)).c_str());
  }
  ui_external();
  ImGui::End();
  if (show_mask_) draw_mask_overlay(f);
  draw_gizmo(f);
}

void CharacterTool::ui_file() {
  ImGui::TextWrapped("%s%s", printable(path_).c_str(), dirty() ? " *" : "");
  if (ImGui::Button("Save")) save_noting(path_);
  ImGui::SameLine();
  if (ImGui::Button("Save as...") || want_save_as_) {
    want_save_as_ = false;
    copy_to(save_as_field_, sizeof save_as_field_, path_);
    ImGui::OpenPopup("Save character as");
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!history_.can_undo());
  if (ImGui::Button("Undo")) undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!history_.can_redo());
  if (ImGui::Button("Redo")) redo();
  ImGui::EndDisabled();
  if (history_.can_undo()) ImGui::TextDisabled("Ctrl+Z: %s", printable(history_.undo_label()).c_str());
  if (ImGui::BeginPopupModal("Save character as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::SetNextItemWidth(420.f);
    ImGui::InputText("##saveas", save_as_field_, sizeof save_as_field_);
    remember("saveas.field");
    if (ImGui::Button("Save")) {
      save_noting(save_as_field_);
      ImGui::CloseCurrentPopup();
    }
    remember("saveas.save");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void CharacterTool::ui_clips() {
  const auto views = loaded_->clips->clips();
  for (std::size_t i = 0; i < doc_.clips.size() && i < views.size(); ++i) {
    const character::Clip& c = doc_.clips[i];
    const std::string label = fmt::format("{}  {:.4g}..{:.4g}s  {}{}##cl{}", printable(c.name), 0.0,
                                          views[i].duration_s(), c.loop ? "loop" : "once",
                                          c.speed != 1.0 ? fmt::format(" x{:.3g}", c.speed) : "", i);
    if (ImGui::Selectable(label.c_str(), clip_ == i)) select_clip(i);
  }
  if (ImGui::Button("Mark in (I)")) mark_in_ = current_frame();
  ImGui::SameLine();
  if (ImGui::Button("Mark out (P)")) mark_out_ = current_frame();
  ImGui::SameLine();
  ImGui::BeginDisabled(!mark_in_ || !mark_out_);
  if (ImGui::Button("New clip (Ctrl+N)")) new_clip_from_range();
  ImGui::EndDisabled();
  if (mark_in_ || mark_out_)
    ImGui::TextDisabled("range %s .. %s (source frames)", mark_in_ ? fmt::format("{:.1f}", *mark_in_).c_str() : "?",
                        mark_out_ ? fmt::format("{:.1f}", *mark_out_).c_str() : "?");
  if (clip_ < doc_.clips.size()) ui_clip_details();
}

std::vector<std::string> CharacterTool::source_names() const {
  std::vector<std::string> names;
  const auto sources = loaded_->clips->sources();
  for (const Clip& c : loaded_->model->animation.clips) names.push_back(c.name);
  // Source 0 is the model; the others follow the file's animation_sources when all of them loaded.
  if (sources.size() == doc_.animation_sources.size() + 1) {
    for (std::size_t s = 1; s < sources.size(); ++s) {
      for (const Clip& c : sources[s].scene->animation.clips) names.push_back(doc_.animation_sources[s - 1].prefix + c.name);
    }
  }
  return names;
}

void CharacterTool::ui_clip_details() {
  const character::Clip& c = doc_.clips[clip_];
  ImGui::Separator();
  if (ImGui::IsWindowAppearing() || name_clip_ != static_cast<std::int32_t>(clip_)) {
    copy_to(name_field_, sizeof name_field_, c.name);
    name_clip_ = static_cast<std::int32_t>(clip_);
  }
  if (commit_text("name##clip", name_field_, sizeof name_field_)) edit(character::rename_clip(doc_, clip_, name_field_));
  const std::string shown = c.source.empty() ? "(the model's first clip)" : c.source;
  if (ImGui::BeginCombo("source", printable(shown).c_str())) {
    for (const std::string& s : source_names()) {
      if (ImGui::Selectable(printable(s.empty() ? "(unnamed)" : s).c_str(), s == c.source))
        edit(character::set_clip_source(doc_, clip_, s));
    }
    ImGui::EndCombo();
  }
  bool loop = c.loop;
  if (ImGui::Checkbox("loop (L)", &loop)) edit(character::set_clip_loop(doc_, clip_, loop));
  ImGui::SameLine();
  int rm = c.root_motion == anim::RootMotion::kInPlace ? 1 : 0;
  ImGui::SetNextItemWidth(110.f);
  if (ImGui::Combo("root motion", &rm, "keep\0in_place\0"))
    edit(character::set_clip_root_motion(doc_, clip_, rm ? anim::RootMotion::kInPlace : anim::RootMotion::kKeep));
  float speed = static_cast<float>(c.speed);
  if (ImGui::DragFloat("speed", &speed, 0.01f, 0.01f, 16.f, "%.3f")) edit(character::set_clip_speed(doc_, clip_, speed));
  coalesce_item();
  const auto [first, last] = source_range();
  float range[2] = {static_cast<float>(c.start_frame.value_or(first)), static_cast<float>(c.end_frame.value_or(last))};
  if (ImGui::DragFloat2("frames", range, 0.1f, static_cast<float>(first), static_cast<float>(last), "%.1f"))
    edit(character::set_clip_range(doc_, clip_, range[0], std::max(range[0], range[1])));
  coalesce_item();
  if (ImGui::Button("Split at current frame (Ctrl+K)")) split_here();
  ImGui::SameLine();
  if (ImGui::Button("Delete clip")) edit(character::delete_clip(doc_, clip_));
}

void CharacterTool::ui_events(const ToolFrame& f) {
  if (clip_ >= doc_.clips.size()) return;
  const auto& events = doc_.clips[clip_].events;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const std::string label = fmt::format("frame {:.4g}  {}{}##ev{}", events[i].frame, printable(events[i].name),
                                          events[i].bone.empty() ? "" : " @ " + printable(events[i].bone), i);
    if (ImGui::Selectable(label.c_str(), event_ == static_cast<std::int32_t>(i))) event_ = static_cast<std::int32_t>(i);
  }
  if (ImGui::Button("Add at current frame (E)")) add_event_here();
  ui_event_details(f);
  ImGui::TextDisabled("Fired during playback:");
  for (auto it = fired_.rbegin(); it != fired_.rend(); ++it)
    ImGui::Text("  %s: %s at %.3fs", printable(it->clip).c_str(), printable(it->name).c_str(), it->clip_time_s);
}

void CharacterTool::ui_event_details(const ToolFrame& f) {
  const auto& events = doc_.clips[clip_].events;
  if (event_ >= 0 && static_cast<std::size_t>(event_) < events.size()) {
    const auto e = static_cast<std::size_t>(event_);
    const character::Event& ev = events[e];
    if (edited_event_ != event_ || name_clip_event_ != static_cast<std::int32_t>(clip_)) {
      copy_to(event_name_field_, sizeof event_name_field_, ev.name);
      copy_to(data_field_, sizeof data_field_, ev.data_json);
      edited_event_ = event_;
      name_clip_event_ = static_cast<std::int32_t>(clip_);
    }
    if (commit_text("name##event", event_name_field_, sizeof event_name_field_))
      edit(character::set_event_name(doc_, clip_, e, event_name_field_));
    float frame = static_cast<float>(ev.frame);
    if (ImGui::DragFloat("frame##event", &frame, 0.1f, 0.f, 0.f, "%.2f")) edit(character::move_event(doc_, clip_, e, frame));
    coalesce_item();
    ImGui::Text("bone: %s", ev.bone.empty() ? "(none)" : printable(ev.bone).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("use selected node##event")) edit(character::set_event_bone(doc_, clip_, e, node_name(f.selected)));
    if (commit_text("data (JSON object)", data_field_, sizeof data_field_)) {
      auto cmd = character::set_event_data(doc_, clip_, e, data_field_);
      if (!cmd && std::strlen(data_field_) > 0) message_ = {"event data must be a JSON object", {}};
      edit(std::move(cmd));
    }
    if (ImGui::Button("Delete event")) {
      edit(character::delete_event(doc_, clip_, e));
      event_ = -1;
    }
  }
}

void CharacterTool::ui_attachments(const ToolFrame& f) {
  for (std::size_t i = 0; i < doc_.attachments.size(); ++i) {
    const character::Attachment& a = doc_.attachments[i];
    const std::string label = fmt::format("{}: {} on {}##at{}", printable(a.name), printable(a.model), printable(a.bone), i);
    if (ImGui::Selectable(label.c_str(), attachment_ == static_cast<std::int32_t>(i))) {
      attachment_ = static_cast<std::int32_t>(i);
      gizmo_ = Target::kAttachment;
    }
  }
  ImGui::SetNextItemWidth(200.f);
  ImGui::InputText("##attachmodel", model_field_, sizeof model_field_);
  remember("attach.model");
  ImGui::SameLine();
  ImGui::BeginDisabled(f.selected < 0 || model_field_[0] == 0);
  if (ImGui::Button("Attach (Ctrl+T)")) attach(model_field_, f.selected);
  remember("attach.button");
  ImGui::EndDisabled();
  ImGui::TextDisabled("model file, on the selected node: %s", printable(node_name(f.selected)).c_str());
  if (attachment_ < 0 || static_cast<std::size_t>(attachment_) >= doc_.attachments.size()) return;
  const auto i = static_cast<std::size_t>(attachment_);
  const character::Attachment& a = doc_.attachments[i];
  if (ImGui::SmallButton("move to selected node##att")) edit(character::set_attachment_bone(doc_, i, node_name(f.selected)));
  ImGui::SameLine();
  if (ImGui::SmallButton("use model field##att")) edit(character::set_attachment_model(doc_, i, model_field_));
  Vec3 t = a.translation, r = a.rotation_deg;
  float s = a.scale;
  bool changed = ImGui::DragFloat3("translation", &t.x, 0.05f);
  coalesce_item();
  changed |= ImGui::DragFloat3("rotation_deg", &r.x, 0.5f);
  coalesce_item();
  changed |= ImGui::DragFloat("scale", &s, 0.01f, 0.001f, 1000.f);
  coalesce_item();
  if (changed) edit(character::set_attachment_offset(doc_, i, t, r, s));
  ImGui::TextDisabled("Ctrl+left drag: move in the view plane; Ctrl+right drag: rotate");
  if (ImGui::Button("Delete attachment")) edit(character::delete_attachment(doc_, i));
}

void CharacterTool::ui_hit_volumes(const ToolFrame& f) {
  for (std::size_t i = 0; i < doc_.hit_volumes.size(); ++i) {
    const character::HitVolume& h = doc_.hit_volumes[i];
    const std::string label = fmt::format("{}: {} on {}##hv{}", printable(h.name), character::to_string(h.shape),
                                          printable(h.bone), i);
    if (ImGui::Selectable(label.c_str(), volume_ == static_cast<std::int32_t>(i))) {
      volume_ = static_cast<std::int32_t>(i);
      gizmo_ = Target::kVolume;
    }
    remember("hit_volume." + h.name);
  }
  ImGui::BeginDisabled(f.selected < 0);
  if (ImGui::Button("+ sphere")) add_hit_volume(character::Shape::kSphere, f.selected);
  ImGui::SameLine();
  if (ImGui::Button("+ box")) add_hit_volume(character::Shape::kBox, f.selected);
  ImGui::SameLine();
  if (ImGui::Button("+ capsule")) add_hit_volume(character::Shape::kCapsule, f.selected);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::TextDisabled("on the selected node");
  if (volume_ < 0 || static_cast<std::size_t>(volume_) >= doc_.hit_volumes.size()) return;
  const auto i = static_cast<std::size_t>(volume_);
  const character::HitVolume& h = doc_.hit_volumes[i];
  int shape = static_cast<int>(h.shape);
  if (ImGui::Combo("shape", &shape, "sphere\0box\0capsule\0"))
    edit(character::set_hit_volume_shape(doc_, i, static_cast<character::Shape>(shape)));
  if (ImGui::SmallButton("move to selected node##hv")) edit(character::set_hit_volume_bone(doc_, i, node_name(f.selected)));
  character::HitVolume g = h;
  bool changed = false;
  auto field3 = [&](const char* label, Vec3& v) {
    changed |= ImGui::DragFloat3(label, &v.x, 0.05f);
    coalesce_item();
  };
  if (h.shape != character::Shape::kCapsule) field3("center", g.center);
  if (h.shape == character::Shape::kBox) {
    field3("half_extents", g.half_extents);
    field3("rotation_deg##hv", g.rotation_deg);
  } else {
    changed |= ImGui::DragFloat("radius", &g.radius, 0.05f, 0.001f, 1e6f);
    coalesce_item();
  }
  if (h.shape == character::Shape::kCapsule) {
    field3("a", g.a);
    field3("b", g.b);
  }
  if (changed) edit(character::set_hit_volume_geometry(doc_, i, g));
  ImGui::TextDisabled("Ctrl+left drag: move in the view plane");
  if (ImGui::Button("Delete hit volume")) edit(character::delete_hit_volume(doc_, i));
}

void CharacterTool::ui_masks(const ToolFrame& f) {
  for (std::size_t i = 0; i < doc_.masks.size(); ++i) {
    const std::string label = fmt::format("{}  ({} nodes)##mk{}", printable(doc_.masks[i].name),
                                          i < loaded_->masks.size() ? loaded_->masks[i].size() : 0, i);
    if (ImGui::Selectable(label.c_str(), mask_ == static_cast<std::int32_t>(i))) mask_ = static_cast<std::int32_t>(i);
    remember("mask." + doc_.masks[i].name);
  }
  ImGui::SetNextItemWidth(160.f);
  ImGui::InputText("##maskname", mask_field_, sizeof mask_field_);
  ImGui::SameLine();
  if (ImGui::Button("Add mask")) {
    character::Mask m;
    m.name = mask_field_;
    edit(character::add_mask(doc_, m));
    if (!doc_.masks.empty() && doc_.masks.back().name == m.name) mask_ = static_cast<std::int32_t>(doc_.masks.size()) - 1;
  }
  if (mask_ < 0 || static_cast<std::size_t>(mask_) >= doc_.masks.size()) return;
  const auto m = static_cast<std::size_t>(mask_);
  ImGui::Checkbox("show on the skeleton", &show_mask_);
  const std::string node = node_name(f.selected);
  if (node.empty()) {
    ImGui::TextDisabled("select a node in the tree to include or exclude its subtree");
  } else {
    const auto& inc = doc_.masks[m].include;
    const auto& exc = doc_.masks[m].exclude;
    bool in = std::find(inc.begin(), inc.end(), node) != inc.end();
    bool ex = std::find(exc.begin(), exc.end(), node) != exc.end();
    ImGui::Text("%s:", printable(node).c_str());
    ImGui::SameLine();
    if (ImGui::Checkbox("include subtree", &in)) edit(character::toggle_mask_node(doc_, m, character::MaskList::kInclude, node));
    ImGui::SameLine();
    if (ImGui::Checkbox("exclude", &ex)) edit(character::toggle_mask_node(doc_, m, character::MaskList::kExclude, node));
  }
  if (ImGui::Button("Delete mask")) edit(character::delete_mask(doc_, m));
}

bool CharacterTool::ui_mask_ticks(std::int32_t node) {
  if (mask_ < 0 || static_cast<std::size_t>(mask_) >= doc_.masks.size()) return false;
  const auto m = static_cast<std::size_t>(mask_);
  const std::string name = node_name(node);
  const auto& inc = doc_.masks[m].include;
  const auto& exc = doc_.masks[m].exclude;
  bool in = std::find(inc.begin(), inc.end(), name) != inc.end();
  bool ex = std::find(exc.begin(), exc.end(), name) != exc.end();
  ImGui::PushID(node);
  ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(1.f, 0.f));
  if (ImGui::Checkbox("##include", &in)) edit(character::toggle_mask_node(doc_, m, character::MaskList::kInclude, name));
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: include the subtree in %s", printable(name).c_str(), printable(doc_.masks[m].name).c_str());
  remember("tree.include." + name);
  ImGui::SameLine(0.f, 2.f);
  if (ImGui::Checkbox("##exclude", &ex)) edit(character::toggle_mask_node(doc_, m, character::MaskList::kExclude, name));
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s: exclude the subtree from %s", printable(name).c_str(), printable(doc_.masks[m].name).c_str());
  remember("tree.exclude." + name);
  ImGui::PopStyleVar();
  ImGui::PopID();
  ImGui::SameLine();
  return true;
}

// A combo of the document's clips; its rectangle and its items' are remembered as
// "LABEL" and "LABEL.CLIP".
bool CharacterTool::clip_combo(const char* label, std::int32_t& v, bool none) {
  const std::size_t n = doc_.clips.size();
  const std::string shown = v >= 0 && static_cast<std::size_t>(v) < n ? doc_.clips[static_cast<std::size_t>(v)].name : "(none)";
  ImGui::SetNextItemWidth(150.f);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const bool open = ImGui::BeginCombo(label, printable(shown).c_str());
  widgets_rect(label, at, ImVec2(150.f, ImGui::GetFrameHeight()));
  if (!open) return false;
  bool changed = false;
  if (none && ImGui::Selectable("(none)", v < 0)) {
    v = -1;
    changed = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string item = fmt::format("{}##{}{}", printable(doc_.clips[i].name), label, i);
    if (ImGui::Selectable(item.c_str(), v == static_cast<std::int32_t>(i))) {
      v = static_cast<std::int32_t>(i);
      changed = true;
    }
    remember(std::string(label) + "." + doc_.clips[i].name);
  }
  ImGui::EndCombo();
  return changed;
}

void CharacterTool::ui_transitions() {
  Preview& p = preview_;
  for (std::size_t i = 0; i < doc_.transitions.size(); ++i) {
    const character::Transition& t = doc_.transitions[i];
    const std::string label = fmt::format("{} -> {} over {:.3g}s##tr{}", printable(t.from), printable(t.to), t.duration_s, i);
    if (ImGui::Selectable(label.c_str(), transition_ == static_cast<std::int32_t>(i))) {
      transition_ = static_cast<std::int32_t>(i);
      p.from = doc_.find_clip(t.from);
      p.to = doc_.find_clip(t.to);
      p.duration_s = t.duration_s;
    }
    if (i == 0) remember("transitions.first");
  }
  clip_combo("from (A)", p.from, false);
  clip_combo("to (B)", p.to, false);
  float at = static_cast<float>(p.at_s), d = static_cast<float>(p.duration_s);
  ImGui::SetNextItemWidth(150.f);
  if (ImGui::DragFloat("at t (s)", &at, 0.01f, 0.f, 1000.f)) p.at_s = at;
  ImGui::SetNextItemWidth(150.f);
  if (ImGui::DragFloat("over d (s)", &d, 0.01f, 0.f, 100.f)) p.duration_s = d;
  if (ImGui::Button("Preview transition")) start_transition_preview();
  remember("transition.preview");
  const bool valid = p.from >= 0 && p.to >= 0 && static_cast<std::size_t>(std::max(p.from, p.to)) < doc_.clips.size();
  character::Transition t;
  if (valid) {
    t.from = doc_.clips[static_cast<std::size_t>(p.from)].name;
    t.to = doc_.clips[static_cast<std::size_t>(p.to)].name;
    t.duration_s = p.duration_s;
  }
  ImGui::SameLine();
  if (ImGui::Button("Add as transition") && valid) edit(character::add_transition(doc_, t));
  if (transition_ < 0 || static_cast<std::size_t>(transition_) >= doc_.transitions.size()) return;
  const auto ti = static_cast<std::size_t>(transition_);
  if (ImGui::Button("Store A, B, d in the selected transition") && valid) edit(character::set_transition(doc_, ti, t));
  ImGui::SameLine();
  if (ImGui::Button("Delete##tr")) edit(character::delete_transition(doc_, ti));
}

void CharacterTool::ui_layer() {
  Preview& p = preview_;
  ImGui::TextDisabled("Layer: a clip on a mask over the playing clip");
  bool changed = clip_combo("layer clip", p.layer_clip, true);
  const std::string shown = p.layer_mask >= 0 && static_cast<std::size_t>(p.layer_mask) < doc_.masks.size()
                                ? doc_.masks[static_cast<std::size_t>(p.layer_mask)].name
                                : "(none)";
  ImGui::SetNextItemWidth(150.f);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const bool open = ImGui::BeginCombo("on mask", printable(shown).c_str());
  widgets_rect("on mask", at, ImVec2(150.f, ImGui::GetFrameHeight()));
  if (open) {
    for (std::size_t i = 0; i < doc_.masks.size(); ++i) {
      const std::string item = fmt::format("{}##lm{}", printable(doc_.masks[i].name), i);
      if (ImGui::Selectable(item.c_str(), p.layer_mask == static_cast<std::int32_t>(i))) {
        p.layer_mask = static_cast<std::int32_t>(i);
        changed = true;
      }
      remember("on mask." + doc_.masks[i].name);
    }
    ImGui::EndCombo();
  }
  ImGui::SetNextItemWidth(150.f);
  changed |= ImGui::SliderFloat("weight", &p.layer_weight, 0.f, 1.f);
  remember("layer.weight");
  if (changed && !animator_->in_transition()) {
    start_at(*animator_, clip_, animator_->time_s());  // the layer at the clip's time
    animator_->evaluate();
  } else if (changed) {
    apply_layer(*animator_);
    animator_->evaluate();
  }
}

void CharacterTool::ui_external() {
  if (!external_) return;
  ImGui::OpenPopup("Changed on disk");
  if (ImGui::BeginPopupModal("Changed on disk", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s changed on disk, and you have unsaved edits.", printable(path_).c_str());
    if (ImGui::Button("Reload (lose my edits)")) {
      take_external();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Keep my edits")) {
      external_.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void CharacterTool::draw_mask_overlay(const ToolFrame& f) const {
  if (mask_ < 0 || static_cast<std::size_t>(mask_) >= loaded_->masks.size()) return;
  const Scene& sc = *loaded_->model;
  const auto worlds = animator_->worlds();
  auto screen = [&](const Mat4& w, ImVec2& out) {
    const Vec3 p = render::project_to_image(f.camera, f.width, f.height, Vec3(w[3]));
    if (p.z <= 1e-6f) return false;
    out = ImVec2(p.x, p.y);
    return true;
  };
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (std::int32_t n : loaded_->masks[static_cast<std::size_t>(mask_)]) {
    const auto i = static_cast<std::size_t>(n);
    ImVec2 a, b;
    if (i >= worlds.size() || !screen(worlds[i], a)) continue;
    dl->AddCircleFilled(a, 3.5f, kMaskColour);
    const std::int32_t parent = sc.nodes[i].parent;
    if (parent >= 0 && screen(worlds[static_cast<std::size_t>(parent)], b)) dl->AddLine(a, b, kMaskColour, 2.f);
  }
}

std::vector<Vec2> CharacterTool::gizmo_points(const ToolFrame& f) const {
  if (gizmo_target() == Target::kNone) return {};
  const auto frame = gizmo_frame();
  if (!frame) return {};
  const auto& [bone, origin] = *frame;
  const Vec3 o = render::project_to_image(f.camera, f.width, f.height, origin);
  if (o.z <= 1e-6f) return {};
  // The world length of kGizmoAxisPx pixels at the origin's depth (as gizmo_drag moves).
  const float per_px = 2.f * o.z * std::tan(f.camera.fov_y * 0.5f) / std::max(1.f, f.height);
  std::vector<Vec2> out{Vec2(o.x, o.y)};
  for (int i = 0; i < 3; ++i) {
    const Vec3 axis = normalize_or(Vec3(bone[i]), Vec3(0.f));
    const Vec3 p = render::project_to_image(f.camera, f.width, f.height, origin + axis * (kGizmoAxisPx * per_px));
    out.push_back(p.z > 1e-6f ? Vec2(p.x, p.y) : out[0]);
  }
  return out;
}

void CharacterTool::draw_gizmo(const ToolFrame& f) const {
  const std::vector<Vec2> pts = gizmo_points(f);
  if (pts.empty()) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 c(pts[0].x, pts[0].y);
  for (std::size_t i = 1; i < pts.size(); ++i) dl->AddLine(c, ImVec2(pts[i].x, pts[i].y), kGizmoAxisColours[i - 1], 2.5f);
  if (gizmo_target() == Target::kAttachment) dl->AddCircle(c, kGizmoRingPx, kGizmoRingColour, 48, 1.5f);
  dl->AddCircleFilled(c, 4.f, kGizmoRingColour);
}

void CharacterTool::ui_timeline(const ToolFrame& f, const std::string& status) {
  ImGui::SetNextWindowPos(ImVec2(0.f, f.height - f.timeline_height), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(f.width, f.timeline_height), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.88f);
  ImGui::Begin("Timeline", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar);
  if (ImGui::Button(playing_ ? "Pause" : "Play", ImVec2(60.f, 0.f))) playing_ = !playing_;
  ImGui::SameLine();
  if (ImGui::ArrowButton("##back", ImGuiDir_Left)) step_frames(-1.0);
  ImGui::SameLine();
  if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) step_frames(1.0);
  ImGui::SameLine();
  const auto views = loaded_->clips->clips();
  if (clip_ < views.size()) {
    const anim::ClipView& v = views[clip_];
    ImGui::Text("%s  frame %.1f (source %.1f)  time %.3f / %.3fs  %s  x%.3g%s", printable(v.name).c_str(),
                time_s() * fps(), source_frame(time_s()), time_s(), v.duration_s(), v.loop ? "loop" : "once", v.speed,
                animator_->in_transition() ? "  (transition)" : "");
    ui_track();
  }
  ImGui::TextUnformatted(status.empty() ? "I / P: mark in / out   Ctrl+N: new clip   E: event   Ctrl+Z / Ctrl+Y: undo / redo   "
                                          "Ctrl+S: save"
                                        : status.c_str());
  ImGui::End();
}

// The source clip's timeline: the character's clips on it as bars, the current
// clip's events as markers, the playhead and the marked range.
void CharacterTool::ui_track() {
  const auto views = loaded_->clips->clips();
  const anim::ClipView& cur = views[clip_];
  const double rate = fps();
  auto [lo, hi] = source_range();
  lo = std::min(lo, cur.start_s * rate);
  hi = std::max({hi, cur.end_s * rate, lo + 1.0});
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = std::max(50.f, ImGui::GetContentRegionAvail().x), h = 30.f;
  ImGui::InvisibleButton("##track", ImVec2(w, h));
  remember("timeline.track");
  auto x_of = [&](double frame) { return p0.x + static_cast<float>((frame - lo) / (hi - lo)) * w; };
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + h), IM_COL32(40, 44, 52, 255));
  for (std::size_t j = 0; j < views.size(); ++j) {
    const anim::ClipView& v = views[j];
    if (v.source != cur.source || v.source_clip != cur.source_clip) continue;
    const float a = x_of(v.start_s * rate), b = std::max(a + 2.f, x_of(v.end_s * rate));
    const bool sel = j == clip_;
    dl->AddRectFilled(ImVec2(a, p0.y + 12.f), ImVec2(b, p0.y + h), sel ? IM_COL32(70, 130, 200, 255) : IM_COL32(80, 86, 100, 255));
    dl->PushClipRect(ImVec2(a, p0.y), ImVec2(b, p0.y + h), true);
    dl->AddText(ImVec2(a + 3.f, p0.y + 14.f), IM_COL32(235, 235, 235, 255), v.name.c_str());
    dl->PopClipRect();
  }
  if (mark_in_ || mark_out_) {
    const double a = mark_in_.value_or(*mark_out_), b = mark_out_.value_or(a);
    dl->AddRectFilled(ImVec2(x_of(std::min(a, b)), p0.y), ImVec2(x_of(std::max(a, b)) + 1.f, p0.y + 11.f),
                      IM_COL32(120, 200, 120, 200));
  }
  const auto& events = doc_.clips[clip_].events;
  for (std::size_t e = 0; e < events.size(); ++e) {
    const float x = x_of(events[e].frame);
    const ImU32 col = static_cast<std::int32_t>(e) == event_ ? IM_COL32(255, 90, 90, 255) : IM_COL32(255, 210, 60, 255);
    dl->AddTriangleFilled(ImVec2(x - 5.f, p0.y), ImVec2(x + 5.f, p0.y), ImVec2(x, p0.y + 10.f), col);
  }
  const float px = x_of(source_frame(time_s()));
  dl->AddLine(ImVec2(px, p0.y), ImVec2(px, p0.y + h), IM_COL32(255, 255, 255, 255), 2.f);
  track_input(p0, w, lo, hi);
}

void CharacterTool::track_input(ImVec2 p0, float w, double lo, double hi) {
  auto x_of = [&](double frame) { return p0.x + static_cast<float>((frame - lo) / (hi - lo)) * w; };
  auto frame_of = [&](float x) { return std::clamp(lo + static_cast<double>((x - p0.x) / w) * (hi - lo), lo, hi); };
  const float mx = ImGui::GetIO().MousePos.x;
  const auto& events = doc_.clips[clip_].events;
  if (ImGui::IsItemActivated()) {
    track_drag_ = TrackDrag::kSeek;
    for (std::size_t e = 0; e < events.size(); ++e) {
      if (std::abs(x_of(events[e].frame) - mx) <= 6.f && ImGui::GetIO().MousePos.y < p0.y + 12.f) {
        track_drag_ = TrackDrag::kEvent;
        event_ = static_cast<std::int32_t>(e);
        history_.begin_coalescing();
      }
    }
    if (track_drag_ == TrackDrag::kSeek && ImGui::GetIO().KeyShift) {
      track_drag_ = TrackDrag::kRange;
      mark_in_ = frame_of(mx);
    }
  }
  if (ImGui::IsItemActive()) {
    const double frame = std::round(frame_of(mx) * 100.0) / 100.0;
    const double clip_time = frame / fps() - loaded_->clips->clips()[clip_].start_s;
    if (track_drag_ == TrackDrag::kEvent && event_ >= 0) {
      edit(character::move_event(doc_, clip_, static_cast<std::size_t>(event_), frame));
    } else if (track_drag_ == TrackDrag::kRange) {
      mark_out_ = frame;
    } else {
      seek(clip_time);
    }
  }
  if (ImGui::IsItemDeactivated()) {
    if (track_drag_ == TrackDrag::kEvent) history_.end_coalescing();
    track_drag_ = TrackDrag::kNone;
  }
}

CharacterTool::Prompt CharacterTool::ui_prompt(const char* action) {
  if (!prompt_open_) {
    ImGui::OpenPopup("Unsaved changes");
    prompt_open_ = true;
  }
  Prompt choice = Prompt::kNone;
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes. Save them before you %s?", printable(path_).c_str(), action);
    if (ImGui::Button("Save")) choice = Prompt::kSave;
    remember("prompt.save");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) choice = Prompt::kDiscard;
    remember("prompt.discard");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) choice = Prompt::kCancel;
    remember("prompt.cancel");
    if (choice != Prompt::kNone) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (choice == Prompt::kSave && !save_noting(path_)) choice = Prompt::kCancel;
  if (choice != Prompt::kNone) prompt_open_ = false;
  return choice;
}

}  // namespace asekit::view
