// The viewer's character tool: playback, drawing, editing and saving
// (view_character.h). The panels are in view_character_ui.cpp.
#include "view_character.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "asekit/anim/blend.h"
#include "asekit/core/file.h"
#include "cli_common.h"
#include "view_app.h"

namespace asekit::view {

namespace character = asekit::character;

struct CharacterTool::Gpu {
  std::map<const Scene*, std::unique_ptr<render::SceneGpu>> scenes;
  std::vector<std::vector<Mat4>> locals, worlds;  // per attachment: its own model's pose
  Diagnostics diags;                              // texture warnings of the uploads
};

CharacterTool::CharacterTool(std::shared_ptr<const character::LoadedCharacter> loaded,
                             character::LoadOptions options, std::shared_ptr<character::ModelCache> cache)
    : loaded_(std::move(loaded)),
      options_(std::move(options)),
      cache_(std::move(cache)),
      doc_(loaded_->doc),
      diags_(loaded_->path),
      path_(loaded_->path),
      gpu_(std::make_unique<Gpu>()) {
  options_.cache = cache_.get();
  file_watch_.take(path_);
  restart_animator(0.0);
}

CharacterTool::~CharacterTool() = default;

// --- Playback --------------------------------------------------------------

double CharacterTool::fps() const {
  const anim::ClipSet& set = *loaded_->clips;
  if (clip_ >= set.clips().size()) return 30.0;
  const std::int32_t s = set.clips()[clip_].source;
  const double f = s >= 0 && static_cast<std::size_t>(s) < set.sources().size()
                       ? set.sources()[static_cast<std::size_t>(s)].scene->time.frames_per_second
                       : set.model().time.frames_per_second;
  return f > 0.0 ? f : 30.0;
}

double CharacterTool::duration_s() const {
  const auto views = loaded_->clips->clips();
  return clip_ < views.size() ? views[clip_].duration_s() : 0.0;
}

double CharacterTool::source_frame(double clip_time_s) const {
  const auto views = loaded_->clips->clips();
  if (clip_ >= views.size()) return 0.0;
  return views[clip_].source_time_s(clip_time_s) * fps();
}

std::pair<double, double> CharacterTool::source_range() const {
  // The source clip's whole range, in frames (what a clip without frames covers).
  const Clip* src = clip_ < loaded_->clips->clips().size() ? loaded_->clips->source_clip(clip_) : nullptr;
  if (!src) return {0.0, 0.0};
  return {src->start_s * fps(), src->end_s * fps()};
}

void CharacterTool::restart_animator(double time_s) {
  animator_ = std::make_unique<anim::Animator>(loaded_->clips);
  if (clip_ >= loaded_->clips->clips().size()) clip_ = 0;
  start_at(*animator_, clip_, time_s);
  animator_->evaluate();
}

void CharacterTool::apply_layer(anim::Animator& a) {
  const auto& p = preview_;
  if (!layer_valid()) {
    a.clear_layer(0);
    return;
  }
  layer_weights_.assign(loaded_->clips->node_count(), 0.f);
  for (std::int32_t n : loaded_->masks[static_cast<std::size_t>(p.layer_mask)]) layer_weights_[static_cast<std::size_t>(n)] = 1.f;
  a.set_layer(0, static_cast<std::size_t>(p.layer_clip), layer_weights_, p.layer_weight);
}

void CharacterTool::start_at(anim::Animator& a, std::size_t clip, double time_s) {
  const bool layer = layer_valid();
  a.play(clip, layer && time_s > 0.0 ? 0.0 : time_s);
  apply_layer(a);
  if (!layer || time_s <= 0.0) return;
  // The layer's clock starts with the clip's, as when both play from the start.
  const anim::ClipView& v = loaded_->clips->clips()[clip];
  a.update(time_s / (v.speed > 0.0 ? v.speed : 1.0));
}

bool CharacterTool::layer_valid() const {
  const auto& p = preview_;
  return p.layer_clip >= 0 && p.layer_mask >= 0 && static_cast<std::size_t>(p.layer_mask) < loaded_->masks.size() &&
         static_cast<std::size_t>(p.layer_mask) < doc_.masks.size() &&
         static_cast<std::size_t>(p.layer_clip) < loaded_->clips->clips().size();
}

bool CharacterTool::transition_valid() const {
  const auto& p = preview_;
  const std::size_t n = loaded_->clips->clips().size();
  return p.transition && p.from >= 0 && p.to >= 0 && static_cast<std::size_t>(std::max(p.from, p.to)) < n;
}

const CharacterTool::BlendedCurve* CharacterTool::blended_curve(std::int32_t node, std::size_t samples) {
  const bool layer = layer_valid(), transition = transition_valid();
  if ((!layer && !transition) || node < 0 || static_cast<std::size_t>(node) >= loaded_->clips->node_count() ||
      samples < 2 || clip_ >= loaded_->clips->clips().size())
    return nullptr;
  const Preview& p = preview_;
  CurveKey k;
  k.loaded = loaded_.get();
  k.node = node;
  k.samples = samples;
  k.clip = transition ? p.from : static_cast<std::int32_t>(clip_);
  if (transition) k.to = p.to, k.at_s = p.at_s, k.duration_s = p.duration_s;
  if (layer) k.layer_clip = p.layer_clip, k.layer_mask = p.layer_mask, k.layer_weight = p.layer_weight;
  if (!(k == curve_key_)) {
    curve_key_ = k;
    sample_blended();
  }
  return &curve_;
}

// Replays the preview of curve_key_ from its start up to each sample time: the
// clocks, the crossfade's start and the layer's start as the live preview runs them.
void CharacterTool::sample_blended() {
  const CurveKey& k = curve_key_;
  if (!scratch_ || &scratch_->clip_set() != loaded_->clips.get()) scratch_ = std::make_unique<anim::Animator>(loaded_->clips);
  const anim::ClipView& base = loaded_->clips->clips()[static_cast<std::size_t>(k.clip)];
  const double speed = base.speed > 0.0 ? base.speed : 1.0;
  const double span = k.to >= 0 ? k.at_s + k.duration_s * speed : base.duration_s();
  curve_.node = k.node;
  curve_.label = k.to >= 0 ? fmt::format("{} then {} at {:.3g}s over {:.3g}s", base.name,
                                         loaded_->clips->clips()[static_cast<std::size_t>(k.to)].name, k.at_s, k.duration_s)
                           : base.name;
  if (k.layer_clip >= 0)
    curve_.label += fmt::format(", layer {} on {} weight {:.3g}", loaded_->clips->clips()[static_cast<std::size_t>(k.layer_clip)].name,
                                doc_.masks[static_cast<std::size_t>(k.layer_mask)].name, k.layer_weight);
  curve_.times_s.resize(k.samples);
  curve_.locals.resize(k.samples);
  for (std::size_t i = 0; i < k.samples; ++i) {
    const double t = span * static_cast<double>(i) / static_cast<double>(k.samples - 1);
    const auto clip = static_cast<std::size_t>(k.clip);
    if (k.to >= 0 && t > k.at_s) {
      start_at(*scratch_, clip, k.at_s);
      scratch_->transition_to(static_cast<std::size_t>(k.to), k.duration_s);
      scratch_->update((t - k.at_s) / speed);
    } else {
      start_at(*scratch_, clip, t);
      scratch_->evaluate();
    }
    curve_.times_s[i] = t;
    curve_.locals[i] = scratch_->locals()[static_cast<std::size_t>(k.node)];
  }
}

void CharacterTool::select_clip(std::size_t clip) {
  if (clip >= loaded_->clips->clips().size()) return;
  clip_ = clip;
  event_ = -1;
  preview_.transition = false;
  mark_in_.reset();
  mark_out_.reset();
  restart_animator(0.0);
}

void CharacterTool::update(double dt_s) {
  if (!playing_) return;
  Preview& p = preview_;
  if (p.transition) {
    // "Clip A, then at time t a transition to clip B over d seconds."
    p.elapsed_s += dt_s;
    if (!p.started && p.elapsed_s >= p.at_s) {
      animator_->transition_to(static_cast<std::size_t>(p.to), p.duration_s);
      p.started = true;
    }
  }
  animator_->update(dt_s);
  for (const anim::AnimatorEvent& e : animator_->events()) {
    const auto c = static_cast<std::size_t>(e.clip);
    if (c >= loaded_->doc.clips.size() || e.id >= loaded_->event_ids[c].size()) continue;
    fired_.push_back({loaded_->doc.clips[c].name, loaded_->event(c, e.id).name, e.clip_time_s});
  }
  if (fired_.size() > kFiredShown) fired_.erase(fired_.begin(), fired_.end() - static_cast<std::ptrdiff_t>(kFiredShown));
  // A transition that has finished leaves the target as the base clip.
  if (animator_->clip() >= 0) clip_ = static_cast<std::size_t>(animator_->clip());
}

void CharacterTool::seek(double clip_time_s) {
  playing_ = false;
  preview_.transition = false;
  start_at(*animator_, clip_, std::clamp(clip_time_s, 0.0, duration_s()));
  animator_->evaluate();
}

void CharacterTool::step_frames(double frames) { seek(time_s() + frames / fps()); }

double CharacterTool::current_frame() const {
  // Rounded to a thousandth: stepping adds 1/fps in binary, and files should read "8", not "7.9999999".
  return std::round(source_frame(time_s()) * 1000.0) / 1000.0;
}

void CharacterTool::start_transition_preview() {
  Preview& p = preview_;
  const std::size_t n = loaded_->clips->clips().size();
  if (p.from < 0 || p.to < 0 || static_cast<std::size_t>(p.from) >= n || static_cast<std::size_t>(p.to) >= n) return;
  clip_ = static_cast<std::size_t>(p.from);
  restart_animator(0.0);
  p.transition = true;
  p.started = false;
  p.elapsed_s = 0.0;
  playing_ = true;
}

// --- Drawing ---------------------------------------------------------------

void CharacterTool::add_draws(std::vector<render::DrawInstance>& out) {
  const auto& atts = loaded_->attachments;
  gpu_->locals.resize(atts.size());
  gpu_->worlds.resize(atts.size());
  for (std::size_t i = 0; i < atts.size(); ++i) {
    const character::LoadedAttachment& a = atts[i];
    if (!a.model) continue;
    auto& gpu = gpu_->scenes[a.model.get()];
    if (!gpu) gpu = render::SceneGpu::create(*a.model, gpu_->diags, false);
    if (!gpu) continue;
    std::vector<Mat4>& locals = gpu_->locals[i];
    std::vector<Mat4>& worlds = gpu_->worlds[i];
    locals.resize(a.model->nodes.size());
    worlds.resize(a.model->nodes.size());
    // The attached model's own first clip loops on the same clip time (docs/character.md).
    const anim::ClipSet* own = a.clips.get();
    const double d = own && !own->clips().empty() ? own->clips()[0].duration_s() : 0.0;
    const bool posed = own && !own->clips().empty() &&
                       own->sample(0, d > 0.0 ? std::fmod(std::max(time_s(), 0.0), d) : 0.0, locals, worlds);
    if (!posed) {
      for (std::size_t k = 0; k < worlds.size(); ++k) worlds[k] = a.model->nodes[k].world;
    }
    render::DrawInstance di;
    di.model = gpu.get();
    di.worlds = worlds;
    di.placement = character::attachment_world(a, animator_->worlds());
    di.time_s = time_s();
    di.skinning = false;  // skinned attachments at their bind pose (docs/character.md)
    out.push_back(di);
  }
}

void CharacterTool::add_lines(std::vector<std::pair<Vec3, Vec3>>& out) const {
  const auto worlds = animator_->worlds();
  for (const character::LoadedHitVolume& h : loaded_->hit_volumes) {
    if (h.bone < 0 || static_cast<std::size_t>(h.bone) >= worlds.size()) continue;
    // The file's values are in the model file's own axes (docs/character.md), as render draws them.
    character::hit_volume_lines(character::pose_hit_volume(*loaded_, h, worlds), out);
  }
}

// --- Editing ---------------------------------------------------------------

void CharacterTool::edit(std::optional<character::Command> cmd) {
  if (!cmd) return;
  history_.push(doc_, std::move(*cmd));
  rebind();
}

void CharacterTool::undo() {
  if (history_.undo(doc_)) rebind();
}

void CharacterTool::redo() {
  if (history_.redo(doc_)) rebind();
}

void CharacterTool::rebind() {
  auto next = std::make_shared<character::LoadedCharacter>();
  Diagnostics d(path_);
  // The model comes from the cache: the same Scene the viewer draws.
  if (character::bind_character(doc_, path_, options_, *next, d)) loaded_ = std::move(next);
  diags_ = std::move(d);
  auto clamp_index = [](std::int32_t& i, std::size_t n) {
    if (i >= static_cast<std::int32_t>(n)) i = n == 0 ? -1 : static_cast<std::int32_t>(n) - 1;
  };
  clamp_index(attachment_, doc_.attachments.size());
  clamp_index(volume_, doc_.hit_volumes.size());
  clamp_index(mask_, doc_.masks.size());
  clamp_index(transition_, doc_.transitions.size());
  if (clip_ >= doc_.clips.size()) clip_ = doc_.clips.empty() ? 0 : doc_.clips.size() - 1;
  clamp_index(event_, clip_ < doc_.clips.size() ? doc_.clips[clip_].events.size() : 0);
  const double t = animator_ ? animator_->time_s() : 0.0;
  restart_animator(t);
}

void CharacterTool::new_clip_from_range() {
  if (clip_ >= doc_.clips.size() || !mark_in_ || !mark_out_) return;
  character::Clip c;
  for (int n = static_cast<int>(doc_.clips.size()) + 1; c.name.empty() || doc_.find_clip(c.name) >= 0; ++n)
    c.name = "clip" + std::to_string(n);
  c.source = doc_.clips[clip_].source;
  c.start_frame = std::min(*mark_in_, *mark_out_);
  c.end_frame = std::max(*mark_in_, *mark_out_);
  c.loop = true;
  edit(character::add_clip(doc_, c));
  select_clip(doc_.clips.size() - 1);
}

void CharacterTool::add_event_here() {
  if (clip_ >= doc_.clips.size()) return;
  character::Event e;
  e.frame = current_frame();
  e.name = "event";
  edit(character::add_event(doc_, clip_, e));
  event_ = static_cast<std::int32_t>(doc_.clips[clip_].events.size()) - 1;
}

void CharacterTool::split_here() {
  if (clip_ >= doc_.clips.size()) return;
  const auto [first, last] = source_range();
  std::string name = doc_.clips[clip_].name + "_b";
  for (int n = 2; doc_.find_clip(name) >= 0; ++n) name = doc_.clips[clip_].name + "_b" + std::to_string(n);
  edit(character::split_clip(doc_, clip_, current_frame(), name, first, last));
}

void CharacterTool::attach(const std::string& model, std::int32_t bone) {
  const Scene& sc = *loaded_->model;
  if (model.empty() || bone < 0 || static_cast<std::size_t>(bone) >= sc.nodes.size()) return;
  character::Attachment a;
  a.model = model;
  a.bone = sc.nodes[static_cast<std::size_t>(bone)].name;
  const std::string stem = std::filesystem::path(model).stem().string();
  a.name = stem.empty() ? "attachment" : stem;
  for (int n = 2; std::any_of(doc_.attachments.begin(), doc_.attachments.end(),
                              [&](const character::Attachment& x) { return x.name == a.name; });
       ++n)
    a.name = stem + "_" + std::to_string(n);
  edit(character::add_attachment(doc_, a));
  attachment_ = static_cast<std::int32_t>(doc_.attachments.size()) - 1;
  gizmo_ = Target::kAttachment;
}

void CharacterTool::add_hit_volume(character::Shape shape, std::int32_t bone) {
  const Scene& sc = *loaded_->model;
  if (bone < 0 || static_cast<std::size_t>(bone) >= sc.nodes.size()) return;
  character::HitVolume h;
  h.bone = sc.nodes[static_cast<std::size_t>(bone)].name;
  h.shape = shape;
  // A size from the model's: a twentieth of its bind-pose extent.
  Bounds b;
  for (const Node& n : sc.nodes) b.add(Vec3(n.world[3]));
  const float size = b.empty() ? 1.f : std::max(1e-3f, glm::length(b.max - b.min) / 20.f);
  h.radius = size;
  h.half_extents = Vec3(size);
  h.b = Vec3(size * 2.f, 0.f, 0.f);
  for (int n = 1; h.name.empty() || std::any_of(doc_.hit_volumes.begin(), doc_.hit_volumes.end(),
                                                 [&](const character::HitVolume& x) { return x.name == h.name; });
       ++n)
    h.name = std::string(character::to_string(shape)) + std::to_string(n);
  edit(character::add_hit_volume(doc_, h));
  volume_ = static_cast<std::int32_t>(doc_.hit_volumes.size()) - 1;
  gizmo_ = Target::kVolume;
}

// --- Files -----------------------------------------------------------------

bool CharacterTool::save_as(const std::string& path, std::string* error) {
  // The paths the file names are relative to its folder: into another folder they are rewritten.
  character::Character moved = doc_;
  const auto folder = [](const std::string& p) {
    const std::filesystem::path d = std::filesystem::path(p).parent_path();
    return d.empty() ? std::filesystem::path(".") : d;
  };
  if (!character::rebase_paths(moved, folder(path_), folder(path), error)) return false;
  if (!character::save_character(path, moved, error)) return false;
  if (path != path_) {
    doc_ = std::move(moved);
    path_ = path;
    rebind();
  }
  history_.mark_clean();
  file_watch_.take(path_);
  return true;
}

bool CharacterTool::save(std::string* error) { return save_as(path_, error); }

bool CharacterTool::save_noting(const std::string& path) {
  std::string err;
  const bool ok = save_as(path, &err);
  message_ = ok ? StatusNote{"saved " + printable(path_), {}} : problem(path, Severity::kError, "cli.write", "cannot save: " + err);
  return ok;
}

StatusNote CharacterTool::problem(const std::string& path, Severity severity, const char* code, std::string message) {
  Diagnostic d;
  d.severity = severity;
  d.code = code;
  d.file = path;
  d.message = std::move(message);
  return {printable(path) + ": " + d.message, std::move(d)};
}

StatusNote CharacterTool::poll_file() {
  if (!file_watch_.settled_change(path_)) return {};
  std::string bytes, err;
  if (!read_file(path_, bytes, &err)) return problem(path_, Severity::kError, "cli.read", "cannot read: " + err);
  character::Character disk;
  Diagnostics d(path_);
  if (!character::parse_character(bytes, disk, d)) {
    return problem(path_, Severity::kWarning, "cli.reload", "changed and no longer parses; kept the document");
  }
  if (character::to_json(disk) == character::to_json(doc_)) return {};  // our own save, or the same content
  if (history_.dirty()) {
    external_ = std::move(disk);
    return {printable(path_) + " changed on disk while you have unsaved edits", {}};
  }
  // Nothing unsaved would be lost, but the history describes another document.
  doc_ = std::move(disk);
  history_.clear();
  rebind();
  return {"reloaded " + printable(path_) + " (changed on disk)", {}};
}

void CharacterTool::take_external() {
  if (!external_) return;
  doc_ = std::move(*external_);
  external_.reset();
  history_.clear();
  rebind();
}

nlohmann::json CharacterTool::state_json(const ToolFrame& frame) const {
  nlohmann::json j;
  j["path"] = path_;
  j["name"] = doc_.name;
  j["dirty"] = dirty();
  j["prompt"] = prompt_open_;
  j["clip"] = clip_ < doc_.clips.size() ? doc_.clips[clip_].name : "";
  j["time_s"] = time_s();
  j["playing"] = playing_;
  j["history"] = history_.size();
  j["can_undo"] = history_.can_undo();
  j["undo_label"] = history_.undo_label();
  j["mark_in"] = mark_in_ ? nlohmann::json(*mark_in_) : nlohmann::json();
  j["mark_out"] = mark_out_ ? nlohmann::json(*mark_out_) : nlohmann::json();
  j["model_field"] = std::string(model_field_);
  j["save_as_field"] = std::string(save_as_field_);
  j["attachments_drawn"] = loaded_->attachments.size();
  // The pose drawn now (local transforms, model axes, rows as `sample --json` writes them)
  // and the camera it is drawn with, for the tests' own projections.
  nlohmann::json pose = nlohmann::json::object();
  for (std::size_t i = 0; i < loaded_->model->nodes.size() && i < animator_->locals().size(); ++i)
    pose[loaded_->model->nodes[i].name] = cli::matrix_json(animator_->locals()[i]);
  j["pose_locals"] = std::move(pose);
  j["camera"] = {{"view", cli::matrix_json(frame.camera.view)},
                 {"projection", cli::matrix_json(frame.camera.projection(frame.width / frame.height))}};
  j["hit_volumes_drawn"] = loaded_->hit_volumes.size();
  // The handles as last drawn: origin, then the X, Y, Z axis ends (window pixels).
  nlohmann::json gizmo = nlohmann::json::array();
  for (const Vec2& p : gizmo_points(frame)) gizmo.push_back({p.x, p.y});
  j["gizmo"] = {{"target", gizmo_target() == Target::kAttachment ? "attachment"
                           : gizmo_target() == Target::kVolume   ? "hit_volume"
                                                                 : "none"},
                {"points", gizmo}};
  // Where the drawn attachment's origin lands (the pose the renderer draws it with).
  if (gizmo_target() == Target::kAttachment) {
    const std::string& name = doc_.attachments[static_cast<std::size_t>(attachment_)].name;
    for (const character::LoadedAttachment& la : loaded_->attachments) {
      if (la.name != name) continue;
      const Vec3 p = render::project_to_image(frame.camera, frame.width, frame.height,
                                              Vec3(character::attachment_world(la, animator_->worlds())[3]));
      j["gizmo"]["attachment_px"] = {p.x, p.y};
    }
  }
  nlohmann::json fired = nlohmann::json::array();
  for (const Fired& f : fired_) fired.push_back({{"clip", f.clip}, {"name", f.name}, {"clip_time_s", f.clip_time_s}});
  j["fired"] = fired;
  j["preview"] = {{"transition", preview_.transition},      {"started", preview_.started},
                  {"in_transition", animator_->in_transition()}, {"weight", animator_->transition_weight()},
                  {"layer_clip", preview_.layer_clip},         {"layer_weight", preview_.layer_weight}};
  nlohmann::json widgets = nlohmann::json::object();
  for (const auto& [name, r] : widgets_) widgets[name] = {r[0], r[1], r[2], r[3]};
  j["widgets"] = widgets;
  return j;
}

// --- Input -----------------------------------------------------------------

bool CharacterTool::on_key(const KeyEvent& e, const ToolFrame& f) {
  const bool ctrl = (e.mods & GLFW_MOD_CONTROL) != 0, shift = (e.mods & GLFW_MOD_SHIFT) != 0;
  if (ctrl) {
    switch (e.key) {
      case GLFW_KEY_Z: shift ? redo() : undo(); return true;
      case GLFW_KEY_Y: redo(); return true;
      case GLFW_KEY_S:
        if (shift) {
          want_save_as_ = true;
        } else {
          save_noting(path_);
        }
        return true;
      case GLFW_KEY_N: new_clip_from_range(); return true;
      case GLFW_KEY_K: split_here(); return true;
      case GLFW_KEY_T: attach(model_field_, f.selected); return true;
      default: return false;
    }
  }
  const std::size_t n = loaded_->clips->clips().size();
  switch (e.key) {
    case GLFW_KEY_SPACE:
      if (!playing_ && duration_s() > 0.0 && time_s() >= duration_s() && !loaded_->clips->clips()[clip_].loop)
        seek(0.0);  // a one-shot clip at its end plays again from the start
      playing_ = !playing_;
      return true;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT: step_frames((e.key == GLFW_KEY_LEFT ? -1.0 : 1.0) * (shift ? 10.0 : 1.0)); return true;
    case GLFW_KEY_HOME: seek(0.0); return true;
    case GLFW_KEY_END: seek(duration_s()); return true;
    case GLFW_KEY_PAGE_UP:
    case GLFW_KEY_PAGE_DOWN:
      if (n > 1) select_clip((clip_ + (e.key == GLFW_KEY_PAGE_UP ? n - 1 : 1)) % n);
      return true;
    case GLFW_KEY_I: mark_in_ = current_frame(); return true;
    case GLFW_KEY_P: mark_out_ = current_frame(); return true;
    case GLFW_KEY_E: add_event_here(); return true;
    case GLFW_KEY_L:  // the clip's own loop flag, not the viewer's play mode
      if (clip_ < doc_.clips.size()) edit(character::set_clip_loop(doc_, clip_, !doc_.clips[clip_].loop));
      return true;
    default: return false;
  }
}

bool CharacterTool::on_mouse_button(int button, int action, int mods, double x, double y) {
  if (action == GLFW_RELEASE) {
    if (gizmo_button_ == button) {
      gizmo_button_ = -1;
      history_.end_coalescing();
      return true;
    }
    return false;
  }
  if ((mods & GLFW_MOD_CONTROL) == 0 || gizmo_target() == Target::kNone) return false;
  if (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT) return false;
  gizmo_button_ = button;
  mouse_x_ = x;
  mouse_y_ = y;
  history_.begin_coalescing();
  return true;
}

CharacterTool::Target CharacterTool::gizmo_target() const {
  if (gizmo_ == Target::kAttachment && attachment_ >= 0) return gizmo_;
  if (gizmo_ == Target::kVolume && volume_ >= 0) return gizmo_;
  return Target::kNone;
}

bool CharacterTool::on_cursor(double x, double y, const ToolFrame& f) {
  if (gizmo_button_ < 0) return false;
  const double dx = x - mouse_x_, dy = y - mouse_y_;
  mouse_x_ = x;
  mouse_y_ = y;
  gizmo_drag(dx, dy, f);
  return true;
}

// The gizmo target's frame: the bone world times the change of basis from the
// model file's own axes, in which the document's offsets are written
// (character::native_basis), and the target's origin in world space.
std::optional<std::pair<Mat4, Vec3>> CharacterTool::gizmo_frame() const {
  const Scene& sc = *loaded_->model;
  const std::string& bone = gizmo_target() == Target::kAttachment
                                ? doc_.attachments[static_cast<std::size_t>(attachment_)].bone
                                : doc_.hit_volumes[static_cast<std::size_t>(volume_)].bone;
  const std::int32_t b = sc.find_node(bone);
  if (b < 0 || static_cast<std::size_t>(b) >= animator_->worlds().size()) return std::nullopt;
  const Mat4 w = animator_->worlds()[static_cast<std::size_t>(b)] * character::native_basis(sc);
  Vec3 local(0.f);
  if (gizmo_target() == Target::kAttachment) {
    local = doc_.attachments[static_cast<std::size_t>(attachment_)].translation;
  } else {
    const character::HitVolume& h = doc_.hit_volumes[static_cast<std::size_t>(volume_)];
    local = h.shape == character::Shape::kCapsule ? (h.a + h.b) * 0.5f : h.center;
  }
  return std::make_pair(w, Vec3(w * Vec4(local, 1.f)));
}

void CharacterTool::gizmo_drag(double dx, double dy, const ToolFrame& f) {
  const auto frame = gizmo_frame();
  if (!frame) return;
  const auto& [bone, origin] = *frame;
  if (gizmo_button_ == GLFW_MOUSE_BUTTON_RIGHT) {
    // Rotate: horizontal motion turns about the offset's Z, vertical about its X (half a degree a pixel).
    if (gizmo_target() != Target::kAttachment) return;
    const character::Attachment& a = doc_.attachments[static_cast<std::size_t>(attachment_)];
    const Vec3 r = a.rotation_deg + Vec3(static_cast<float>(dy) * 0.5f, 0.f, static_cast<float>(dx) * 0.5f);
    edit(character::set_attachment_offset(doc_, static_cast<std::size_t>(attachment_), a.translation, r, a.scale));
    return;
  }
  // Move in the view plane: the mouse's motion at the target's depth, into the
  // bone's space in the file's axes (gizmo_frame).
  const Mat4& v = f.camera.view;
  const Vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
  const float depth = std::max(1e-4f, -(v * Vec4(origin, 1.f)).z);
  const float per_px = 2.f * depth * std::tan(f.camera.fov_y * 0.5f) / std::max(1.f, f.height);
  const Vec3 world_delta = (right * static_cast<float>(dx) - up * static_cast<float>(dy)) * per_px;
  const Vec3 d = glm::inverse(glm::mat3(bone)) * world_delta;
  if (gizmo_target() == Target::kAttachment) {
    const character::Attachment& a = doc_.attachments[static_cast<std::size_t>(attachment_)];
    edit(character::set_attachment_offset(doc_, static_cast<std::size_t>(attachment_), a.translation + d,
                                          a.rotation_deg, a.scale));
  } else {
    character::HitVolume g = doc_.hit_volumes[static_cast<std::size_t>(volume_)];
    if (g.shape == character::Shape::kCapsule) {
      g.a += d;
      g.b += d;
    } else {
      g.center += d;
    }
    edit(character::set_hit_volume_geometry(doc_, static_cast<std::size_t>(volume_), g));
  }
}

}  // namespace asekit::view
