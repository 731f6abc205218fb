// asekit render FILE -o OUT.png: headless pictures of a model (docs/cli.md).
// Single frames, sequences (--frames A:B[:STEP] with {frame} in OUT) and a
// contact sheet (--contact-sheet N). No display or X server needed.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "asekit/anim/crowd.h"
#include "asekit/core/file.h"
#include "asekit/render/offline.h"
#include "cli_common.h"
#include "cli_pose.h"

namespace asekit::cli {

namespace {

struct RenderArgs {
  InputOptions in;
  std::string output;
  std::optional<double> frame;
  std::optional<double> time_s;
  std::string frames;
  int contact_sheet = 0;
  int columns = 0;
  std::string size = "640x480";
  std::string camera = "auto";
  std::string clip;
  PoseArgs pose;
  int crowd = 0;
  std::string crowd_draw = "instanced";  // or "separate" (one draw per instance and submesh)
  std::string show_weights;  // bone (node) name: colour skinned meshes by its weights
  bool hit_volumes = false;  // a character's hit volumes as wireframes
  bool wireframe = false, skeleton = false, no_grid = false, world_axes = false, bounds = false,
       normals = false, no_gizmos = false, no_shading = false;
  std::string background;
  int samples = 4;
  std::string camera_json;  // --camera-json: the camera of a single image, for scripts
};

struct FrameRange {
  double first = 0, last = 0, step = 1;
};

std::optional<FrameRange> parse_range(const std::string& s) {
  FrameRange r;
  double v[3] = {0, 0, 1};
  int n = 0;
  std::size_t pos = 0;
  while (n < 3) {
    const std::size_t colon = s.find(':', pos);
    const std::string part = s.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    try {
      std::size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v[n])) return std::nullopt;
    } catch (...) {
      return std::nullopt;
    }
    ++n;
    if (colon == std::string::npos) break;
    pos = colon + 1;
  }
  if (n < 2 || v[2] <= 0 || v[1] < v[0]) return std::nullopt;
  r.first = v[0];
  r.last = v[1];
  r.step = v[2];
  return r;
}

// {frame} → the frame number, zero-padded to 4 digits so sequences sort.
std::string frame_name(const std::string& pattern, double frame) {
  std::string num = frame == std::floor(frame) ? fmt::format("{:04d}", static_cast<long long>(frame))
                                               : fmt::format("{:g}", frame);
  std::string out = pattern;
  for (std::size_t p = out.find("{frame}"); p != std::string::npos; p = out.find("{frame}", p + num.size())) {
    out.replace(p, 7, num);
  }
  return out;
}

bool write(const std::string& path, const image::Image& img) {
  std::string err;
  if (!image::write_png_file(path, img, &err)) {
    file_error(path, "cli.write", "cannot write image: " + err);
    return false;
  }
  std::printf("%s\n", path.c_str());
  return true;
}

// A contact sheet cell's label, drawn into its top-left corner on a dark band,
// scaled with the cell (about 1/16 of its height).
void label_cell(image::Image& cell, const std::string& text) {
  const int scale = std::max(1, cell.height / 192);
  const image::TextSize size = image::text_size(text, scale);
  const int pad = 2 * scale;
  image::fill_rect(cell, 0, 0, size.width + 2 * pad, size.height + pad, 0x101214ff);
  image::draw_text(cell, pad, pad, text, scale, 0xf0f0f0ff);
}

std::string cell_label(double frame, double time_s) {
  return fmt::format("frame {:g}  {:.2f} s", std::round(frame * 100.0) / 100.0, time_s);
}

// The camera of one image as JSON (docs/cli.md): matrices in row-vector layout
// as everywhere in asekit's JSON, clip = [x y z 1] · view · projection.
bool write_camera_json(const std::string& path, const render::ViewCamera& cam, int w, int h, double time_s) {
  nlohmann::json j;
  j["width"] = w;
  j["height"] = h;
  j["time_s"] = time_s;
  j["view"] = matrix_json(cam.view);
  j["projection"] = matrix_json(cam.projection(static_cast<float>(w) / static_cast<float>(h)));
  j["eye"] = vec_json(cam.eye);
  j["fov_y"] = cam.fov_y;
  std::string err;
  if (!write_file_atomic(path, j.dump(1) + "\n", &err)) {
    file_error(path, "cli.write", "cannot write: " + err);
    return false;
  }
  return true;
}

