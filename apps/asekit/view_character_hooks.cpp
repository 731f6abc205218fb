// The viewer's side of the character tool (view_character.h): opening with the
// unsaved-changes prompt, "New character", the title's dirty marker and the
// recent-files list.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "asekit/core/file.h"
#include "view_app.h"

namespace asekit::view {

namespace fs = std::filesystem;

std::string recent_files_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return (fs::path(xdg) / "asekit" / "recent.json").string();
  const char* home = std::getenv("HOME");
  if (home && *home) return (fs::path(home) / ".config" / "asekit" / "recent.json").string();
  return {};
}

std::vector<std::string> read_recent_files(const std::string& path) {
  std::vector<std::string> out;
  std::string bytes, err;
  if (path.empty() || !read_file(path, bytes, &err)) return out;
  const nlohmann::json j = nlohmann::json::parse(bytes, nullptr, false);
  if (!j.is_array()) return out;
  for (const auto& x : j) {
    if (x.is_string() && out.size() < kRecentMax) out.push_back(x.get<std::string>());
  }
  return out;
}

bool add_recent_file(const std::string& path, const std::string& file, std::vector<std::string>& list,
                     std::string* error) {
  std::error_code ec;
  const std::string abs = fs::absolute(file, ec).lexically_normal().string();
  std::erase(list, abs);
  list.insert(list.begin(), abs);
  if (list.size() > kRecentMax) list.resize(kRecentMax);
  if (path.empty()) return true;
  fs::create_directories(fs::path(path).parent_path(), ec);
  return write_file_atomic(path, nlohmann::json(list).dump(2) + "\n", error);
}

ToolFrame Viewer::tool_frame() const {
  ToolFrame f;
  f.selected = overlays_.selected;
  int ww = 1, wh = 1;
  if (ctx_) glfwGetWindowSize(ctx_->window(), &ww, &wh);
  f.width = static_cast<float>(std::max(1, ww));
  f.height = static_cast<float>(std::max(1, wh));
  f.camera = current_camera(f.width / f.height);
  f.timeline_height = kTimelineHeight;
  return f;
}

void Viewer::start_character(bool same_file, double time_s, bool playing) {
  CharacterTool& c = *character_;
  if (!same_file && !opt_.clip.empty()) {
    const std::int32_t i = c.document().find_clip(opt_.clip);
    if (i >= 0) c.select_clip(static_cast<std::size_t>(i));
  }
  // --frame is on the character clip's own timeline, as for `render` and `sample`.
  if (!same_file && opt_.frame) time_s = *opt_.frame / c.fps();
  if (time_s != 0.0 || !playing) c.seek(time_s);
  c.set_playing(playing);
}

void Viewer::request_open(const std::string& path) {
  if (character_ && character_->dirty()) {
    prompt_open_ = path;
    return;
  }
  open(path);
}

bool Viewer::confirm_close() {
  if (close_confirmed_ || !character_ || !character_->dirty()) return true;
  prompt_close_ = true;
  return false;
}

void Viewer::ui_unsaved_prompt() {
  if (!character_ || (!prompt_close_ && prompt_open_.empty())) return;
  const auto choice = character_->ui_prompt(prompt_close_ ? "close the window" : "open another file");
  if (choice == CharacterTool::Prompt::kNone) return;
  const bool go = choice != CharacterTool::Prompt::kCancel;
  if (prompt_close_ && go) {
    close_confirmed_ = true;
    glfwSetWindowShouldClose(ctx_->window(), GLFW_TRUE);
  }
  if (!prompt_open_.empty() && go) pending_open_ = prompt_open_;
  prompt_close_ = false;
  prompt_open_.clear();
  if (choice == CharacterTool::Prompt::kDiscard && !pending_open_.empty()) character_.reset();
}

void Viewer::new_character() {
  if (!model_ || character_) {
    status(character_ ? "a character is open already" : "open a model first");
    return;
  }
  // NAME.character.json next to the model (NAME_2... when taken), as `character init -o` writes it.
  const fs::path model(path_);
  fs::path out;
  std::error_code ec;
  for (int n = 1; out.empty() || fs::exists(out, ec); ++n) {
    const std::string stem = model.stem().string() + (n > 1 ? "_" + std::to_string(n) : std::string());
    out = model.parent_path() / (stem + ".character.json");
  }
  const character::Character c = character::init_character(*model_->scene, model.filename().string());
  std::string err;
  if (!character::save_character(out.string(), c, &err)) {
    report(Severity::kError, out.string(), "cli.write", "cannot write: " + err);
    return;
  }
  open(out.string());
}

void Viewer::follow_character_path() {
  if (!character_ || character_->path() == path_) return;
  path_ = character_->path();
  file_watch_.take(path_);
  remember_recent(path_);
}

void Viewer::update_title() {
  if (!ctx_) return;
  std::string t = "asekit view";
  if (!path_.empty()) t += " - " + printable(fs::path(path_).filename().string());
  if (character_ && character_->dirty()) t += " *";
  if (t == title_) return;
  title_ = t;
  glfwSetWindowTitle(ctx_->window(), t.c_str());
}

void Viewer::remember_recent(const std::string& path) {
  const std::string file = recent_files_path();
  if (recent_.empty()) recent_ = read_recent_files(file);
  std::string err;
  if (!add_recent_file(file, path, recent_, &err)) report(Severity::kWarning, file, "cli.write", err);
}

void Viewer::ui_recent_menu() {
  if (recent_.empty()) recent_ = read_recent_files(recent_files_path());
  if (!ImGui::BeginMenu("Open recent", !recent_.empty())) return;
  for (const std::string& r : recent_) {
    if (ImGui::MenuItem(printable(r).c_str())) pending_open_ = r;
  }
  ImGui::EndMenu();
}

}  // namespace asekit::view
