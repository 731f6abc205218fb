// asekit/render/offline.h — headless rendering of one Scene to images: what
// `asekit render`, the golden tests and the README screenshots use.
//
// Owns a headless context (asekit/render/context.h), a Renderer and the
// Scene's GPU buffers; render(t) evaluates the pose at t seconds (scene
// timeline, asekit/anim/time.h) and returns the image. The auto camera is
// framed once on the clip's ANIMATED bounds (animated_bounds, sampled at
// every frame up to 256 samples) so the model never leaves the image during
// the animation and a sequence does not jitter.
// Thread safety: one thread; the object's GL context is current on it.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/core/diagnostics.h"
#include "asekit/image/image.h"
#include "asekit/render/renderer.h"
#include "asekit/scene/scene.h"

namespace asekit::render {

struct RenderOptions {
  int width = 640, height = 480;      // pixels
  std::string camera = "auto";        // "auto" or the name of a camera node
  Overlays overlays;                  // grid on, the rest off by default
  bool shaded = true;
  std::optional<Vec3> background;     // sRGB 0..1; default dark blue-grey
  int samples = 4;                    // MSAA
  std::size_t clip_index = 0;         // Scene::animation.clips index
  float yaw = 0.6f, pitch = 0.35f;    // auto camera direction (OrbitCamera)
  // Also warn for maps the importer could not resolve (it has warned already
  // when it resolved textures; the CLI turns this off to warn once).
  bool warn_unresolved_textures = true;
  // Bone weight colours for one joint (a Scene node index; FrameSettings::weight_joint), or kNone.
  std::int32_t weight_joint = kNone;
  // GPU skinning palette size (SceneGpu::create); smaller skins are split.
  std::uint32_t palette_size = kPaletteCapacity;

  // The time range start_s() / end_s() report when the caller poses the model
  // itself (set_pose; e.g. a character clip's 0..duration). Empty: the clip's.
  std::optional<std::pair<double, double>> range;
  // Models drawn along (a character's attachments): each scene is uploaded
  // once; per frame `place` gives its placement from the model's worlds, and
  // `pose` (optional; else the bind worlds) its own worlds at the time.
  struct Attached {
    std::shared_ptr<const Scene> scene;
    std::function<Mat4(std::span<const Mat4> worlds)> place;
    std::function<bool(double time_s, std::span<Mat4> worlds)> pose;
  };
  std::vector<Attached> attached;
  // Line segments per frame from the model's worlds (hit volumes), appended to `out`.
  std::function<void(std::span<const Mat4> worlds, std::vector<std::pair<Vec3, Vec3>>& out)> lines;
};

class HeadlessRenderer {
 public:
  // Null with *error when no GL context can be made, or the camera name is
  // not a camera node. Texture problems go to `diags` as warnings.
  static std::unique_ptr<HeadlessRenderer> create(std::shared_ptr<const Scene> scene, const RenderOptions& options,
                                                  Diagnostics& diags, std::string* error);
  ~HeadlessRenderer();

  image::Image render(double time_s);

  // Replaces the clip's PoseJob in render(): `pose(time_s, locals, worlds)` writes
  // the pose (Scene::nodes.size() entries each, in the scene's axes), e.g. a blend
  // of clips (asekit/anim/blend.h); returning false renders the bind pose. Empty:
  // the clip again. The camera stays framed on the clip's animated bounds.
  using PoseFn = std::function<bool(double time_s, std::span<Mat4> locals, std::span<Mat4> worlds)>;
  void set_pose(PoseFn pose) { pose_ = std::move(pose); }

  // Draws many posed instances of this scene (a crowd: each DrawInstance with its
  // own worlds and placement; model = &gpu()) with the auto camera framed on `box`
  // (world space, covering every instance) and this renderer's settings;
  // instanced by default (InstanceDrawing, renderer.h).
  image::Image render_instances(std::span<const DrawInstance> instances, const Bounds& box,
                                InstanceDrawing drawing = InstanceDrawing::kInstanced);

  // Re-frames the auto camera on the model's posed vertices (skinned, plus the
  // attached models') at each of `times`, posed as render() poses them, so
  // those frames fill the image, centred (contact sheets). File cameras are
  // unaffected. Nothing changes when no vertex is found.
  void frame_times(std::span<const double> times);
  // The camera render(time_s) uses: the auto camera, or the file camera at that time.
  ViewCamera camera(double time_s);

  const Scene& scene() const { return *scene_; }
  const Clip* clip() const { return clip_; }
  double start_s() const;            // clip range, or the scene's frames
  double end_s() const;
  const Bounds& bounds() const { return bounds_; }  // animated bounds
  const FrameStats& stats() const;
  const SceneGpu& gpu() const { return *gpu_; }
  Renderer& renderer() { return *renderer_; }
  // The context, made current (for direct Renderer / SceneGpu calls).
  Context& context() {
    context_->make_current();
    return *context_;
  }

 private:
  HeadlessRenderer() = default;
  void pose_model(double time_s);  // worlds_ at time_s (the pose function, else the clip)
  void pose_attached(std::size_t i, double time_s, std::vector<Mat4>& worlds) const;
  std::shared_ptr<const Scene> scene_;
  const Clip* clip_ = nullptr;
  RenderOptions options_;
  std::unique_ptr<Context> context_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<SceneGpu> gpu_;
  std::unique_ptr<InstanceGpu> instance_;
  std::vector<std::unique_ptr<SceneGpu>> attached_gpu_;
  std::unique_ptr<anim::PoseBindings> bindings_;
  std::vector<std::uint32_t> cache_;
  std::vector<Mat4> locals_, worlds_;
  PoseFn pose_;
  std::int32_t camera_node_ = kNone;
  OrbitCamera orbit_;
  Bounds bounds_;
};

// `count` times evenly spread over [start_s, end_s] (both ends included).
std::vector<double> spread_times(double start_s, double end_s, int count);

// Parses "RRGGBB" (optionally with a leading '#') into sRGB 0..1.
std::optional<Vec3> parse_hex_color(std::string_view s);

}  // namespace asekit::render
