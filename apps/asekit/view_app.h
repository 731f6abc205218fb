// The interactive viewer behind `asekit view` (docs/viewer.md): a GLFW window
// (asekit/render/glfw_context.h), the renderer of asekit/render, the animation
// Instance of asekit/anim/model.h, and Dear ImGui panels over it.
//
// Split by concern: view_app.cpp (loading, the frame loop, cameras,
// screenshots), view_input.cpp (keys, mouse, the --script key injection),
// view_panels.cpp (the ImGui windows). All of it runs on the main thread.
// Bad input is shown in the Diagnostics panel; nothing here throws past
// run_viewer().
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>
#include <nlohmann/json.hpp>

#include "asekit/anim/animator.h"
#include "asekit/anim/crowd.h"
#include "asekit/anim/model.h"
#include "asekit/core/diagnostics.h"
#include "asekit/render/camera.h"
#include "asekit/render/glfw_context.h"
#include "asekit/render/renderer.h"
#include "view_character.h"

namespace asekit::view {

struct ViewerOptions {
  std::string path;                     // empty: start without a model
  std::vector<std::string> texture_dirs;
  std::string encoding;                 // --encoding / the open dialog's field; empty: detected
  std::string up;                       // --up y|z (cli_common.h); empty: the format's own
  std::optional<double> frame;          // start paused at this frame
  std::string clip;                     // empty: the first
  std::string select;                   // node selected at start (by name)
  std::string screenshot;               // with exit_after_frames: save the window here, then exit
  int exit_after_frames = 0;            // 0: run until the window is closed
  std::string script;                   // keys injected one per frame ("W,G,space", docs/viewer.md)
  std::string state_json;               // on exit, write the viewer's state here (tests)
  int width = 1280, height = 720;
  int crowd = 1;                        // instances shown (the Crowd field, view_crowd.cpp), 1..kMaxCrowd
};

inline constexpr int kMaxCrowd = 400;

// Exit codes (docs/viewer.md): 0; 1 when no window can be opened, the
// screenshot cannot be written, or FILE does not exist in automated mode.
int run_viewer(const ViewerOptions& options);

// One key as the script and the GLFW callback deliver it.
struct KeyEvent {
  int key = 0;   // GLFW_KEY_*
  int mods = 0;  // GLFW_MOD_*
};
// Parses "W,G,space,shift+left,wait" (case-insensitive names); false with a
// message naming the bad token.
bool parse_key_script(const std::string& script, std::vector<KeyEvent>& out, std::string* error);

// Panel sizes (screen coordinates), which framing leaves free. The Scene
// panel starts at kScenePanelWidth and can be resized.
inline constexpr float kScenePanelWidth = 330.f;
inline constexpr float kTimelineHeight = 96.f;

enum class CameraMode { kOrbit, kFly, kFile };

class Viewer {
 public:
  explicit Viewer(ViewerOptions options) : opt_(std::move(options)), crowd_count_(opt_.crowd) {}
  ~Viewer();
  int run();

  // Input (view_input.cpp); public for the GLFW callbacks.
  void on_key(const KeyEvent& e);
  void on_mouse_button(int button, int action, int mods);
  void on_cursor(double x, double y);
  void on_scroll(double dy);
  void on_drop(const std::string& path);

 private:
  struct Loaded;    // a model and everything built from it
  struct Crowd;     // the instances the Crowd field asks for
  struct Thumb {    // material map thumbnail (viewer-owned GL texture)
    std::string path;
    std::uint32_t texture = 0;
    int width = 0, height = 0;
    std::string error;
  };

  // view_app.cpp
  bool init_window(std::string* error);
  void shutdown();
  void open(const std::string& path);   // replaces the model; errors go to the panel
  void reload();
  void poll_file_change();
  void select_clip(std::size_t index);
  void frame_model();
  void cycle_camera();
  render::ViewCamera current_camera(float aspect) const;
  void advance(double dt_s);
  void draw_frame();
  bool save_screenshot(const std::string& path);
  std::string next_screenshot_name() const;
  void write_state_json(const std::string& path) const;
  const Thumb* thumbnail(const std::string& path);
  void free_thumbnails();
  // Information (opened, picked, saved): the status bar, and stdout as "asekit view: ...".
  void status(std::string message);
  // After "Save as" the character's new file is the viewer's file: the title,
  // reload (R) and the recent-files list follow it.
  void follow_character_path();
  // A problem: the status bar, the Diagnostics panel, and stderr in the form of
  // every command (docs/cli.md "Messages"): `PATH: error: MESSAGE [CODE]`, or
  // `asekit: warning: MESSAGE` when no file is at fault (a missing font).
  void report(Severity severity, const std::string& path, const char* code, const std::string& message);
  void note(const StatusNote& n);  // a character tool's message: status() or, for a problem, its diagnostic

