// Binding a character file to its models (asekit/character/loaded.h).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>

#include "asekit/character/loaded.h"
#include "asekit/core/file.h"
#include "asekit/import/load.h"
#include "asekit/import/resolve.h"

namespace asekit::character {

namespace {

namespace fs = std::filesystem;

std::string show(std::string_view s) { return "\"" + printable(s) + "\""; }

// A frame printed without trailing zeros.
std::string frame_text(double f) {
  std::string s = std::to_string(f);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

struct Binder {
  LoadOptions options;  // once the model is loaded: its axes, for every other file
  Diagnostics& diags;  // the character file's
  Diagnostics& files;  // the model files' own diagnostics
  ModelCache& cache;
  LoadedCharacter& out;
  std::vector<anim::ClipSet::Source> sources;       // [0] = the model
  std::vector<std::size_t> doc_source;              // per sources entry > 0: animation_sources index
  // Every clip a character clip may name: "name" of the model, "prefix"+"name" of the sources.
  std::vector<std::pair<std::string, std::pair<std::int32_t, std::int32_t>>> named;

  SourceLoc at(const std::string& ptr) const { return out.doc.positions.at(ptr); }
  void error(std::string_view code, const std::string& ptr, std::string msg) { diags.error(code, at(ptr), std::move(msg)); }

  std::shared_ptr<const Scene> load_file(const std::string& written, const std::string& ptr, const char* what) {
    std::string why;
    const std::string path = resolve_contained(written, out.folder, options.search_dirs, &why);
    if (path.empty()) {
      error("character.path", ptr, std::string(what) + " " + show(written) + ": " + why);
      return nullptr;
    }
    auto scene = cache.get(path, options, files);
    if (!scene) error("character.source-load", ptr, std::string(what) + " " + show(written) + " could not be loaded");
    return scene;
  }

  std::int32_t node(const std::string& name, const std::string& ptr, const char* what) {
    const std::int32_t n = out.model->find_node(name);
    if (n == kNone) error("character.unknown-bone", ptr, std::string(what) + ": the model has no node named " + show(name));
    return n;
  }

  void load_sources() {
    sources.push_back({out.model, {}});
    for (std::size_t i = 0; i < out.model->animation.clips.size(); ++i)
      named.push_back({out.model->animation.clips[i].name, {0, static_cast<std::int32_t>(i)}});
    for (std::size_t i = 0; i < out.doc.animation_sources.size(); ++i) {
      const AnimationSource& s = out.doc.animation_sources[i];
      const std::string ptr = "/animation_sources/" + std::to_string(i) + "/file";
      if (s.file.empty()) continue;
      auto scene = load_file(s.file, ptr, "animation source");
      if (!scene) continue;
      const auto index = static_cast<std::int32_t>(sources.size());
      sources.push_back({scene, anim::ClipSet::map_nodes_by_name(*out.model, *scene)});
      doc_source.push_back(i);
      for (std::size_t c = 0; c < scene->animation.clips.size(); ++c)
        named.push_back({s.prefix + scene->animation.clips[c].name, {index, static_cast<std::int32_t>(c)}});
    }
  }

  // The view of doc clip `ci` and its event order.
  anim::ClipView view(std::size_t ci, std::vector<std::size_t>& ids) {
    const Clip& c = out.doc.clips[ci];
    const std::string ptr = "/clips/" + std::to_string(ci);
    anim::ClipView v;
    v.name = c.name;
    v.loop = c.loop;
    v.speed = c.speed;
    v.root_motion = c.root_motion;
    if (c.source.empty() && !out.model->animation.clips.empty()) {
      v.source = 0, v.source_clip = 0;
    } else if (!c.source.empty()) {
      for (const auto& [name, where] : named) {
        if (name == c.source && v.source < 0) v.source = where.first, v.source_clip = where.second;
      }
      if (v.source < 0) error("character.unknown-source", ptr + "/source", "no source clip named " + show(c.source));
    }
    double fps = 30.0, first = 0.0, last = 0.0;
    if (v.source >= 0) {
      const Scene& s = *sources[static_cast<std::size_t>(v.source)].scene;
      const asekit::Clip& sc = s.animation.clips[static_cast<std::size_t>(v.source_clip)];
      fps = s.time.frames_per_second > 0.0 ? s.time.frames_per_second : 30.0;
      first = sc.start_s * fps, last = sc.end_s * fps;
    }
    double start = c.start_frame.value_or(first), end = c.end_frame.value_or(last);
    check_frames(c, ptr, first, last, v.source >= 0);
    start = std::clamp(start, first, last), end = std::clamp(end, start, last);
    v.start_s = start / fps, v.end_s = end / fps;
    ids.resize(c.events.size());
    std::iota(ids.begin(), ids.end(), std::size_t{0});
    std::stable_sort(ids.begin(), ids.end(), [&](std::size_t a, std::size_t b) { return c.events[a].frame < c.events[b].frame; });
    for (std::size_t id : ids) v.event_times_s.push_back(std::clamp((c.events[id].frame - start) / fps, 0.0, v.duration_s()));
    for (std::size_t e = 0; e < c.events.size(); ++e) {
      if (!c.events[e].bone.empty()) node(c.events[e].bone, ptr + "/events/" + std::to_string(e) + "/bone", "event bone");
    }
    return v;
  }

  void check_frames(const Clip& c, const std::string& ptr, double first, double last, bool bound) {
    if (!bound) return;
    const double eps = 1e-6 * std::max(1.0, std::abs(last));
    const auto check = [&](const std::optional<double>& f, const char* key) {
      if (f && (*f < first - eps || *f > last + eps))
        error("character.range", ptr + "/" + key,
              std::string(key) + " " + frame_text(*f) + " is outside the source clip's frames " + frame_text(first) +
                  ".." + frame_text(last));
    };
    check(c.start_frame, "start_frame");
    check(c.end_frame, "end_frame");
  }

  void report_unbound(const anim::ClipSet& set) {
    for (std::size_t s = 1; s < sources.size(); ++s) {
      const std::size_t n = set.unbound_tracks(s);
      if (n == 0) continue;
      const std::size_t doc = doc_source[s - 1];
      diags.warning("character.unbound-tracks", at("/animation_sources/" + std::to_string(doc) + "/file"),
                    std::to_string(n) + " tracks of " + show(out.doc.animation_sources[doc].file) +
                        " animate nodes the model lacks; ignored");
    }
  }

  void bind_clips() {
    load_sources();
    std::vector<anim::ClipView> views;
    out.event_ids.resize(out.doc.clips.size());
    for (std::size_t i = 0; i < out.doc.clips.size(); ++i) views.push_back(view(i, out.event_ids[i]));
    std::int32_t root = -1;
    if (!out.doc.root_bone.empty()) root = node(out.doc.root_bone, "/root_bone", "root_bone");
    out.clips = anim::ClipSet::create(out.model, sources, std::move(views), root);
    report_unbound(*out.clips);
  }

  // Every node under an include root (the root too) minus every node under an exclude root.
  std::vector<std::int32_t> mask_nodes(std::size_t mi) {
    const Mask& m = out.doc.masks[mi];
    const Scene& s = *out.model;
    const std::string ptr = "/masks/" + std::to_string(mi);
    std::vector<signed char> state(s.nodes.size(), 0);  // 1 included, -1 excluded
    const auto mark = [&](const std::vector<std::string>& roots, const char* key, signed char value) {
      for (std::size_t r = 0; r < roots.size(); ++r) {
        const std::int32_t n = node(roots[r], ptr + "/" + key + "/" + std::to_string(r), "mask root");
        if (n == kNone) continue;
        // Scene::order is parents first: one pass marks whole subtrees.
        std::vector<bool> under(s.nodes.size(), false);
        under[static_cast<std::size_t>(n)] = true;
        for (std::int32_t i : s.order) {
          const std::int32_t p = s.nodes[static_cast<std::size_t>(i)].parent;
          if (p != kNone && under[static_cast<std::size_t>(p)]) under[static_cast<std::size_t>(i)] = true;
        }
        for (std::size_t i = 0; i < under.size(); ++i) {
          if (under[i] && (value < 0 || state[i] == 0)) state[i] = value;
        }
      }
    };
    mark(m.include, "include", 1);
    mark(m.exclude, "exclude", -1);
    std::vector<std::int32_t> nodes;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (state[i] > 0) nodes.push_back(static_cast<std::int32_t>(i));
    }
    return nodes;
  }

  void bind_attachments() {
    for (std::size_t i = 0; i < out.doc.attachments.size(); ++i) {
      const Attachment& a = out.doc.attachments[i];
      const std::string ptr = "/attachments/" + std::to_string(i);
      LoadedAttachment la;
      la.name = a.name;
      la.bone = a.bone.empty() ? kNone : node(a.bone, ptr + "/bone", "attachment bone");
      if (a.model.empty() || la.bone == kNone) continue;
      la.model = load_file(a.model, ptr + "/model", "attachment model");
      if (!la.model) continue;
      // Written in the model file's own axes: conjugated into the loaded ones.
      const Mat4 basis = native_basis(*out.model);
      la.offset = basis * offset_matrix(a.translation, a.rotation_deg, a.scale) * glm::inverse(basis);
      la.clips = anim::ClipSet::from_scene(la.model);
      out.attachments.push_back(std::move(la));
    }
    for (std::size_t i = 0; i < out.doc.hit_volumes.size(); ++i) {
      const HitVolume& h = out.doc.hit_volumes[i];
      if (h.bone.empty()) continue;
      const std::int32_t b = node(h.bone, "/hit_volumes/" + std::to_string(i) + "/bone", "hit volume bone");
      if (b != kNone) out.hit_volumes.push_back({i, b});
    }
  }
};

}  // namespace

std::shared_ptr<const Scene> ModelCache::get(const std::string& canonical_path, const LoadOptions& options,
                                             Diagnostics& diags) {
  const bool axes_from_format = options.axes_from_format;
  const Axes axes = options.axes;
  const std::vector<std::string>& search_dirs = options.search_dirs;
  const std::string key = canonical_path + (axes_from_format ? std::string("\n*") : std::string("\n") + std::string(to_string(axes))) +
                          "\n" + options.encoding + "\n" + std::to_string(options.ticks_per_second) + "\n" +
                          (options.up ? to_string(*options.up) : "");
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = scenes_.find(key); it != scenes_.end()) return it->second;
  ImportOptions opt;
  opt.axes = axes;
  opt.axes_from_format = axes_from_format;
  opt.model_path = canonical_path;
  opt.search_paths = search_dirs;
  opt.encoding = options.encoding;
  opt.ticks_per_second = options.ticks_per_second;
  auto scene = std::make_shared<Scene>();
  Diagnostics d(canonical_path);
  const bool ok = load_model_file(canonical_path, opt, *scene, d);
  if (ok && options.up) reorient_up(*scene, native_axes(scene->format), *options.up);
  diags.append(d);
  std::shared_ptr<const Scene> result = ok ? std::shared_ptr<const Scene>(std::move(scene)) : nullptr;
  scenes_[key] = result;
  return result;
}

