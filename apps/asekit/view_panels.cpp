// The viewer's Dear ImGui windows: menu, scene panel (info, node tree,
// selected node, materials, clips, diagnostics), timeline, file browser,
// stats line and the help overlay.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cinttypes>

#include "view_app.h"

#include "asekit/core/text.h"
#include "asekit/text/encoding.h"

namespace asekit::view {


namespace {

// Every binding, in the order the help overlay and docs/viewer.md list them.
struct Binding {
  const char* keys;
  const char* what;
};
constexpr Binding kBindings[] = {
    {"Space", "play / pause"},
    {"Left / Right", "step one frame back / forward (Shift: 10 frames)"},
    {"Home / End", "first / last frame"},
    {"L", "loop mode: loop, once, ping-pong"},
    {"[ / ]", "half / double speed"},
    {"- (minus)", "reverse the playing direction"},
    {"0", "speed 1"},
    {"PageUp / PageDown", "previous / next clip"},
    {"G or 1", "ground grid"},
    {"X or 2", "world axes"},
    {"W or 3", "wireframe over the shaded model"},
    {"Shift+W", "shading on / off (edges only)"},
    {"B or 4", "skeleton (node hierarchy)"},
    {"K", "bone weights of the selected joint as colours (skinned meshes)"},
    {"5", "bounding boxes"},
    {"N or 6", "normals"},
    {"7", "helper / camera / light gizmos"},
    {"F", "frame the model (orbit camera, into the uncovered viewport)"},
    {"Shift+F or .", "frame the selected node"},
    {"Ctrl+1 / Ctrl+3 / Ctrl+7", "camera front / side / top"},
    {"Ctrl+0", "reset the view (default angle, framed)"},
    {"T", "turntable (orbit automatically)"},
    {"U", "up axis: the file's own, or stored Z-up (ASE: Y-up)"},
    {"Y", "curves of the selected node"},
    {"J", "loop match of the clip (the worst bone marked in green)"},
    {"C", "cycle cameras: orbit, then each camera of the file"},
    {"V", "fly mode on / off"},
    {"W A S D / Q E", "fly: forward, left, back, right / down, up (Shift: faster)"},
    {"S or F12", "screenshot to MODEL-view-NNN.png (F12 also while flying)"},
    {"R", "reload the file (also automatic when it changes)"},
    {"O", "file browser"},
    {"Tab", "hide / show the panels"},
    {"H or F1", "this help"},
    {"Esc", "close help / leave fly mode"},
    {"Ctrl+Q", "quit"},
    {"Left click", "pick the bone / node under the cursor (mesh or skeleton)"},
    {"Left drag", "orbit (fly: look around)"},
    {"Shift+left or middle drag", "pan"},
    {"Right drag / wheel", "dolly"},
    {"Drop a file", "open it"},
};

const char* mode_name(anim::PlayMode m) {
  switch (m) {
    case anim::PlayMode::kLoop: return "loop";
    case anim::PlayMode::kOnce: return "once";
    case anim::PlayMode::kPingPong: return "ping-pong";
  }
  return "?";
}

void matrix_table(const char* id, const Mat4& m) {
  // Row-vector layout of docs/cli.md: row i = m[i].
  if (ImGui::BeginTable(id, 4, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) {
    for (int r = 0; r < 4; ++r) {
      ImGui::TableNextRow();
      for (int c = 0; c < 4; ++c) {
        ImGui::TableSetColumnIndex(c);
        ImGui::Text("%.3f", static_cast<double>(m[r][c]));
      }
    }
    ImGui::EndTable();
  }
}

bool has_model_extension(const std::filesystem::path& p) {
  const std::string e = to_lower_ascii(p.extension().string());
  return e == ".ase" || e == ".x" || e == ".gltf" || e == ".glb" || e == ".json";  // .json: character files
}

}  // namespace

void Viewer::draw_ui() {
  ui_menu();
  if (show_panels_) {
    ui_scene_panel();
    if (character_) {
      const ToolFrame f = tool_frame();
      character_->ui_panel(f);
      character_->ui_timeline(f, now_s_ < status_until_s_ ? status_ : std::string());
    } else {
      ui_timeline();
    }
  }
  ui_unsaved_prompt();
  if (character_) {
    note(character_->take_message());
  }
  follow_character_path();
  update_title();
  ui_curves();
  ui_loop_match();
  ui_stats();
  if (load_failed_) {
    // A failed load is the one thing on screen: centred, with the reasons.
    const ImVec2 ds = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.4f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(ds.x - 40.f, 640.f), 0.f), ImGuiCond_Always);
    ImGui::Begin("Cannot load the file", nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings);
    ImGui::TextWrapped("%s", printable(path_).c_str());
    ImGui::Separator();
    ui_diagnostics();
    ImGui::Separator();
    ImGui::TextWrapped("Fix the file (it reloads when it changes), drop another file on the window, or press O to "
                       "browse.");
    ImGui::End();
  }
  if (show_browser_) ui_file_browser();
  if (show_help_) ui_help();
}