// A character: its clip poses the model, attachments are drawn on their bones
// (their own first clip looping on the same time), hit volumes as wireframes.
// Returns the clip's pose function for HeadlessRenderer::set_pose (empty when
// the clip is unknown, with a message).
render::HeadlessRenderer::PoseFn pose_character(const LoadedInput& m, const RenderArgs& a, render::RenderOptions& ro,
                                                std::int32_t& clip) {
  clip = a.clip.empty() ? 0 : m.clips->find_clip(a.clip);
  if (clip < 0 || static_cast<std::size_t>(clip) >= m.clips->clips().size()) {
    std::vector<std::string> names;
    for (const anim::ClipView& v : m.clips->clips()) names.push_back(v.name);
    usage_error(unknown_name_message("clip", a.clip, names, false));
    return {};
  }
  const auto c = static_cast<std::size_t>(clip);
  auto set = m.clips;
  render::HeadlessRenderer::PoseFn pose = [set, c](double t, std::span<Mat4> locals, std::span<Mat4> worlds) {
    return set->sample(c, t, locals, worlds);
  };
  ro.range = std::make_pair(0.0, set->clips()[c].duration_s());
  for (const character::LoadedAttachment& at : m.character->attachments) {
    render::RenderOptions::Attached ra;
    ra.scene = at.model;
    ra.place = [at](std::span<const Mat4> worlds) { return character::attachment_world(at, worlds); };
    auto own = at.clips;
    auto own_locals = std::make_shared<std::vector<Mat4>>(own->node_count());
    ra.pose = [own, own_locals](double t, std::span<Mat4> worlds) {
      const double d = own->clips().empty() ? 0.0 : own->clips()[0].duration_s();
      return !own->clips().empty() && own->sample(0, d > 0.0 ? std::fmod(std::max(t, 0.0), d) : 0.0, *own_locals, worlds);
    };
    ro.attached.push_back(std::move(ra));
  }
  if (a.hit_volumes) {
    auto character = m.character;
    ro.lines = [character](std::span<const Mat4> worlds, std::vector<std::pair<Vec3, Vec3>>& out) {
      for (const character::LoadedHitVolume& h : character->hit_volumes)
        character::hit_volume_lines(character::pose_hit_volume(*character, h, worlds), out);
    };
  }
  return pose;
}

// `--crowd N`: N instances on a square grid, each with its own Animator playing the
// clip from a staggered start (anim/crowd.h), updated in parallel, then advanced by
// t seconds; drawn as N GPU-skinned instances (instanced, or one after another).
image::Image render_crowd(render::HeadlessRenderer& r, const std::shared_ptr<const Scene>& scene, std::size_t clip,
                          int count, double t, render::InstanceDrawing drawing) {
  auto set = anim::ClipSet::from_scene(scene);
  std::vector<anim::Animator> crowd;
  crowd.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) crowd.emplace_back(set, 0);
  anim::stagger(crowd, clip < set->clips().size() ? clip : 0);
  anim::CrowdUpdater().update(crowd, t);
  const Bounds& one = r.bounds();
  const Vec3 size = one.empty() ? Vec3(1.f) : one.max - one.min;
  const float spacing = 1.25f * std::max({size.x, size.z, 1e-3f});  // rendering is Y up
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  std::vector<render::DrawInstance> draws(static_cast<std::size_t>(count));
  Bounds box;
  for (int i = 0; i < count; ++i) {
    const float half = static_cast<float>(cols - 1) / 2.f;
    const Vec3 offset(spacing * (static_cast<float>(i % cols) - half), 0.f,
                      spacing * (static_cast<float>(i / cols) - half));
    render::DrawInstance& d = draws[static_cast<std::size_t>(i)];
    d.model = &r.gpu();
    d.worlds = crowd[static_cast<std::size_t>(i)].worlds();
    d.placement = glm::translate(Mat4(1.f), offset);
    d.time_s = t;
    if (!one.empty()) box.add(one.min + offset), box.add(one.max + offset);
  }
  return r.render_instances(draws, box, drawing);
}