std::size_t ModelCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return scenes_.size();
}

Mat4 offset_matrix(const Vec3& translation, const Vec3& rotation_deg, float scale) {
  // Column-vector (glm) terms: T · Rz · Ry · Rx · S, i.e. S first.
  Mat4 m = glm::translate(Mat4(1.f), translation);
  m = glm::rotate(m, glm::radians(rotation_deg.z), Vec3(0.f, 0.f, 1.f));
  m = glm::rotate(m, glm::radians(rotation_deg.y), Vec3(0.f, 1.f, 0.f));
  m = glm::rotate(m, glm::radians(rotation_deg.x), Vec3(1.f, 0.f, 0.f));
  return glm::scale(m, Vec3(scale));
}

Axes native_axes(const Scene& model) { return asekit::native_axes(model.format); }

Mat4 native_basis(const Scene& model) {
  // Column i: the image of the native axis i; both conversions are signed
  // permutations, so this is exact and orthonormal.
  const Axes native = native_axes(model);
  Mat4 b(1.f);
  for (int i = 0; i < 3; ++i) {
    Vec3 e(0.f);
    e[i] = 1.f;
    b[i] = Vec4(convert_point(model.axes, to_max_point(native, e)), 0.f);
  }
  return b;
}

WorldShape pose_hit_volume(const LoadedCharacter& c, const LoadedHitVolume& h, std::span<const Mat4> worlds) {
  const HitVolume& doc = c.doc.hit_volumes[h.index];
  if (h.bone < 0 || static_cast<std::size_t>(h.bone) >= worlds.size()) return pose_hit_volume(doc, native_basis(*c.model));
  return pose_hit_volume(doc, worlds[static_cast<std::size_t>(h.bone)] * native_basis(*c.model));
}