void Viewer::ui_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "O")) show_browser_ = true;
    ui_recent_menu();
    if (ImGui::MenuItem("New character from this model", "Ctrl+Shift+N", false, model_ && !character_)) new_character();
    if (ImGui::MenuItem("Reload", "R", false, !path_.empty())) request_open(path_);
    if (ImGui::MenuItem("Screenshot", "S")) want_screenshot_ = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) glfwSetWindowShouldClose(ctx_->window(), GLFW_TRUE);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    ImGui::MenuItem("Grid", "G", &overlays_.grid);
    ImGui::MenuItem("World axes", "X", &overlays_.axes);
    ImGui::MenuItem("Wireframe", "W", &overlays_.wireframe);
    ImGui::MenuItem("Shaded", "Shift+W", &shaded_);
    ImGui::MenuItem("Skeleton", "B", &overlays_.skeleton);
    ImGui::MenuItem("Bone weights (selected joint)", "K", &show_weights_);
    ImGui::MenuItem("Bounds", "5", &overlays_.bounds);
    ImGui::MenuItem("Normals", "N", &overlays_.normals);
    ImGui::MenuItem("Gizmos", "7", &overlays_.gizmos);
    ui_view_menu_items();
    ImGui::Separator();
    ImGui::MenuItem("Panels", "Tab", &show_panels_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Camera")) {
    if (ImGui::MenuItem("Orbit", nullptr, camera_mode_ == CameraMode::kOrbit)) camera_mode_ = CameraMode::kOrbit;
    if (ImGui::MenuItem("Fly", "V", camera_mode_ == CameraMode::kFly)) camera_mode_ = CameraMode::kFly;
    if (model_) {
      for (std::int32_t n : model_->cameras) {
        const std::string name = printable(model_->scene->nodes[static_cast<std::size_t>(n)].name);
        if (ImGui::MenuItem(name.c_str(), nullptr, camera_mode_ == CameraMode::kFile && file_camera_ == n)) {
          camera_mode_ = CameraMode::kFile;
          file_camera_ = n;
        }
      }
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Frame model", "F")) frame_model();
    ui_camera_menu_items();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keys and mouse", "H", show_help_)) show_help_ = !show_help_;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void Viewer::ui_scene_panel() {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0.f, top), ImGuiCond_Always);
  // Resizable in width only (its right edge); framing follows the width.
  const float height = std::max(100.f, ds.y - top - kTimelineHeight);
  ImGui::SetNextWindowSize(ImVec2(kScenePanelWidth, height), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(180.f, height), ImVec2(std::max(180.f, ds.x * 0.6f), height));
  ImGui::SetNextWindowBgAlpha(0.88f);
  ImGui::Begin("Scene", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  scene_panel_width_ = ImGui::GetWindowWidth();
  if (ImGui::CollapsingHeader("Scene info", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!model_) {
      ImGui::TextWrapped("%s", path_.empty() ? "No file. Drop an .ase or .x file here or press O."
                                            : "Nothing loaded (see Diagnostics).");
    } else {
      const Scene& sc = *model_->scene;
      ImGui::TextWrapped("%s", printable(path_).c_str());
      ImGui::Text("format %s, axes gl (right-handed, Y up)", sc.format == SourceFormat::kAse ? "ASE" : sc.format == SourceFormat::kX ? "X" : "glTF");
      ImGui::Text("%zu nodes, %zu meshes, %" PRIu64 " triangles", sc.nodes.size(), sc.meshes.size(),
                  model_->triangles);
      ImGui::Text("%zu materials, %zu cameras, %zu lights", sc.materials.size(), sc.cameras.size(), sc.lights.size());
      ImGui::Text("frames %d..%d at %g fps", sc.time.first_frame, sc.time.last_frame, sc.time.frames_per_second);
      const Bounds& b = model_->bounds;
      if (!b.empty()) {
        const Vec3 s = b.max - b.min;
        ImGui::Text("size %.3g x %.3g x %.3g", static_cast<double>(s.x), static_cast<double>(s.y),
                    static_cast<double>(s.z));
      }
    }
  }
  if (model_ && ImGui::CollapsingHeader("Nodes", ImGuiTreeNodeFlags_DefaultOpen) && !ui_node_filter()) {
    // Deep rigs (tiny.x's fingers are 12 levels down): a narrow indent, and a
    // horizontal scrollbar instead of cutting names off.
    ImGui::PushStyleVar(ImGuiStyleVar_IndentSpacing, 10.f);
    ImGui::BeginChild("##tree", ImVec2(0.f, std::max(120.f, ImGui::GetContentRegionAvail().y * 0.55f)), true,
                      ImGuiWindowFlags_HorizontalScrollbar);
    tree_rows_.clear();
    for (std::int32_t r : model_->scene->roots) ui_node_tree(r);
    scroll_to_selected_ = false;
    ImGui::EndChild();
    ImGui::PopStyleVar();
  }
  if (model_ && overlays_.selected != kNone && ImGui::CollapsingHeader("Selected node", ImGuiTreeNodeFlags_DefaultOpen)) {
    ui_node_details();
  }
  if (model_ && ImGui::CollapsingHeader("Materials")) ui_materials();
  ui_crowd();
  if (model_ && model_->scene->animation.clips.size() > 1 &&
      ImGui::CollapsingHeader("Clips", ImGuiTreeNodeFlags_DefaultOpen)) {
    const auto& clips = model_->scene->animation.clips;
    for (std::size_t i = 0; i < clips.size(); ++i) {
      const std::string label = fmt::format("{}  ({:.2f}s..{:.2f}s)##clip{}",
                                            clips[i].name.empty() ? "(unnamed)" : printable(clips[i].name),
                                            clips[i].start_s, clips[i].end_s, i);
      if (ImGui::Selectable(label.c_str(), model_->clip_index == i)) select_clip(i);
    }
  }
  const bool any_diag = !diags_.entries().empty();
  if (ImGui::CollapsingHeader(fmt::format("Diagnostics ({} errors, {} warnings)###diag", diags_.error_count(),
                                          diags_.warning_count())
                                  .c_str(),
                              any_diag ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
    ui_diagnostics();
  }
  ImGui::End();
}

void Viewer::ui_node_tree(std::int32_t node) {
  const Scene& sc = *model_->scene;
  if (node < 0 || static_cast<std::size_t>(node) >= sc.nodes.size()) return;
  const Node& n = sc.nodes[static_cast<std::size_t>(node)];
  // Children are found by scanning: node trees in these files are small, and
  // the Scene does not keep child lists.
  bool leaf = true;
  for (const Node& c : sc.nodes) {
    if (c.parent == node) {
      leaf = false;
      break;
    }
  }
  ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen;
  if (leaf) flags |= ImGuiTreeNodeFlags_Leaf;
  if (overlays_.selected == node) flags |= ImGuiTreeNodeFlags_Selected;
  const bool animated = model_->model->bindings().track_of_node(static_cast<std::size_t>(node)) >= 0;
  const std::string label = fmt::format("{} [{}]{}##n{}", printable(n.name), to_string(n.kind),
                                        animated ? " *" : "", node);
  if (character_) character_->ui_mask_ticks(node);  // with a mask selected: its include / exclude ticks
  const bool open = ImGui::TreeNodeEx(label.c_str(), flags);
  const ImVec2 r0 = ImGui::GetItemRectMin(), r1 = ImGui::GetItemRectMax();
  tree_rows_.emplace_back(n.name, ImVec4(r0.x, r0.y, r1.x, r1.y));
  if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) overlays_.selected = overlays_.selected == node ? kNone : node;
  if (scroll_to_selected_ && overlays_.selected == node) ImGui::SetScrollHereY(0.3f);
  if (open) {
    for (std::size_t i = 0; i < sc.nodes.size(); ++i) {
      if (sc.nodes[i].parent == node) ui_node_tree(static_cast<std::int32_t>(i));
    }
    ImGui::TreePop();
  }
}

void Viewer::ui_node_details() {
  const Scene& sc = *model_->scene;
  const auto i = static_cast<std::size_t>(overlays_.selected);
  if (i >= sc.nodes.size()) return;
  const Node& n = sc.nodes[i];
  ImGui::Text("%s (%s)%s", printable(n.name).c_str(), to_string(n.kind), n.mirrored ? ", mirrored" : "");
  ImGui::Text("parent: %s", n.parent == kNone ? "none" : printable(sc.nodes[static_cast<std::size_t>(n.parent)].name).c_str());
  const std::int32_t track = model_->model->bindings().track_of_node(i);
  const Clip* clip = model_->model->clip();
  if (track >= 0 && clip && static_cast<std::size_t>(track) < clip->tracks.size()) {
    const auto& t = clip->tracks[static_cast<std::size_t>(track)];
    ImGui::Text("keys: %zu position, %zu rotation, %zu scale", t.position.times_s.size(), t.rotation.times_s.size(),
                t.scale.times_s.size());
  } else {
    ImGui::TextUnformatted("tracks: none (static)");
  }
  if (n.mesh != kNone) {
    const Mesh& m = sc.meshes[static_cast<std::size_t>(n.mesh)];
    ImGui::Text("mesh: %zu vertices, %zu triangles%s", m.positions.size(), m.indices.size() / 3,
                m.snapshots.empty() ? "" : ", vertex animation");
  }
  if (!sc.skins.empty()) {
    ImGui::Checkbox("show this joint's bone weights (K)", &show_weights_);
  }
  ImGui::TextUnformatted("local (now):");
  matrix_table("local", model_->instance->locals()[i]);
  ImGui::TextUnformatted("world (now):");
  matrix_table("world", model_->instance->worlds()[i]);
}

void Viewer::ui_materials() {
  const Scene& sc = *model_->scene;
  for (std::size_t i = 0; i < sc.materials.size(); ++i) {
    const Material& m = sc.materials[i];
    const std::string label = fmt::format("{}{}##m{}", m.parent != kNone ? "  " : "", printable(m.name), i);
    if (!ImGui::TreeNode(label.c_str())) continue;
    ImGui::Text("class %s%s", printable(m.material_class).c_str(), m.two_sided ? ", two-sided" : "");
    ImGui::ColorButton("diffuse", ImVec4(m.diffuse.x, m.diffuse.y, m.diffuse.z, 1.f));
    ImGui::SameLine();
    ImGui::Text("diffuse  opacity %.2f  shine %.2f", static_cast<double>(m.opacity), static_cast<double>(m.shine));
    for (const TextureMap& map : m.maps) {
      ImGui::Text("%s: %s", to_string(map.kind), printable(map.path).c_str());
      if (map.resolved.empty()) {
        ImGui::TextColored(ImVec4(1.f, 0.6f, 0.3f, 1.f), "  not found (checker used)");
        continue;
      }
      ImGui::TextWrapped("  -> %s", printable(map.resolved).c_str());
      if (const Thumb* t = thumbnail(map.resolved)) {
        if (t->texture) {
          const float s = 96.f / static_cast<float>(std::max(t->width, t->height));
          ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(t->texture)),
                       ImVec2(static_cast<float>(t->width) * s, static_cast<float>(t->height) * s));
          ImGui::SameLine();
          ImGui::Text("%dx%d", t->width, t->height);
        } else {
          ImGui::TextColored(ImVec4(1.f, 0.6f, 0.3f, 1.f), "  cannot decode: %s", t->error.c_str());
        }
      }
    }
    ImGui::TreePop();
  }
}