  // view_input.cpp
  void fly_move(double dt_s);

  // Characters (view_character.h): hooks of the character tool.
  ToolFrame tool_frame() const;
  void request_open(const std::string& path);  // asks first when a character has unsaved edits
  bool confirm_close();                        // false: asking first
  void ui_unsaved_prompt();
  void new_character();                        // from the open model, like `character init`
  void update_title();
  void start_character(bool same_file, double time_s, bool playing);
  void remember_recent(const std::string& path);
  void ui_recent_menu();

  // view_fonts.cpp: merges a CJK font with the glyphs the file uses (between frames).
  void update_fonts();

  // view_crowd.cpp: the Crowd field, and the crowd's draws for this frame (empty: one model).
  void ui_crowd();
  std::span<const render::DrawInstance> crowd_draws();
  // view_inspect.cpp: framing into the free viewport, picking, camera
  // presets, turntable, the up axis, the curves and loop-match panels.
  render::ScreenRect free_viewport() const;  // window coordinates the panels leave uncovered
  void request_frame(std::int32_t node = kNone);  // frame the model (or a node) once the panels are laid out
  void apply_frame_request();
  void pick_at(double x, double y);
  void camera_preset(int preset);             // 0 front, 1 side, 2 top, 3 reset (the default view)
  void toggle_up_axis();
  void turntable(double dt_s);
  void ui_curves();
  void sample_source_curve(const Clip& clip, std::int32_t node);
  void ui_loop_match();
  bool ui_node_filter();                      // the filter box; true (and the flat match list drawn) when it has text
  bool inspect_key(const KeyEvent& e);        // the inspection keys; true when the key was one of them
  void ui_view_menu_items();
  void ui_camera_menu_items();
  void inspect_state_json(nlohmann::json& j) const;
  void curves_state_json(nlohmann::json& j) const;
  void inspect_overlay_lines(render::FrameSettings& fs) const;  // the loop-match worst bone marker

  // view_panels.cpp
  void draw_ui();
  void ui_menu();
  void ui_scene_panel();
  void ui_node_tree(std::int32_t node);
  void ui_node_details();
  void ui_materials();
  void ui_timeline();
  void ui_file_browser();
  void ui_stats();
  void ui_help();
  void ui_diagnostics();

  ViewerOptions opt_;
  std::unique_ptr<render::WindowContext> ctx_;
  std::unique_ptr<render::Renderer> renderer_;
  bool imgui_ready_ = false;
  std::vector<ImWchar> glyph_ranges_;  // what the atlas holds beyond the default font (ImGui keeps a pointer)
  bool font_warned_ = false;           // the missing-font warning is given once
  bool fonts_dirty_ = true;            // a file was opened or a message shown since update_fonts()
  char encoding_field_[32] = {};       // the open dialog's encoding field

  std::unique_ptr<Loaded> model_;      // null when nothing is loaded
  std::unique_ptr<Crowd> crowd_;       // null unless crowd_count_ > 1 and a model is loaded
  int crowd_count_ = 1;
  std::unique_ptr<CharacterTool> character_;  // when the file is a character (model_ is its model)
  std::string prompt_open_;            // waiting for the unsaved-changes prompt: open this
  bool prompt_close_ = false, close_confirmed_ = false;
  std::string title_;                  // the window's, with "*" for unsaved edits
  std::vector<std::string> recent_;     // most recent first (recent_files_path())
  std::string path_;                   // what open() was last given
  Diagnostics diags_;                  // of the last open() (load + GPU upload)
  bool load_failed_ = false;
  FileWatch file_watch_;               // of path_ (a model; a character watches its own file)
  double next_poll_s_ = 0.0;
  double next_state_s_ = 0.0;          // interactive --state-json: next rewrite
  std::vector<Thumb> thumbs_;

