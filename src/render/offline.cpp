#include "asekit/render/offline.h"

#include <algorithm>
#include <cmath>

namespace asekit::render {

std::unique_ptr<HeadlessRenderer> HeadlessRenderer::create(std::shared_ptr<const Scene> scene,
                                                           const RenderOptions& options, Diagnostics& diags,
                                                           std::string* error) {
  if (!scene) {
    if (error) *error = "no scene";
    return nullptr;
  }
  std::unique_ptr<HeadlessRenderer> r(new HeadlessRenderer());
  r->scene_ = std::move(scene);
  r->options_ = options;
  const Scene& sc = *r->scene_;
  if (options.camera != "auto") {
    const std::int32_t n = sc.find_node(options.camera);
    if (n == kNone || sc.nodes[static_cast<std::size_t>(n)].camera == kNone) {
      std::string names;
      for (const Node& node : sc.nodes) {
        if (node.camera != kNone) names += (names.empty() ? "" : ", ") + printable(node.name);
      }
      if (error) {
        *error = "no camera named '" + printable(options.camera) + "' (cameras: " +
                 (names.empty() ? std::string("none") : names) + ")";
      }
      return nullptr;
    }
    r->camera_node_ = n;
  }
  HeadlessOptions ho;
  ho.width = options.width;
  ho.height = options.height;
  ho.samples = options.samples;
  r->context_ = create_headless_context(ho, error);
  if (!r->context_) return nullptr;
  r->renderer_ = Renderer::create(error);
  if (!r->renderer_) return nullptr;
  r->gpu_ = SceneGpu::create(sc, diags, options.warn_unresolved_textures, options.palette_size);
  r->instance_ = InstanceGpu::create(*r->gpu_);
  for (const RenderOptions::Attached& a : options.attached)
    r->attached_gpu_.push_back(a.scene ? SceneGpu::create(*a.scene, diags, options.warn_unresolved_textures,
                                                          options.palette_size)
                                       : nullptr);
  if (options.clip_index < sc.animation.clips.size()) r->clip_ = &sc.animation.clips[options.clip_index];
  r->bindings_ = std::make_unique<anim::PoseBindings>(anim::PoseBindings::build(sc, r->clip_));
  r->cache_.assign(r->bindings_->cache_size(), 0);
  r->locals_.resize(sc.nodes.size());
  r->worlds_.resize(sc.nodes.size());
  // Every frame of the clip (capped) so fast motion between samples cannot
  // leave the framed box.
  r->bounds_ = animated_bounds(sc, r->clip_);
  r->orbit_.yaw = options.yaw;
  r->orbit_.pitch = options.pitch;
  r->orbit_.frame(r->bounds_, static_cast<float>(options.width) / static_cast<float>(std::max(1, options.height)));
  return r;
}

HeadlessRenderer::~HeadlessRenderer() {
  // GL objects are deleted while their context is current.
  if (context_) context_->make_current();
  instance_.reset();
  attached_gpu_.clear();
  gpu_.reset();
  renderer_.reset();
}

double HeadlessRenderer::start_s() const {
  if (options_.range) return options_.range->first;
  return clip_ ? clip_->start_s : scene_->time.frame_to_seconds(scene_->time.first_frame);
}
double HeadlessRenderer::end_s() const {
  if (options_.range) return options_.range->second;
  return clip_ ? clip_->end_s : scene_->time.frame_to_seconds(scene_->time.last_frame);
}
const FrameStats& HeadlessRenderer::stats() const { return renderer_->stats(); }

void HeadlessRenderer::pose_model(double time_s) {
  const Scene& sc = *scene_;
  anim::PoseJob job{&sc, clip_, bindings_.get(), time_s, cache_, locals_, worlds_};
  if (pose_ ? !pose_(time_s, locals_, worlds_) : !job.Run()) {
    for (std::size_t i = 0; i < sc.nodes.size(); ++i) worlds_[i] = sc.nodes[i].world;
  }
}

void HeadlessRenderer::pose_attached(std::size_t i, double time_s, std::vector<Mat4>& worlds) const {
  const Scene& as = attached_gpu_[i]->scene();
  worlds.clear();
  for (const Node& n : as.nodes) worlds.push_back(n.world);
  if (options_.attached[i].pose && !options_.attached[i].pose(time_s, worlds)) {
    for (std::size_t k = 0; k < as.nodes.size(); ++k) worlds[k] = as.nodes[k].world;
  }
}

image::Image HeadlessRenderer::render(double time_s) {
  const Scene& sc = *scene_;
  context_->make_current();
  pose_model(time_s);
  FrameSettings fs;
  const float aspect = static_cast<float>(context_->width()) / static_cast<float>(std::max(1, context_->height()));
  if (camera_node_ != kNone) {
    fs.camera = file_camera_view(sc, camera_node_, worlds_, camera_fov_x(sc, clip_, camera_node_, time_s), aspect,
                                 bounds_);
  } else {
    fs.camera = orbit_.view_camera(bounds_);
  }
  if (options_.background) fs.background = *options_.background;
  fs.shaded = options_.shaded;
  fs.overlays = options_.overlays;
  fs.weight_joint = options_.weight_joint;
  fs.scene_box = bounds_;
  if (options_.lines) options_.lines(worlds_, fs.lines);
  std::vector<DrawInstance> draws(1);
  draws[0].model = gpu_.get();
  draws[0].worlds = worlds_;
  draws[0].time_s = time_s;
  draws[0].dynamic = instance_.get();
  std::vector<std::vector<Mat4>> attached_worlds(attached_gpu_.size());
  for (std::size_t i = 0; i < attached_gpu_.size(); ++i) {
    if (!attached_gpu_[i]) continue;
    pose_attached(i, time_s, attached_worlds[i]);
    DrawInstance di;
    di.model = attached_gpu_[i].get();
    di.worlds = attached_worlds[i];
    di.placement = options_.attached[i].place(worlds_);
    di.time_s = time_s;
    di.skinning = false;
    draws.push_back(di);
  }
  renderer_->render(*context_, fs, draws);
  return context_->read_pixels();
}

image::Image HeadlessRenderer::render_instances(std::span<const DrawInstance> instances, const Bounds& box,
                                               InstanceDrawing drawing) {
  context_->make_current();
  FrameSettings fs;
  OrbitCamera orbit = orbit_;
  orbit.frame(box, static_cast<float>(context_->width()) / static_cast<float>(std::max(1, context_->height())));
  fs.camera = orbit.view_camera(box);
  if (options_.background) fs.background = *options_.background;
  fs.shaded = options_.shaded;
  fs.overlays = options_.overlays;
  fs.weight_joint = options_.weight_joint;
  fs.scene_box = box;
  fs.instancing = drawing;
  renderer_->render(*context_, fs, instances);
  return context_->read_pixels();
}

std::vector<double> spread_times(double start_s, double end_s, int count) {
  std::vector<double> out;
  if (count <= 0) return out;
  if (count == 1) return {start_s};
  for (int i = 0; i < count; ++i) out.push_back(start_s + (end_s - start_s) * i / (count - 1));
  return out;
}

std::optional<Vec3> parse_hex_color(std::string_view s) {
  if (!s.empty() && s[0] == '#') s.remove_prefix(1);
  if (s.size() != 6) return std::nullopt;
  float c[3];
  for (int i = 0; i < 3; ++i) {
    int v = 0;
    for (int k = 0; k < 2; ++k) {
      const char ch = s[static_cast<std::size_t>(i * 2 + k)];
      int d = -1;
      if (ch >= '0' && ch <= '9') d = ch - '0';
      if (ch >= 'a' && ch <= 'f') d = ch - 'a' + 10;
      if (ch >= 'A' && ch <= 'F') d = ch - 'A' + 10;
      if (d < 0) return std::nullopt;
      v = v * 16 + d;
    }
    c[i] = static_cast<float>(v) / 255.f;
  }
  return Vec3(c[0], c[1], c[2]);
}

}  // namespace asekit::render