// --size, --background, --frames, --contact-sheet and the display switches into
// `ro` (and the frame range); false after a usage message.
bool render_options(const RenderArgs& a, render::RenderOptions& ro, std::optional<FrameRange>& range) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 1 || h < 1 ||
      w > 16384 || h > 16384) {
    usage_error("--size must be WxH (pixels; per cell with --contact-sheet), e.g. 640x480");
    return false;
  }
  ro.width = w;
  ro.height = h;
  if (!a.background.empty()) {
    ro.background = render::parse_hex_color(a.background);
    if (!ro.background) {
      usage_error("--background must be RRGGBB (hex), e.g. 202830");
      return false;
    }
  }
  if (!a.frames.empty()) {
    range = parse_range(a.frames);
    if (!range) {
      usage_error("--frames must be A:B or A:B:STEP with A <= B and STEP > 0");
      return false;
    }
    if (a.output.find("{frame}") == std::string::npos) {
      usage_error("with --frames the output name must contain {frame}");
      return false;
    }
  }
  if (a.contact_sheet < 0 || a.contact_sheet > 1024) {
    usage_error("--contact-sheet takes 1..1024 frames");
    return false;
  }
  ro.camera = a.camera;
  ro.overlays.grid = !a.no_grid;
  ro.overlays.wireframe = a.wireframe;
  ro.overlays.skeleton = a.skeleton;
  ro.overlays.axes = a.world_axes;
  ro.overlays.bounds = a.bounds;
  ro.overlays.normals = a.normals;
  ro.overlays.gizmos = !a.no_gizmos;
  ro.shaded = !a.no_shading;
  ro.samples = a.samples;
  // The import has already warned about texture paths it could not resolve.
  ro.warn_unresolved_textures = false;
  return true;
}

// --clip (a character's clip poses the model: `character_pose`, `character_clip`),
// --hit-volumes and --show-weights checked against the loaded input; false after
// a usage message.
bool scene_options(const LoadedInput& m, const RenderArgs& a, render::RenderOptions& ro,
                   render::HeadlessRenderer::PoseFn& character_pose, std::int32_t& character_clip) {
  const Scene& scene = *m.scene;
  if (m.character) {
    character_pose = pose_character(m, a, ro, character_clip);
    if (!character_pose) return false;
  } else if (!a.clip.empty()) {
    bool found = false;
    for (std::size_t i = 0; i < scene.animation.clips.size(); ++i) {
      if (scene.animation.clips[i].name == a.clip) {
        ro.clip_index = i;
        found = true;
      }
    }
    if (!found) {
      std::vector<std::string> names;
      for (const Clip& c : scene.animation.clips) names.push_back(c.name);
      usage_error(unknown_name_message("clip", a.clip, names, false));
      return false;
    }
  }
  if (a.hit_volumes && !m.character) {
    usage_error("--hit-volumes needs a character file");
    return false;
  }
  if (a.show_weights.empty()) return true;
  ro.weight_joint = scene.find_node(a.show_weights);
  bool is_joint = false;
  for (const Skin& skin : scene.skins) {
    is_joint |= std::find(skin.joints.begin(), skin.joints.end(), ro.weight_joint) != skin.joints.end();
  }
  if (ro.weight_joint != kNone && is_joint) return true;
  std::vector<std::string> names;
  for (const Skin& skin : scene.skins)
    for (std::int32_t j : skin.joints)
      if (j >= 0 && static_cast<std::size_t>(j) < scene.nodes.size()) names.push_back(scene.nodes[static_cast<std::size_t>(j)].name);
  usage_error("--show-weights: " + unknown_name_message("bone", a.show_weights, names, true));
  return false;
}