Mat4 attachment_world(const LoadedAttachment& a, std::span<const Mat4> worlds) {
  if (a.bone < 0 || static_cast<std::size_t>(a.bone) >= worlds.size()) return a.offset;
  return worlds[static_cast<std::size_t>(a.bone)] * a.offset;
}

WorldShape pose_hit_volume(const HitVolume& h, const Mat4& bone_world) {
  WorldShape w;
  w.shape = h.shape;
  const auto point = [&](const Vec3& p) { return Vec3(bone_world * Vec4(p, 1.f)); };
  const float scale = std::max({glm::length(Vec3(bone_world[0])), glm::length(Vec3(bone_world[1])),
                                glm::length(Vec3(bone_world[2]))});
  w.center = point(h.center);
  w.radius = h.radius * scale;
  w.a = point(h.a);
  w.b = point(h.b);
  const Mat4 rot = offset_matrix(Vec3(0.f), h.rotation_deg, 1.f);
  for (int i = 0; i < 3; ++i) {
    Vec3 axis(0.f);
    axis[i] = h.half_extents[i];
    w.axes[static_cast<std::size_t>(i)] = Vec3(bone_world * (rot * Vec4(axis, 0.f)));
  }
  return w;
}

namespace {

// A circle of `radius` around `c` in the plane spanned by unit vectors u and v.
void circle(const Vec3& c, const Vec3& u, const Vec3& v, float radius, std::vector<std::pair<Vec3, Vec3>>& out) {
  constexpr int kSegments = 24;
  const auto at = [&](int i) {
    const float a = 6.2831853f * static_cast<float>(i) / kSegments;
    return c + radius * (std::cos(a) * u + std::sin(a) * v);
  };
  for (int i = 0; i < kSegments; ++i) out.emplace_back(at(i), at(i + 1));
}

}  // namespace

