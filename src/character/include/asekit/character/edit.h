// asekit/character/edit.h — every edit of a character document as a command
// with apply / undo, and the undo history the viewer keeps (docs/character.md).
//
//   character::EditHistory history;
//   if (auto cmd = character::set_clip_loop(doc, 0, false)) history.push(doc, std::move(*cmd));
//   history.undo(doc);   // doc is again exactly what it was: to_json() gives the same bytes
//   history.redo(doc);
//
// A Command is a list of steps; each step replaces, inserts or erases ONE element
// of one of the document's lists (a clip, an event of a clip, a mask, a
// transition, an attachment, a hit volume) and holds the element as it was and
// as it becomes. The elements carry their KeptKeys, so keys asekit does not
// know and the file's key order survive every edit and its undo: apply, then
// undo, gives a document equal to the first (operator==), whose to_json() is
// byte-identical. Commands that must keep the document consistent are several
// steps (renaming a clip renames it in the transitions that name it; deleting a
// clip deletes those transitions).
//
// The builders below look at the document and return the command, or nullopt
// when the edit is not possible (an index out of range, a split frame outside
// the clip, data that is not a JSON object) or would change nothing; they do
// not modify the document. A command applies only to the document it was built
// from (or one equal to it): the history keeps that true.
//
// Units as in character.h: frames on the clip's source timeline, seconds,
// degrees, the model's own lengths. Positions (Character::positions) describe
// the parsed file and are not updated by edits.
// Thread safety: plain values; a document and its history belong to one thread.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "asekit/character/character.h"
#include "asekit/scene/scene.h"

namespace asekit::character {

// One element of one list: where, what it was (absent: the step inserts it) and
// what it becomes (absent: the step erases it).
struct EditStep {
  using Value = std::variant<Clip, Event, Mask, Transition, Attachment, HitVolume>;
  std::size_t index = 0;  // in the list the value's type names
  std::size_t clip = 0;   // events only: the clip whose events
  std::optional<Value> before, after;
};

struct Command {
  std::string label;      // for menus: "set loop of walk"
  // Consecutive commands with the same non-empty key coalesce into one undo
  // step while the history's coalescing is open (a drag): e.g. "move event 0/2".
  std::string merge_key;
  std::vector<EditStep> steps;