// --pose: the recipe poses every image; false after a usage message.
bool set_pose_recipe(render::HeadlessRenderer& r, const LoadedInput& m, const RenderArgs& a,
                     const render::RenderOptions& ro, std::int32_t character_clip) {
  const Scene& scene = *m.scene;
  bool bad_pose = false;
  const Clip* clip = ro.clip_index < scene.animation.clips.size() ? &scene.animation.clips[ro.clip_index] : nullptr;
  // A character's time is its clip's own (0..duration); a model's the scene timeline.
  std::optional<PoseRecipe> recipe = m.character ? make_recipe(m, character_clip, a.pose, bad_pose)
                                                 : make_recipe(scene, clip, a.pose, bad_pose);
  if (bad_pose) return false;
  auto shared = std::make_shared<PoseRecipe>(std::move(*recipe));
  const bool own_time = m.character != nullptr;
  r.set_pose([shared, own_time](double time_s, std::span<Mat4> locals, std::span<Mat4> worlds) {
    return shared->evaluate(own_time ? time_s : time_s - shared->base_start_s(), locals, worlds);
  });
  return true;
}

// --contact-sheet: --size is per cell; the figure is framed on its posed
// vertices over the sheet's frames (centred, filling the cell), each cell labelled.
int render_contact_sheet(render::HeadlessRenderer& r, const LoadedInput& m, const RenderArgs& a,
                         std::int32_t character_clip, double fps) {
  const std::vector<double> times = render::spread_times(r.start_s(), r.end_s(), a.contact_sheet);
  if (a.camera == "auto") r.frame_times(times);
  const double frame_fps = character_clip >= 0 ? clip_fps(*m.clips, character_clip) : fps;
  std::vector<image::Image> frames;
  for (double t : times) {
    frames.push_back(r.render(t));
    label_cell(frames.back(), cell_label(t * frame_fps, t));
  }
  const int cols = a.columns > 0 ? a.columns
                                 : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(a.contact_sheet))));
  const image::Image sheet = image::make_contact_sheet(frames, cols, 4, 0x101214ff);
  if (!write(a.output, sheet)) return kExitLoadFailed;
  return exit_code(m, a.in);
}

// --frames A:B[:STEP], one PNG per frame. Counted, not accumulated, so a
// fractional step cannot drift past B.
int render_sequence(render::HeadlessRenderer& r, const LoadedInput& m, const RenderArgs& a, const FrameRange& range,
                    double fps) {
  const auto count = static_cast<long long>(std::floor((range.last - range.first) / range.step + 1e-9)) + 1;
  for (long long i = 0; i < count; ++i) {
    const double f = range.first + static_cast<double>(i) * range.step;
    if (!write(frame_name(a.output, f), r.render(f / fps))) return kExitLoadFailed;
  }
  return exit_code(m, a.in);
}

int run_render(RenderArgs a) {
  render::RenderOptions ro;
  std::optional<FrameRange> range;
  if (!render_options(a, ro, range)) return kExitUsage;

  // Rendering needs right-handed Y up.
  a.in.axes = "gl";
  LoadedInput m = load_input(a.in);
  if (!m.ok) return exit_code(m, a.in);
  std::shared_ptr<const Scene> scene = m.scene;
  render::HeadlessRenderer::PoseFn character_pose;
  std::int32_t character_clip = -1;
  if (!scene_options(m, a, ro, character_pose, character_clip)) return kExitUsage;
  Diagnostics rdiags(a.in.path);
  std::string err;
  auto r = render::HeadlessRenderer::create(scene, ro, rdiags, &err);
  print_diagnostics(rdiags);
  if (!r) {
    const bool usage = err.rfind("no camera named", 0) == 0;
    if (usage) usage_error("--camera: " + err);
    else file_error(a.in.path, "cli.render", err);
    return usage ? kExitUsage : kExitLoadFailed;
  }
  if (character_pose) r->set_pose(character_pose);
  if (a.pose.given() && !set_pose_recipe(*r, m, a, ro, character_clip)) return kExitUsage;
  const double fps = scene->time.frames_per_second > 0 ? scene->time.frames_per_second : 30.0;
  if (a.crowd > 0) {
    double t = 0.0;
    if (a.frame) t = *a.frame / fps;
    if (a.time_s) t = *a.time_s;
    const auto drawing =
        a.crowd_draw == "separate" ? render::InstanceDrawing::kSeparate : render::InstanceDrawing::kInstanced;
    if (!write(a.output, render_crowd(*r, scene, ro.clip_index, a.crowd, t, drawing))) return kExitLoadFailed;
    return exit_code(m, a.in);
  }
  if (a.contact_sheet > 0) return render_contact_sheet(*r, m, a, character_clip, fps);
  if (range) return render_sequence(*r, m, a, *range, fps);
  double t = r->start_s();
  if (a.frame) t = *a.frame / fps;
  if (a.time_s) t = *a.time_s;
  if (!write(a.output, r->render(t))) return kExitLoadFailed;
  if (!a.camera_json.empty() && !write_camera_json(a.camera_json, r->camera(t), ro.width, ro.height, t)) {
    return kExitLoadFailed;
  }
  return exit_code(m, a.in);
}

}  // namespace