void hit_volume_lines(const WorldShape& w, std::vector<std::pair<Vec3, Vec3>>& out) {
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  if (w.shape == Shape::kBox) {
    const auto corner = [&](int i) {
      return w.center + ((i & 1) ? 1.f : -1.f) * w.axes[0] + ((i & 2) ? 1.f : -1.f) * w.axes[1] +
             ((i & 4) ? 1.f : -1.f) * w.axes[2];
    };
    for (int i = 0; i < 8; ++i) {
      for (int bit : {1, 2, 4}) {
        if (!(i & bit)) out.emplace_back(corner(i), corner(i | bit));
      }
    }
    return;
  }
  if (w.shape == Shape::kSphere) {
    circle(w.center, x, y, w.radius, out);
    circle(w.center, y, z, w.radius, out);
    circle(w.center, z, x, w.radius, out);
    return;
  }
  const Vec3 d = w.b - w.a;
  const float len = glm::length(d);
  const Vec3 axis = len > 1e-12f ? d / len : y;
  Vec3 u = glm::cross(axis, std::abs(axis.x) < 0.9f ? x : y);
  u = glm::normalize(u);
  const Vec3 v = glm::cross(axis, u);
  circle(w.a, u, v, w.radius, out);
  circle(w.b, u, v, w.radius, out);
  for (const Vec3& side : {u, -u, v, -v}) out.emplace_back(w.a + w.radius * side, w.b + w.radius * side);
}

bool load_character(const std::string& path, const LoadOptions& options, LoadedCharacter& out, Diagnostics& diags) {
  out = LoadedCharacter{};
  out.path = path;
  Diagnostics doc_diags(path);
  std::string bytes, err;
  if (!read_file(path, bytes, &err)) {
    doc_diags.error("character.open", {}, "cannot read: " + err);
    diags.append(doc_diags);
    return false;
  }
  Character doc;
  const bool parsed = parse_character(bytes, doc, doc_diags);
  diags.append(doc_diags);
  if (!parsed) return false;
  return bind_character(std::move(doc), path, options, out, diags);
}

bool bind_character(Character doc, const std::string& path, const LoadOptions& options, LoadedCharacter& out,
                    Diagnostics& diags) {
  out = LoadedCharacter{};
  out.path = path;
  out.doc = std::move(doc);
  Diagnostics doc_diags(path), file_diags;
  std::error_code ec;
  out.folder = fs::weakly_canonical(fs::absolute(path, ec).parent_path(), ec).string();
  ModelCache own;
  Binder b{options, doc_diags, file_diags, options.cache ? *options.cache : own, out, {}, {}, {}};
  if (!out.doc.model.empty()) out.model = b.load_file(out.doc.model, "/model", "model");
  const bool ok = out.model != nullptr;
  if (ok) {
    // Sources and attachments share the model's axes, whatever their own format's.
    b.options.axes = out.model->axes;
    b.options.axes_from_format = false;
    b.bind_clips();
    for (std::size_t i = 0; i < out.doc.masks.size(); ++i) out.masks.push_back(b.mask_nodes(i));
    b.options.up.reset();  // attached models are placed by their offsets, not turned
    b.bind_attachments();
  }
  diags.append(doc_diags);
  diags.append(file_diags);
  return ok;
}

}  // namespace asekit::character
