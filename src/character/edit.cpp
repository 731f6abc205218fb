// Edit commands on a character document and the undo history (asekit/character/edit.h).
#include "asekit/character/edit.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>

namespace asekit::character {

namespace {

// The list a value type lives in.
std::vector<Clip>& list_of(Character& c, const Clip*, std::size_t) { return c.clips; }
std::vector<Event>& list_of(Character& c, const Event*, std::size_t clip) { return c.clips[clip].events; }
std::vector<Mask>& list_of(Character& c, const Mask*, std::size_t) { return c.masks; }
std::vector<Transition>& list_of(Character& c, const Transition*, std::size_t) { return c.transitions; }
std::vector<Attachment>& list_of(Character& c, const Attachment*, std::size_t) { return c.attachments; }
std::vector<HitVolume>& list_of(Character& c, const HitVolume*, std::size_t) { return c.hit_volumes; }

// Makes the list hold `to` at `index` where it held `from` (either may be absent).
template <typename T>
void change(Character& c, std::size_t index, std::size_t clip, const std::optional<EditStep::Value>& from,
            const std::optional<EditStep::Value>& to) {
  std::vector<T>& list = list_of(c, static_cast<const T*>(nullptr), clip);
  const auto at = list.begin() + static_cast<std::ptrdiff_t>(index);
  if (from && to) {
    *at = std::get<T>(*to);
  } else if (to) {
    list.insert(at, std::get<T>(*to));
  } else if (from) {
    list.erase(at);
  }
}

void run(Character& c, const EditStep& s, bool forward) {
  const auto& from = forward ? s.before : s.after;
  const auto& to = forward ? s.after : s.before;
  const EditStep::Value& any = to ? *to : *from;
  std::visit([&](const auto& v) { change<std::decay_t<decltype(v)>>(c, s.index, s.clip, from, to); }, any);
}

template <typename T>
EditStep replace_step(std::size_t index, const T& before, const T& after, std::size_t clip = 0) {
  return EditStep{index, clip, EditStep::Value(before), EditStep::Value(after)};
}

// A one-step command replacing element `index` by `after`; nullopt when equal.
template <typename T>
std::optional<Command> replace(std::string label, std::size_t index, const T& before, const T& after,
                               std::string merge_key = {}, std::size_t clip = 0) {
  if (before == after) return std::nullopt;
  return Command{std::move(label), std::move(merge_key), {replace_step(index, before, after, clip)}};
}

template <typename T>
std::optional<Command> insert_at_end(std::string label, const std::vector<T>& list, T value, std::size_t clip = 0) {
  return Command{std::move(label), {}, {EditStep{list.size(), clip, std::nullopt, EditStep::Value(std::move(value))}}};
}

// Appends `value` as `label` + its name, unless the name is empty or already in `list`.
template <typename T>
std::optional<Command> insert_named(const char* label, const std::vector<T>& list, T value) {
  if (value.name.empty()) return std::nullopt;
  for (const T& x : list) {
    if (x.name == value.name) return std::nullopt;
  }
  std::string text = label + value.name;
  return insert_at_end(std::move(text), list, std::move(value));
}

template <typename T>
std::optional<Command> erase(std::string label, const std::vector<T>& list, std::size_t index, std::size_t clip = 0) {
  if (index >= list.size()) return std::nullopt;
  return Command{std::move(label), {}, {EditStep{index, clip, EditStep::Value(list[index]), std::nullopt}}};
}

// An element edited by `fn` (a copy), as a replace command.
template <typename T, typename Fn>
std::optional<Command> modify(const std::vector<T>& list, std::size_t index, std::string label, Fn fn,
                              std::string merge_key = {}, std::size_t clip = 0) {
  if (index >= list.size()) return std::nullopt;
  T after = list[index];
  fn(after);
  return replace(std::move(label), index, list[index], after, std::move(merge_key), clip);
}

// Drops `key` from the file's key order, so a value back at its default is not written.
void forget_key(KeptKeys& kept, const std::string& key) {
  kept.order.erase(std::remove(kept.order.begin(), kept.order.end(), key), kept.order.end());
}

bool name_free(const Character& c, const std::string& name) { return !name.empty() && c.find_clip(name) < 0; }

const Clip* clip_at(const Character& c, std::size_t clip) { return clip < c.clips.size() ? &c.clips[clip] : nullptr; }

std::string clip_label(const Character& c, std::size_t clip, const char* what) {
  return std::string(what) + " of " + c.clips[clip].name;
}

}  // namespace

void Command::apply(Character& c) const {
  for (const EditStep& s : steps) run(c, s, true);
}

void Command::undo(Character& c) const {
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) run(c, *it, false);
}

