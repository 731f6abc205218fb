// The viewer's character tool (docs/viewer.md "Characters"): a character file
// open in `asekit view`, played with the runtime's anim::Animator, its
// attachments and hit volumes drawn on the pose, and panels that edit it
// through the library's commands (asekit/character/edit.h) with undo / redo.
//
// The tool owns the document being edited, its EditHistory and the document
// bound to its models (character::bind_character, rebound after every edit
// through a ModelCache, so the models load once). The Viewer keeps drawing the
// model Scene; the tool supplies the pose, the extra draws (attachments) and
// line overlays (hit volumes), the Character window, the character timeline
// and the edit keys. Saving is atomic (save_character). All of it runs on the
// main thread with the viewer's GL context current.
#pragma once

#include <imgui.h>

#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "asekit/core/diagnostics.h"

#include "asekit/anim/animator.h"
#include "asekit/character/edit.h"
#include "asekit/character/loaded.h"
#include "asekit/render/renderer.h"
#include "view_file_watch.h"

namespace asekit::view {

struct KeyEvent;

inline constexpr float kCharacterPanelWidth = 360.f;  // the Character window, at the right edge
inline constexpr float kGizmoAxisPx = 56.f;            // an axis handle seen side-on, in pixels

// Recently opened files (most recent first, at most kRecentMax): a JSON array of
// paths in $XDG_CONFIG_HOME/asekit/recent.json (default ~/.config/asekit/recent.json).
// Reading tolerates a missing or broken file (an empty list); writing is atomic.
inline constexpr std::size_t kRecentMax = 10;
std::string recent_files_path();  // empty when neither XDG_CONFIG_HOME nor HOME is set
std::vector<std::string> read_recent_files(const std::string& path);
bool add_recent_file(const std::string& path, const std::string& file, std::vector<std::string>& list,
                     std::string* error);

// What the tool needs from the viewer each frame.
struct ToolFrame {
  std::int32_t selected = -1;         // the selected model node (kNone: none)
  render::ViewCamera camera;          // the camera the frame is drawn with
  float width = 1.f, height = 1.f;    // window, screen coordinates
  float timeline_height = 96.f;       // the bottom panel the timeline fills
};

// A line for the viewer's status bar. A problem (a save or read that failed, a
// file that changed into something unreadable) carries its diagnostic too, which
// the viewer prints as every command prints its own (docs/cli.md "Messages").
struct StatusNote {
  std::string text;
  std::optional<Diagnostic> problem;
  bool empty() const { return text.empty(); }
};

class CharacterTool {
 public:
  // `loaded`: a bound character (cli::load_input with `cache`). `options`: how
  // its models were loaded (axes, search folders), reused with `cache` when
  // rebinding after edits, so the model Scene stays the one the viewer draws.
  CharacterTool(std::shared_ptr<const character::LoadedCharacter> loaded, character::LoadOptions options,
                std::shared_ptr<character::ModelCache> cache);
  ~CharacterTool();

  const character::LoadedCharacter& loaded() const { return *loaded_; }
  const character::Character& document() const { return doc_; }
  const std::string& path() const { return path_; }
  bool dirty() const { return history_.dirty(); }
  // A message for the status line since the last call (saved, cannot save, ...).
  StatusNote take_message() { return std::exchange(message_, {}); }

  // Playback: the current clip on the runtime's Animator (loop / one-shot and
  // speed of the clip), events fired into the panel's list.
  void update(double dt_s);
  void seek(double clip_time_s);          // pauses
  void step_frames(double frames);        // pauses; frames of the clip's source
  bool playing() const { return playing_; }
  void set_playing(bool playing) { playing_ = playing; }
  void select_clip(std::size_t clip);
  std::size_t clip() const { return clip_; }
  double time_s() const { return animator_->time_s(); }  // clip time
  double duration_s() const;
  double fps() const;                     // of the current clip's source
  std::span<const Mat4> worlds() const { return animator_->worlds(); }
  std::span<const Mat4> locals() const { return animator_->locals(); }