void register_render(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = root.add_subcommand("render", "Render a model to PNG without a display (headless OpenGL)");
  add_input_options(*cmd, args->in, false);
  add_up_option(*cmd, args->in.up);
  cmd->add_option("-o,--output", args->output, "Output PNG (with --frames: must contain {frame})")->required();
  auto* f = cmd->add_option("--frame", args->frame, "Frame to render (fractional allowed; default: the clip's first)")->check(kFinite);
  auto* t = cmd->add_option("--time", args->time_s, "Time in seconds on the clip's timeline")->check(kFinite);
  auto* fr = cmd->add_option("--frames", args->frames, "Sequence A:B[:STEP] of frames, {frame} in OUT (zero-padded to 4)");
  auto* cs = cmd->add_option("--contact-sheet", args->contact_sheet,
                             "One PNG with N frames of the clip in a grid (each cell --size, labelled with its frame and "
                             "time; the figure framed to fill the cells)");
  f->excludes(t);
  fr->excludes(f)->excludes(t)->excludes(cs);
  cs->excludes(f)->excludes(t);
  cmd->add_option("--columns", args->columns, "Contact sheet columns (default: about the square root of N)");
  cmd->add_option("--size", args->size,
                  "Image size WxH in pixels (default 640x480); with --contact-sheet the size of EACH cell");
  cmd->add_option("--camera-json", args->camera_json,
                  "Also write the camera of the (single) image as JSON: view and projection matrices (docs/cli.md)")
      ->excludes(fr)
      ->excludes(cs);
  cmd->add_option("--camera", args->camera, "auto (frames the animated model) or a camera node's name");
  cmd->add_option("--clip", args->clip, "Clip to play (a character's clip for a character file; default: the first)");
  add_pose_options(*cmd, args->pose);
  auto* crowd = cmd->add_option("--crowd", args->crowd,
                                "Draw N instances on a grid, each with its own animator on a staggered clock (1..10000)")
                    ->check(CLI::Range(1, 10000))
                    ->excludes(fr)
                    ->excludes(cs);
  cmd->add_option("--crowd-draw", args->crowd_draw,
                  "How --crowd draws: instanced (default; one draw per submesh for all instances) or separate")
      ->check(CLI::IsMember({"instanced", "separate"}))
      ->needs(crowd);
  cmd->add_option("--show-weights", args->show_weights,
                  "Colour skinned meshes by their weights for this bone (blue 0, green, red 1)");
  cmd->add_flag("--wireframe", args->wireframe, "Draw mesh edges over the shaded model");
  cmd->add_flag("--hit-volumes", args->hit_volumes, "Draw a character's hit volumes as wireframes");
  cmd->add_flag("--no-shading", args->no_shading, "Edges only (with --wireframe or alone)");
  cmd->add_flag("--skeleton", args->skeleton, "Draw the node hierarchy as lines and joint markers");
  cmd->add_flag("--no-grid", args->no_grid, "No ground grid");
  cmd->add_flag("--world-axes", args->world_axes, "Draw the world X/Y/Z axes at the origin");
  cmd->add_flag("--bounds", args->bounds, "Draw each mesh's bounding box");
  cmd->add_flag("--normals", args->normals, "Draw vertex normals");
  cmd->add_flag("--no-gizmos", args->no_gizmos, "Hide helper, shape, camera and light gizmos");
  cmd->add_option("--background", args->background, "Background colour RRGGBB (hex, sRGB)");
  cmd->add_option("--samples", args->samples, "Multisampling samples (default 4, 0 = off)");
  cmd->callback([args, &run] { run = [args] { return run_render(*args); }; });
}

}  // namespace asekit::cli