void Viewer::ui_diagnostics() {
  if (diags_.entries().empty()) {
    ImGui::TextUnformatted("none");
    return;
  }
  for (const Diagnostic& d : diags_.entries()) {
    const ImVec4 col = d.severity == Severity::kError ? ImVec4(1.f, 0.45f, 0.4f, 1.f) : ImVec4(1.f, 0.8f, 0.4f, 1.f);
    ImGui::PushStyleColor(ImGuiCol_Text, col);
    ImGui::TextWrapped("%s", format(d).c_str());
    ImGui::PopStyleColor();
  }
  if (diags_.suppressed() != 0) ImGui::Text("%zu more not shown", diags_.suppressed());
}

void Viewer::ui_timeline() {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0.f, ds.y - kTimelineHeight), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(ds.x, kTimelineHeight), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.88f);
  ImGui::Begin("Timeline", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar);
  if (!model_) {
    ImGui::TextUnformatted("no animation");
  } else {
    anim::Clock& c = model_->instance->clock();
    const double fps = model_->scene->time.frames_per_second > 0 ? model_->scene->time.frames_per_second : 30.0;
    if (ImGui::Button(c.playing() ? "Pause" : "Play", ImVec2(60.f, 0.f))) {
      if (c.playing()) c.pause(); else c.play();
    }
    ImGui::SameLine();
    if (ImGui::ArrowButton("##back", ImGuiDir_Left)) {
      c.pause();
      c.step_frames(-1.0);
      model_->instance->update_pose();
    }
    ImGui::SameLine();
    if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) {
      c.pause();
      c.step_frames(1.0);
      model_->instance->update_pose();
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110.f);
    int mode = static_cast<int>(play_mode_);
    if (ImGui::Combo("##mode", &mode, "loop\0once\0ping-pong\0")) {
      play_mode_ = static_cast<anim::PlayMode>(mode);
      c.set_mode(play_mode_);
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(140.f);
    float speed = static_cast<float>(speed_);
    if (ImGui::SliderFloat("speed", &speed, -4.f, 4.f, "%.2fx")) {
      speed_ = speed;
      c.set_speed(speed_);
    }
    ImGui::SameLine();
    const double t = c.time_s();
    ImGui::Text("frame %.1f  time %.3fs  (%.2f..%.2fs, %s)", t * fps, t, c.start_s(), c.end_s(),
                mode_name(c.mode()));
    float frame = static_cast<float>(t * fps);
    ImGui::SetNextItemWidth(-1.f);
    if (ImGui::SliderFloat("##scrub", &frame, static_cast<float>(c.start_s() * fps),
                           static_cast<float>(c.end_s() * fps), "frame %.1f")) {
      c.pause();
      c.seek(static_cast<double>(frame) / fps);
      model_->instance->update_pose();
    }
  }
  if (!status_.empty() && now_s_ < status_until_s_) {
    ImGui::TextUnformatted(status_.c_str());
  } else {
    ImGui::TextDisabled("H: help   O: open   drag: orbit   wheel: dolly");
  }
  ImGui::End();
}