// --- New character ---

namespace {

// Frames written as integers when they are (almost) whole, to keep files tidy.
double tidy_frame(double f) {
  const double r = std::round(f);
  return std::abs(f - r) < 1e-6 ? r : f;
}

}  // namespace

Character init_character(const Scene& s, const std::string& model_ref) {
  Character c;
  c.name = std::filesystem::path(model_ref).stem().string();
  c.model = model_ref;
  std::set<std::string> used;
  const double fps = s.time.frames_per_second > 0.0 ? s.time.frames_per_second : 30.0;
  for (std::size_t i = 0; i < s.animation.clips.size(); ++i) {
    const asekit::Clip& src = s.animation.clips[i];
    Clip clip;
    // An unnamed clip (an ASE scene's one clip) is named as X files' unnamed sets are.
    std::string name = src.name.empty() ? "clip" + std::to_string(i) : src.name;
    for (int n = 2; !used.insert(name).second; ++n) name = src.name + "_" + std::to_string(n);
    clip.name = name;
    if (i != 0 || !src.name.empty()) clip.source = src.name;
    clip.start_frame = tidy_frame(src.start_s * fps);
    clip.end_frame = tidy_frame(src.end_s * fps);
    c.clips.push_back(std::move(clip));
  }
  return c;
}

bool rebase_paths(Character& c, const std::filesystem::path& from_dir, const std::filesystem::path& to_dir,
                  std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path from = fs::weakly_canonical(fs::absolute(from_dir, ec), ec);
  const fs::path to = fs::weakly_canonical(fs::absolute(to_dir, ec), ec);
  if (from == to) return true;
  Character out = c;
  auto rebase = [&](std::string& p) {
    if (p.empty() || fs::path(p).is_absolute()) return true;
    const fs::path r = (from / p).lexically_normal().lexically_relative(to);
    if (r.empty() || *r.begin() == "..") {
      if (error) *error = "\"" + p + "\" would name a file outside " + to.string();
      return false;
    }
    p = r.generic_string();
    return true;
  };
  if (!rebase(out.model)) return false;
  for (AnimationSource& s : out.animation_sources) {
    if (!rebase(s.file)) return false;
  }
  for (Attachment& a : out.attachments) {
    if (!rebase(a.model)) return false;
  }
  c = std::move(out);
  return true;
}

// --- Clips -----------------------------------------------------------------

std::optional<Command> add_clip(const Character& c, Clip clip) {
  return insert_named("add clip ", c.clips, std::move(clip));
}

std::optional<Command> rename_clip(const Character& c, std::size_t clip, const std::string& name) {
  if (!clip_at(c, clip) || !name_free(c, name)) return std::nullopt;
  const std::string old = c.clips[clip].name;
  auto cmd = modify(c.clips, clip, "rename clip " + old + " to " + name, [&](Clip& x) { x.name = name; });
  for (std::size_t i = 0; cmd && i < c.transitions.size(); ++i) {
    Transition t = c.transitions[i];
    if (t.from == old) t.from = name;
    if (t.to == old) t.to = name;
    if (!(t == c.transitions[i])) cmd->steps.push_back(replace_step(i, c.transitions[i], t));
  }
  return cmd;
}

std::optional<Command> delete_clip(const Character& c, std::size_t clip) {
  auto cmd = erase("delete clip " + (clip_at(c, clip) ? c.clips[clip].name : std::string()), c.clips, clip);
  if (!cmd) return cmd;
  // Erase the transitions from the back, so each step's index holds when applied in order.
  for (std::size_t i = c.transitions.size(); i-- > 0;) {
    const Transition& t = c.transitions[i];
    if (t.from == c.clips[clip].name || t.to == c.clips[clip].name) {
      cmd->steps.push_back(EditStep{i, 0, EditStep::Value(t), std::nullopt});
    }
  }
  return cmd;
}