  // The runtime's local pose of `node` over the active preview (a layer, a
  // transition, or both), for the curves panel: `samples` times from 0 through
  // the playing clip (a layer) or through the crossfade's end (a transition),
  // in clip time of the playing clip ("from" with a transition), read as
  // `sample --layer / --transition --time` reads them. Each sample replays the
  // preview from its start on a scratch Animator (made once per bind). Null when
  // no preview is active or `node` is out of range; resampled only when the node,
  // the preview or the document changes, so drawing it allocates nothing.
  struct BlendedCurve {
    std::int32_t node = -1;
    std::string label;            // what is previewed, e.g. "layer spin on head, weight 1"
    std::vector<double> times_s;  // clip times
    std::vector<Mat4> locals;     // the node's local transform at each time, model axes
  };
  const BlendedCurve* blended_curve(std::int32_t node, std::size_t samples);
  const BlendedCurve& last_blended_curve() const { return curve_; }

  // A node tree row's include / exclude ticks for the mask selected in the Masks
  // panel (toggle_mask_node, undoable), drawn on the row's line before its label.
  // False (nothing drawn) when no mask is selected.
  bool ui_mask_ticks(std::int32_t node);

  // Drawing: attachments as instances posed on their bones (valid until the
  // next call), hit volumes as world-space lines.
  void add_draws(std::vector<render::DrawInstance>& out);
  void add_lines(std::vector<std::pair<Vec3, Vec3>>& out) const;

  // Panels: the Character window (right side, with the "changed on disk"
  // prompt) and the timeline (the bottom panel, replacing the model's).
  void ui_panel(const ToolFrame& f);
  void ui_timeline(const ToolFrame& f, const std::string& status);
  // The unsaved-changes prompt before `action` ("close", "open another file");
  // call every frame until it returns a choice. kSave has saved.
  enum class Prompt { kNone, kSave, kDiscard, kCancel };
  Prompt ui_prompt(const char* action);

  // Input. True when the tool used the event (the viewer then ignores it).
  bool on_key(const KeyEvent& e, const ToolFrame& f);
  bool on_mouse_button(int button, int action, int mods, double x, double y);
  bool on_cursor(double x, double y, const ToolFrame& f);

  bool save(std::string* error);                             // to path(), atomically
  // Into another folder the paths the document names are rewritten to name the
  // same files from there (character::rebase_paths); fails, saving nothing, when
  // one would leave the new folder.
  bool save_as(const std::string& path, std::string* error);
  // Polls the file's modification time (call twice a second). A change whose
  // content differs from the document reloads it when nothing is unsaved (the
  // history is cleared: it described the old file) and asks first otherwise;
  // the same content (e.g. our own save) keeps the history. Returns a message or empty.
  StatusNote poll_file();

  // The state for --state-json (tests): clip, time, dirty, history, marks, the transition
  // preview (its crossfade weight), the gizmo's handles (in `f`'s window), widget rectangles,
  // the pose's local transforms and the camera.
  nlohmann::json state_json(const ToolFrame& f) const;

 private:
  struct Gpu;  // GPU scenes of the attachments, by Scene
  enum class Target : std::uint8_t { kNone, kAttachment, kVolume };
  enum class TrackDrag : std::uint8_t { kNone, kSeek, kEvent, kRange };
  static constexpr std::size_t kFiredShown = 8;

  // Saves to `path` and leaves "saved ..." or the failure in message_.
  bool save_noting(const std::string& path);
  static StatusNote problem(const std::string& path, Severity severity, const char* code, std::string message);

  void edit(std::optional<character::Command> cmd);
  void undo();
  void redo();
  void rebind();
  void restart_animator(double time_s);
  void apply_layer(anim::Animator& a);
  // Plays `clip` on `a` from clip time `time_s` with the layer preview on it at the
  // same clip time (replayed from the start: a layer starts with its clip's clock).
  void start_at(anim::Animator& a, std::size_t clip, double time_s);
  bool layer_valid() const;       // the layer preview names a clip and a mask there are
  bool transition_valid() const;  // a transition preview is set, with clips there are
  void sample_blended();
  void start_transition_preview();
  double source_frame(double clip_time_s) const;
  double current_frame() const;                      // source frame of the playhead, to 1/1000
  std::pair<double, double> source_range() const;   // the current clip's source clip, in frames
  std::vector<std::string> source_names() const;
  std::string node_name(std::int32_t node) const;

  void new_clip_from_range();
  void add_event_here();
  void split_here();
  void attach(const std::string& model, std::int32_t bone);
  void add_hit_volume(character::Shape shape, std::int32_t bone);
  void take_external();