  void apply(Character& c) const;  // steps in order
  void undo(Character& c) const;   // the steps reversed, in reverse order
};

// A new character for `model` (what `asekit character init` writes): one clip
// per clip of the model, named as `info` names them (an unnamed clip `clipN`,
// duplicates made unique as `NAME_2`), frames on the model's timeline (whole
// numbers written as such). `model_ref`: the model's path as the file names it.
Character init_character(const Scene& model, const std::string& model_ref);

// For "Save as" into another folder: rewrites the relative paths `c` names (the
// model, the animation sources' files, the attachments' models), written relative
// to `from_dir`, so that relative to `to_dir` they name the same files (forward
// slashes; absolute paths stay). The folders are made absolute with their
// symlinks resolved; the paths themselves are taken lexically. False, with `c`
// unchanged and the first offending path in *error, when a path would lead out
// of `to_dir` (a character's paths never leave its folder, docs/character.md).
bool rebase_paths(Character& c, const std::filesystem::path& from_dir, const std::filesystem::path& to_dir,
                  std::string* error);

// --- Clips -----------------------------------------------------------------
// `clip.name` must be non-empty and unused.
std::optional<Command> add_clip(const Character& c, Clip clip);
// Also renames it in the transitions that name it. The new name must be unused.
std::optional<Command> rename_clip(const Character& c, std::size_t clip, const std::string& name);
// Also deletes the transitions from or to it.
std::optional<Command> delete_clip(const Character& c, std::size_t clip);
// Splits at `frame`: the clip keeps [start, frame], a new clip `new_name`
// (unused) gets [frame, end] and the events at frame or later. The clip's
// resolved range (its frames, or its source clip's when it has none) is
// `first..last`; `frame` must lie strictly inside it.
std::optional<Command> split_clip(const Character& c, std::size_t clip, double frame, const std::string& new_name,
                                  double first, double last);
std::optional<Command> set_clip_loop(const Character& c, std::size_t clip, bool loop);
std::optional<Command> set_clip_speed(const Character& c, std::size_t clip, double speed);
std::optional<Command> set_clip_root_motion(const Character& c, std::size_t clip, RootMotion root_motion);
std::optional<Command> set_clip_source(const Character& c, std::size_t clip, const std::string& source);
// nullopt frames: the source clip's first / last (the keys are then not written).
std::optional<Command> set_clip_range(const Character& c, std::size_t clip, std::optional<double> start_frame,
                                      std::optional<double> end_frame);

// --- Events (index into Clip::events, file order) --------------------------
std::optional<Command> add_event(const Character& c, std::size_t clip, Event event);
std::optional<Command> delete_event(const Character& c, std::size_t clip, std::size_t event);
// merge_key "event-frame CLIP/EVENT": a drag is one undo step.
std::optional<Command> move_event(const Character& c, std::size_t clip, std::size_t event, double frame);
std::optional<Command> set_event_name(const Character& c, std::size_t clip, std::size_t event, const std::string& name);
// Empty: no bone (the key is then dropped).
std::optional<Command> set_event_bone(const Character& c, std::size_t clip, std::size_t event, const std::string& bone);
// `data_json`: a JSON object (stored compact), or empty for none; nullopt for anything else.
std::optional<Command> set_event_data(const Character& c, std::size_t clip, std::size_t event,
                                      const std::string& data_json);

// --- Masks -----------------------------------------------------------------
std::optional<Command> add_mask(const Character& c, Mask mask);
std::optional<Command> delete_mask(const Character& c, std::size_t mask);
enum class MaskList : std::uint8_t { kInclude, kExclude };
// Adds `node` to the mask's include (or exclude) roots, or removes it when there.
std::optional<Command> toggle_mask_node(const Character& c, std::size_t mask, MaskList list, const std::string& node);

// --- Transitions -----------------------------------------------------------
std::optional<Command> add_transition(const Character& c, Transition t);
std::optional<Command> delete_transition(const Character& c, std::size_t transition);
// from, to and duration_s of `value` (its kept keys are ignored).
std::optional<Command> set_transition(const Character& c, std::size_t transition, const Transition& value);

// --- Attachments -----------------------------------------------------------
std::optional<Command> add_attachment(const Character& c, Attachment a);
std::optional<Command> delete_attachment(const Character& c, std::size_t attachment);
std::optional<Command> set_attachment_bone(const Character& c, std::size_t attachment, const std::string& bone);
std::optional<Command> set_attachment_model(const Character& c, std::size_t attachment, const std::string& model);
// merge_key "attachment-offset I": a gizmo drag is one undo step.
std::optional<Command> set_attachment_offset(const Character& c, std::size_t attachment, const Vec3& translation,
                                             const Vec3& rotation_deg, float scale);

// --- Hit volumes -----------------------------------------------------------
std::optional<Command> add_hit_volume(const Character& c, HitVolume h);
std::optional<Command> delete_hit_volume(const Character& c, std::size_t volume);
// Drops the keys only the old shape uses from the file's key order, so the
// saved object has the new shape's keys only.
std::optional<Command> set_hit_volume_shape(const Character& c, std::size_t volume, Shape shape);
std::optional<Command> set_hit_volume_bone(const Character& c, std::size_t volume, const std::string& bone);
// center, half_extents, radius, a, b, rotation_deg of `geometry` (its name,
// bone, shape and kept keys are ignored). merge_key "hit-volume-geometry I".
std::optional<Command> set_hit_volume_geometry(const Character& c, std::size_t volume, const HitVolume& geometry);

// The undo / redo stack. Commands pushed are applied; undo and redo walk the
// stack. A "clean" marker remembers the state last saved: dirty() is whether
// the document differs from it by the history's account.
class EditHistory {
 public:
  // Applies `cmd` to `doc` and records it, dropping anything that could be
  // redone. While coalescing is open (begin_coalescing) a command whose
  // merge_key equals the last one's and that touches the same elements is
  // merged into it (the step keeps its first "before").
  void push(Character& doc, Command cmd);
  bool undo(Character& doc);  // false when there is nothing to undo
  bool redo(Character& doc);
  bool can_undo() const { return applied_ > 0; }
  bool can_redo() const { return applied_ < commands_.size(); }
  const std::string& undo_label() const;  // empty when none
  const std::string& redo_label() const;

  // A drag starts / ends: between the two, equal merge keys coalesce.
  void begin_coalescing() { coalescing_ = true; }
  void end_coalescing();

  void mark_clean();         // the document was saved (or loaded)
  bool dirty() const { return clean_ != applied_; }
  void clear();              // forget everything; the document as it is is clean
  std::size_t size() const { return commands_.size(); }

 private:
  std::vector<Command> commands_;
  std::size_t applied_ = 0;                  // commands_[0, applied_) are applied
  std::optional<std::size_t> clean_ = 0;     // nullopt: the saved state cannot be reached
  bool coalescing_ = false;
  bool merge_open_ = false;                  // the top command may still absorb the next
};

}  // namespace asekit::character