std::optional<Command> split_clip(const Character& c, std::size_t clip, double frame, const std::string& new_name,
                                  double first, double last) {
  const Clip* old = clip_at(c, clip);
  if (!old || !name_free(c, new_name)) return std::nullopt;
  const double start = old->start_frame.value_or(first), end = old->end_frame.value_or(last);
  if (!(frame > start && frame < end)) return std::nullopt;
  Clip head = *old, tail = *old;
  head.end_frame = frame;
  tail.name = new_name;
  tail.start_frame = frame;
  tail.kept = KeptKeys{};
  head.events.clear();
  tail.events.clear();
  for (const Event& e : old->events) (e.frame < frame ? head.events : tail.events).push_back(e);
  Command cmd{"split clip " + old->name + " at frame " + std::to_string(frame), {}, {}};
  cmd.steps.push_back(replace_step(clip, *old, head));
  cmd.steps.push_back(EditStep{clip + 1, 0, std::nullopt, EditStep::Value(std::move(tail))});
  return cmd;
}

std::optional<Command> set_clip_loop(const Character& c, std::size_t clip, bool loop) {
  if (!clip_at(c, clip)) return std::nullopt;
  return modify(c.clips, clip, clip_label(c, clip, "set loop"), [&](Clip& x) { x.loop = loop; });
}

std::optional<Command> set_clip_speed(const Character& c, std::size_t clip, double speed) {
  if (!clip_at(c, clip) || !std::isfinite(speed)) return std::nullopt;
  return modify(c.clips, clip, clip_label(c, clip, "set speed"), [&](Clip& x) { x.speed = speed; },
                "clip-speed " + std::to_string(clip));
}

std::optional<Command> set_clip_root_motion(const Character& c, std::size_t clip, RootMotion root_motion) {
  if (!clip_at(c, clip)) return std::nullopt;
  return modify(c.clips, clip, clip_label(c, clip, "set root motion"), [&](Clip& x) { x.root_motion = root_motion; });
}

std::optional<Command> set_clip_source(const Character& c, std::size_t clip, const std::string& source) {
  if (!clip_at(c, clip)) return std::nullopt;
  return modify(c.clips, clip, clip_label(c, clip, "set source"), [&](Clip& x) {
    x.source = source;
    if (source.empty()) forget_key(x.kept, "source");
  });
}

std::optional<Command> set_clip_range(const Character& c, std::size_t clip, std::optional<double> start_frame,
                                      std::optional<double> end_frame) {
  if (!clip_at(c, clip)) return std::nullopt;
  if ((start_frame && !std::isfinite(*start_frame)) || (end_frame && !std::isfinite(*end_frame))) return std::nullopt;
  return modify(
      c.clips, clip, clip_label(c, clip, "set range"),
      [&](Clip& x) {
        x.start_frame = start_frame;
        x.end_frame = end_frame;
        if (!start_frame) forget_key(x.kept, "start_frame");
        if (!end_frame) forget_key(x.kept, "end_frame");
      },
      "clip-range " + std::to_string(clip));
}

// --- Events ----------------------------------------------------------------

namespace {

std::string event_key(const char* what, std::size_t clip, std::size_t event) {
  return std::string(what) + " " + std::to_string(clip) + "/" + std::to_string(event);
}

template <typename Fn>
std::optional<Command> modify_event(const Character& c, std::size_t clip, std::size_t event, const char* what, Fn fn,
                                    std::string merge_key = {}) {
  if (!clip_at(c, clip) || event >= c.clips[clip].events.size()) return std::nullopt;
  const std::string label = std::string(what) + " " + c.clips[clip].events[event].name + " in " + c.clips[clip].name;
  return modify(c.clips[clip].events, event, label, fn, std::move(merge_key), clip);
}

}  // namespace

std::optional<Command> add_event(const Character& c, std::size_t clip, Event event) {
  if (!clip_at(c, clip) || event.name.empty() || !std::isfinite(event.frame)) return std::nullopt;
  std::string label = "add event " + event.name + " to " + c.clips[clip].name;
  return insert_at_end(std::move(label), c.clips[clip].events, std::move(event), clip);
}