  render::Overlays overlays_;
  bool shaded_ = true;
  bool show_weights_ = false;  // colour skinned meshes by the selected joint's weights (K)
  CameraMode camera_mode_ = CameraMode::kOrbit;
  std::int32_t file_camera_ = kNone;   // node index in kFile mode
  render::OrbitCamera orbit_;
  anim::PlayMode play_mode_ = anim::PlayMode::kLoop;
  double speed_ = 1.0;

  // Mouse drag state.
  bool dragging_orbit_ = false, dragging_pan_ = false, dragging_dolly_ = false;
  double mouse_x_ = 0, mouse_y_ = 0;

  bool show_help_ = false, show_browser_ = false, show_panels_ = true;
  std::filesystem::path browser_dir_;
  std::string status_;
  double status_until_s_ = 0.0;

  // Stats.
  double fps_ = 0.0, frame_ms_ = 0.0;
  render::FrameStats stats_;
  std::uint64_t frames_drawn_ = 0;
  double now_s_ = 0.0;

  // Inspection (view_inspect.cpp).
  float scene_panel_width_ = kScenePanelWidth;  // as the user resized it (last frame)
  float curves_height_ = 0.f;                    // the curves panel's height when open (above the timeline)
  bool frame_pending_ = false;
  std::int32_t frame_node_ = kNone;              // kNone: the whole model
  bool turntable_ = false;
  bool show_curves_ = false, show_loop_match_ = false;
  bool curves_quaternion_ = false;               // rotation as quaternion components instead of Euler angles
  bool curves_blended_ = false;                  // a character's preview: plot the blended result, not the source clip
  bool curves_showing_blended_ = false;          // what the curves panel drew last frame
  ImVec4 curves_blended_box_{};                  // the "blended result" choice's rect last frame, for tests
  std::vector<std::pair<std::string, ImVec4>> tree_rows_;  // the node tree's rows last frame (name, rect), for tests
  char node_filter_[64] = {};
  ImVec4 filter_box_{};
  std::vector<std::pair<std::string, ImVec4>> browser_rows_;  // the open dialog's file rows last frame, for tests                          // the filter field's rect (x0, y0, x1, y1) last frame, for tests
  std::size_t filter_matches_ = 0;
  Vec3 background_{0.20f, 0.22f, 0.25f};        // sRGB
  bool mouse_moved_ = false;                     // since the last left press (a click picks, a drag orbits)
  double press_x_ = 0, press_y_ = 0;
  bool scroll_to_selected_ = false;              // the tree scrolls to a node picked in the viewport
  // The selected node's local transform over the clip (curves panel), cached
  // until the node, clip or loaded scene changes.
  std::int32_t curve_node_ = kNone;
  std::size_t curve_clip_ = 0;
  const Scene* curve_scene_ = nullptr;
  std::vector<double> curve_times_;
  std::vector<Mat4> curve_locals_;
  std::size_t loop_clip_ = 0;                    // what loop_list_ was computed for
  const Scene* loop_scene_ = nullptr;
  std::vector<std::pair<std::int32_t, Vec2>> loop_list_;  // node, (position distance, rotation angle rad), worst first

  std::vector<KeyEvent> script_;
  std::size_t script_pos_ = 0;
  std::string pending_open_;           // from drag-and-drop / the browser, opened between frames
  bool want_screenshot_ = false;
  int exit_code_ = 0;
};

struct Viewer::Loaded {
  std::shared_ptr<const Scene> scene;
  std::shared_ptr<const anim::Model> model;
  std::unique_ptr<anim::Instance> instance;
  std::unique_ptr<render::SceneGpu> gpu;
  std::unique_ptr<render::InstanceGpu> dynamic;
  std::size_t clip_index = 0;
  Bounds bounds;                        // animated bounds of the clip
  std::vector<std::int32_t> cameras;    // camera nodes, file order
  std::uint64_t triangles = 0;
};

// N instances of the model on a grid, each an Animator on a staggered clock
// that follows the viewer's clock; rebuilt when the model, clip or count changes.
struct Viewer::Crowd {
  std::shared_ptr<const Scene> scene;   // the model it was built for
  std::size_t clip = 0;
  std::shared_ptr<const anim::ClipSet> set;
  std::vector<anim::Animator> animators;
  anim::CrowdUpdater updater;           // its worker pool, kept for the crowd's life
  std::vector<render::DrawInstance> draws;
  Bounds box;                           // every instance's animated bounds
  double last_time_s = 0.0;             // the viewer clock at the last update
};

}  // namespace asekit::view