void Viewer::ui_stats() {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x - 10.f, ImGui::GetFrameHeight() + 10.f), ImGuiCond_Always, ImVec2(1.f, 0.f));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##stats", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  const char* cam = camera_mode_ == CameraMode::kOrbit ? "orbit" : camera_mode_ == CameraMode::kFly ? "fly" : "file";
  ImGui::Text("%.0f FPS  %.2f ms  %u draw calls  %" PRIu64 " triangles  camera: %s", fps_, frame_ms_,
              stats_.draw_calls, stats_.triangles, cam);
  ImGui::End();
}

void Viewer::ui_file_browser() {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x - 20.f, ImGui::GetFrameHeight() + 50.f), ImGuiCond_Appearing, ImVec2(1.f, 0.f));
  ImGui::SetNextWindowSize(ImVec2(380.f, std::max(200.f, ds.y * 0.5f)), ImGuiCond_Appearing);
  if (!ImGui::Begin("Open file", &show_browser_)) {
    ImGui::End();
    return;
  }
  ImGui::TextWrapped("%s", printable(browser_dir_.string()).c_str());
  // The code page of the next file's names (docs/encodings.md); empty: detected.
  if (encoding_field_[0] == '\0' && !opt_.encoding.empty())
    opt_.encoding.copy(encoding_field_, sizeof encoding_field_ - 1);
  ImGui::SetNextItemWidth(120.f);
  if (ImGui::InputTextWithHint("Encoding", "detect", encoding_field_, sizeof encoding_field_))
    opt_.encoding = encoding_field_;
  ImGui::SameLine();
  ImGui::TextDisabled(opt_.encoding.empty() || text::is_known_encoding(opt_.encoding) ? "" : "unknown: detected");
  ImGui::Separator();
  std::vector<std::filesystem::path> dirs, files;
  std::error_code ec;
  // Listing a folder may fail (permissions, removed): show what is readable.
  for (std::filesystem::directory_iterator it(browser_dir_, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (it->is_directory(e2)) {
      if (it->path().filename().string().rfind('.', 0) != 0) dirs.push_back(it->path());
    } else if (has_model_extension(it->path())) {
      files.push_back(it->path());
    }
  }
  if (ec) ImGui::TextColored(ImVec4(1.f, 0.5f, 0.4f, 1.f), "%s", ec.message().c_str());
  std::sort(dirs.begin(), dirs.end());
  std::sort(files.begin(), files.end());
  ImGui::BeginChild("##entries");
  browser_rows_.clear();
  if (browser_dir_.has_parent_path() && browser_dir_ != browser_dir_.root_path() && ImGui::Selectable("[..]")) {
    browser_dir_ = browser_dir_.parent_path();
  }
  for (const auto& d : dirs) {
    if (ImGui::Selectable(("[" + printable(d.filename().string()) + "]").c_str())) browser_dir_ = d;
  }
  for (const auto& f : files) {
    const bool current = !path_.empty() && std::filesystem::equivalent(f, path_, ec);
    if (ImGui::Selectable(printable(f.filename().string()).c_str(), current)) pending_open_ = f.string();
    browser_rows_.emplace_back(f.filename().string(), ImVec4(ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y,
                                                             ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y));
  }
  if (dirs.empty() && files.empty()) ImGui::TextDisabled("no .ase or .x files here");
  ImGui::EndChild();
  ImGui::End();
}

void Viewer::ui_help() {
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.94f);
  ImGui::Begin("Keys and mouse (H to close)", &show_help_,
               ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const Binding& b : kBindings) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(b.keys);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(b.what);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace asekit::view