std::optional<Command> delete_event(const Character& c, std::size_t clip, std::size_t event) {
  if (!clip_at(c, clip)) return std::nullopt;
  return erase("delete event in " + c.clips[clip].name, c.clips[clip].events, event, clip);
}

std::optional<Command> move_event(const Character& c, std::size_t clip, std::size_t event, double frame) {
  if (!std::isfinite(frame)) return std::nullopt;
  return modify_event(c, clip, event, "move event", [&](Event& e) { e.frame = frame; },
                      event_key("event-frame", clip, event));
}

std::optional<Command> set_event_name(const Character& c, std::size_t clip, std::size_t event, const std::string& name) {
  if (name.empty()) return std::nullopt;
  return modify_event(c, clip, event, "rename event", [&](Event& e) { e.name = name; });
}

std::optional<Command> set_event_bone(const Character& c, std::size_t clip, std::size_t event, const std::string& bone) {
  return modify_event(c, clip, event, "set bone of event", [&](Event& e) {
    e.bone = bone;
    if (bone.empty()) forget_key(e.kept, "bone");
  });
}

std::optional<Command> set_event_data(const Character& c, std::size_t clip, std::size_t event,
                                      const std::string& data_json) {
  std::string compact;
  if (!data_json.empty()) {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(data_json, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    compact = j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }
  return modify_event(c, clip, event, "set data of event", [&](Event& e) {
    e.data_json = compact;
    if (compact.empty()) forget_key(e.kept, "data");
  });
}

// --- Masks -----------------------------------------------------------------

std::optional<Command> add_mask(const Character& c, Mask mask) {
  return insert_named("add mask ", c.masks, std::move(mask));
}

std::optional<Command> delete_mask(const Character& c, std::size_t mask) {
  return erase("delete mask", c.masks, mask);
}

std::optional<Command> toggle_mask_node(const Character& c, std::size_t mask, MaskList list, const std::string& node) {
  if (node.empty()) return std::nullopt;
  const bool inc = list == MaskList::kInclude;
  return modify(c.masks, mask, std::string(inc ? "include " : "exclude ") + node, [&](Mask& m) {
    std::vector<std::string>& names = inc ? m.include : m.exclude;
    const auto it = std::find(names.begin(), names.end(), node);
    if (it != names.end()) names.erase(it); else names.push_back(node);
  });
}

// --- Transitions -----------------------------------------------------------

std::optional<Command> add_transition(const Character& c, Transition t) {
  if (!std::isfinite(t.duration_s)) return std::nullopt;
  std::string label = "add transition " + t.from + " to " + t.to;
  return insert_at_end(std::move(label), c.transitions, std::move(t));
}

std::optional<Command> delete_transition(const Character& c, std::size_t transition) {
  return erase("delete transition", c.transitions, transition);
}

std::optional<Command> set_transition(const Character& c, std::size_t transition, const Transition& value) {
  if (!std::isfinite(value.duration_s)) return std::nullopt;
  return modify(
      c.transitions, transition, "edit transition",
      [&](Transition& t) {
        t.from = value.from;
        t.to = value.to;
        t.duration_s = value.duration_s;
      },
      "transition " + std::to_string(transition));
}

// --- Attachments -----------------------------------------------------------

std::optional<Command> add_attachment(const Character& c, Attachment a) {
  return insert_named("attach ", c.attachments, std::move(a));
}

std::optional<Command> delete_attachment(const Character& c, std::size_t attachment) {
  return erase("delete attachment", c.attachments, attachment);
}

std::optional<Command> set_attachment_bone(const Character& c, std::size_t attachment, const std::string& bone) {
  return modify(c.attachments, attachment, "set bone of attachment", [&](Attachment& a) { a.bone = bone; });
}

std::optional<Command> set_attachment_model(const Character& c, std::size_t attachment, const std::string& model) {
  return modify(c.attachments, attachment, "set model of attachment", [&](Attachment& a) { a.model = model; });
}

std::optional<Command> set_attachment_offset(const Character& c, std::size_t attachment, const Vec3& translation,
                                             const Vec3& rotation_deg, float scale) {
  return modify(
      c.attachments, attachment, "move attachment",
      [&](Attachment& a) {
        a.translation = translation;
        a.rotation_deg = rotation_deg;
        a.scale = scale;
      },
      "attachment-offset " + std::to_string(attachment));
}

// --- Hit volumes -----------------------------------------------------------

std::optional<Command> add_hit_volume(const Character& c, HitVolume h) {
  return insert_named("add hit volume ", c.hit_volumes, std::move(h));
}

std::optional<Command> delete_hit_volume(const Character& c, std::size_t volume) {
  return erase("delete hit volume", c.hit_volumes, volume);
}

std::optional<Command> set_hit_volume_shape(const Character& c, std::size_t volume, Shape shape) {
  return modify(c.hit_volumes, volume, std::string("make hit volume a ") + to_string(shape), [&](HitVolume& h) {
    h.shape = shape;
    const bool box = shape == Shape::kBox, capsule = shape == Shape::kCapsule;
    if (capsule) forget_key(h.kept, "center");
    if (box) forget_key(h.kept, "radius");
    if (!box) forget_key(h.kept, "half_extents");
    if (!box) forget_key(h.kept, "rotation_deg");
    if (!capsule) forget_key(h.kept, "a");
    if (!capsule) forget_key(h.kept, "b");
  });
}

std::optional<Command> set_hit_volume_bone(const Character& c, std::size_t volume, const std::string& bone) {
  return modify(c.hit_volumes, volume, "set bone of hit volume", [&](HitVolume& h) { h.bone = bone; });
}

std::optional<Command> set_hit_volume_geometry(const Character& c, std::size_t volume, const HitVolume& geometry) {
  return modify(
      c.hit_volumes, volume, "resize hit volume",
      [&](HitVolume& h) {
        h.center = geometry.center;
        h.half_extents = geometry.half_extents;
        h.radius = geometry.radius;
        h.a = geometry.a;
        h.b = geometry.b;
        h.rotation_deg = geometry.rotation_deg;
      },
      "hit-volume-geometry " + std::to_string(volume));
}

// --- History ---------------------------------------------------------------

namespace {

// Whether `next` edits exactly the elements `top` does, so it can be merged.
bool same_targets(const Command& top, const Command& next) {
  if (top.merge_key.empty() || top.merge_key != next.merge_key || top.steps.size() != next.steps.size()) return false;
  for (std::size_t i = 0; i < top.steps.size(); ++i) {
    const EditStep &a = top.steps[i], &b = next.steps[i];
    if (a.index != b.index || a.clip != b.clip || !a.after || !b.before || !b.after || !(*a.after == *b.before))
      return false;
  }
  return true;
}

const std::string kNoLabel;

}  // namespace

void EditHistory::push(Character& doc, Command cmd) {
  cmd.apply(doc);
  if (coalescing_ && merge_open_ && applied_ == commands_.size() && applied_ > 0 &&
      same_targets(commands_[applied_ - 1], cmd)) {
    Command& top = commands_[applied_ - 1];
    for (std::size_t i = 0; i < top.steps.size(); ++i) top.steps[i].after = std::move(cmd.steps[i].after);
    // The state the top command led to changed: if that was the saved one, it is gone.
    if (clean_ == applied_) clean_.reset();
    return;
  }
  commands_.resize(applied_);
  if (clean_ && *clean_ > applied_) clean_.reset();
  commands_.push_back(std::move(cmd));
  applied_ = commands_.size();
  merge_open_ = coalescing_;
}

bool EditHistory::undo(Character& doc) {
  if (!can_undo()) return false;
  commands_[--applied_].undo(doc);
  merge_open_ = false;
  return true;
}

bool EditHistory::redo(Character& doc) {
  if (!can_redo()) return false;
  commands_[applied_++].apply(doc);
  merge_open_ = false;
  return true;
}

const std::string& EditHistory::undo_label() const { return can_undo() ? commands_[applied_ - 1].label : kNoLabel; }

const std::string& EditHistory::redo_label() const { return can_redo() ? commands_[applied_].label : kNoLabel; }

void EditHistory::end_coalescing() {
  coalescing_ = false;
  merge_open_ = false;
}

void EditHistory::mark_clean() {
  clean_ = applied_;
  merge_open_ = false;
}

void EditHistory::clear() {
  commands_.clear();
  applied_ = 0;
  clean_ = 0;
  coalescing_ = merge_open_ = false;
}

}  // namespace asekit::character