  void ui_file();
  void ui_external();
  void ui_clips();
  void ui_clip_details();
  void ui_events(const ToolFrame& f);
  void ui_event_details(const ToolFrame& f);
  void ui_masks(const ToolFrame& f);
  void ui_transitions();
  void ui_layer();
  bool clip_combo(const char* label, std::int32_t& v, bool none);  // -1 is "(none)" when `none`
  void ui_attachments(const ToolFrame& f);
  void ui_hit_volumes(const ToolFrame& f);
  void ui_track();
  void track_input(ImVec2 p0, float w, double lo, double hi);
  void draw_mask_overlay(const ToolFrame& f) const;
  // The Ctrl-drag handles on screen (see gizmo_lines).
  void draw_gizmo(const ToolFrame& f) const;
  // The handles of the selected attachment or hit volume in window pixels: its
  // origin, then the ends of the bone's X, Y and Z axes drawn from it (their
  // world length is kGizmoAxisPx at the origin's depth, so they foreshorten);
  // empty when nothing is selected or the origin is behind the eye.
  std::vector<Vec2> gizmo_points(const ToolFrame& f) const;
  void remember(const std::string& name);  // the item just drawn's rectangle, for --state-json
  void widgets_rect(const std::string& name, ImVec2 at, ImVec2 size);
  void coalesce_item();

  Target gizmo_target() const;
  std::optional<std::pair<Mat4, Vec3>> gizmo_frame() const;  // gizmo_target() must not be kNone
  void gizmo_drag(double dx, double dy, const ToolFrame& f);

  std::shared_ptr<const character::LoadedCharacter> loaded_;
  character::LoadOptions options_;
  std::shared_ptr<character::ModelCache> cache_;
  character::Character doc_;        // what is edited; loaded_ is bound from it
  character::EditHistory history_;
  Diagnostics diags_;               // of the last rebind
  std::string path_;
  FileWatch file_watch_;            // of path_
  std::optional<character::Character> external_;    // changed on disk, waiting for the user
  std::unique_ptr<anim::Animator> animator_;
  std::unique_ptr<Gpu> gpu_;
  StatusNote message_;

  std::size_t clip_ = 0;
  bool playing_ = true;
  std::optional<double> mark_in_, mark_out_;         // source frames of the range to cut a clip from
  std::int32_t event_ = -1, attachment_ = -1, volume_ = -1, mask_ = -1, transition_ = -1;
  Target gizmo_ = Target::kNone;                     // what the last selection was
  bool show_mask_ = true;
  struct Fired {
    std::string clip, name;
    double clip_time_s = 0.0;
  };
  std::vector<Fired> fired_;  // newest last, at most kFiredShown

  // "Clip A, then at time t a transition to B over d seconds", and a layer.
  struct Preview {
    bool transition = false, started = false;
    std::int32_t from = 0, to = 0;
    double at_s = 0.5, duration_s = 0.25, elapsed_s = 0.0;
    std::int32_t layer_clip = -1, layer_mask = -1;
    float layer_weight = 1.f;
  } preview_;
  std::vector<float> layer_weights_;  // the layer's mask, one weight per node (apply_layer)

  // What the blended curve was sampled for (blended_curve).
  struct CurveKey {
    const void* loaded = nullptr;
    std::int32_t node = -1, clip = 0, to = -1, layer_clip = -1, layer_mask = -1;
    std::size_t samples = 0;
    double at_s = 0.0, duration_s = 0.0;
    float layer_weight = 0.f;
    bool operator==(const CurveKey&) const = default;
  } curve_key_;
  BlendedCurve curve_;
  std::unique_ptr<anim::Animator> scratch_;  // replays the preview for curve_

  // Drags: the timeline, the gizmo (Ctrl + left: move, Ctrl + right: rotate).
  TrackDrag track_drag_ = TrackDrag::kNone;
  int gizmo_button_ = -1;
  double mouse_x_ = 0.0, mouse_y_ = 0.0;

  // Text fields, refilled when the selection changes.
  char name_field_[128] = {}, event_name_field_[128] = {}, mask_field_[128] = {};
  char model_field_[512] = {}, data_field_[512] = {}, save_as_field_[512] = {};
  std::int32_t name_clip_ = -1, edited_event_ = -1, name_clip_event_ = -1;
  bool want_save_as_ = false, prompt_open_ = false;
  std::vector<std::pair<std::string, std::array<float, 4>>> widgets_;
};

}  // namespace asekit::view
