// Frame time on the headless context (llvmpipe without a GPU) at 1280x720 for
// 1, 10 and 100 animated instances of a model sharing one set of GPU buffers
// (clones of one model): each instance at its own time, its pose evaluated
// and uploaded every frame, the frame read back (glReadPixels ends the frame,
// so the time is what the GPU took, not just command submission).
// crowd_frame_time: issue 14's comparison, 100 GPU-skinned tiny.x on
// staggered clocks drawn one after another (separate) or with one instanced
// draw per skin batch (instanced); frames after a warm-up (shader compile,
// first uploads), each ended by glFinish, without reading pixels back.
#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/render/camera.h"
#include "asekit/render/offline.h"
#include "asekit/import/load.h"

namespace {

using namespace asekit;

std::shared_ptr<const Scene> load(const std::string& path) {
  auto scene = std::make_shared<Scene>();
  Diagnostics diags(path);
  ImportOptions opt;
  opt.axes = Axes::kGL;
  if (!load_model_file(path, opt, *scene, diags)) return nullptr;
  return scene;
}

// A 1280x720 headless renderer of the model at `path` (loaded into `scene`),
// or null after skipping the benchmark with the reason.
std::unique_ptr<render::HeadlessRenderer> open_renderer(benchmark::State& state, const std::string& path,
                                                        std::shared_ptr<const Scene>& scene) {
  scene = load(path);
  if (!scene) {
    state.SkipWithError(("cannot load " + path).c_str());
    return nullptr;
  }
  render::RenderOptions ro;
  ro.width = 1280;
  ro.height = 720;
  Diagnostics diags(path);
  std::string error;
  auto hr = render::HeadlessRenderer::create(scene, ro, diags, &error);
  if (!hr) state.SkipWithError(("no GL context: " + error).c_str());
  return hr;
}

// draws.size() instances of the renderer's model on a square grid, `spacing`
// times the model's animated larger horizontal size apart, instance i posed by
// its scene-node-count slice of `worlds`; returns the grid's bounds.
Bounds place_grid(render::HeadlessRenderer& hr, float spacing, std::span<const Mat4> worlds,
                  std::vector<render::DrawInstance>& draws) {
  const std::size_t count = draws.size(), n = hr.scene().nodes.size();
  const Bounds b = hr.bounds();
  const Vec3 size = b.empty() ? Vec3(1.f) : b.max - b.min;
  const float step = spacing * std::max(size.x, size.z);
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(count))));
  Bounds all;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 offset(step * static_cast<float>(i % side), 0.f, step * static_cast<float>(i / side));
    draws[i].model = &hr.gpu();
    draws[i].placement = glm::translate(Mat4(1.f), offset);
    draws[i].worlds = worlds.subspan(i * n, n);
    all.add(b.min + offset);
    all.add(b.max + offset);
  }
  return all;
}

// The frame's camera: the orbit camera's default angle framing `all`.
render::FrameSettings framed(const Bounds& all) {
  render::OrbitCamera cam;
  cam.frame(all, 1280.f / 720.f);
  render::FrameSettings fs;
  fs.camera = cam.view_camera(all);
  fs.scene_box = all;
  return fs;
}

void report(benchmark::State& state, render::HeadlessRenderer& hr, std::size_t count) {
  state.counters["instances"] = static_cast<double>(count);
  state.counters["triangles"] = static_cast<double>(hr.renderer().stats().triangles);
  state.counters["draw_calls"] = static_cast<double>(hr.renderer().stats().draw_calls);
}

void frame_time(benchmark::State& state, const std::string& path) {
  std::shared_ptr<const Scene> scene;
  auto hr = open_renderer(state, path, scene);
  if (!hr) return;
  const auto count = static_cast<std::size_t>(state.range(0));
  const Clip* clip = hr->clip();
  const anim::PoseBindings bindings = anim::PoseBindings::build(*scene, clip);
  const std::size_t n = scene->nodes.size();
  std::vector<Mat4> locals(n * count), worlds(n * count);
  std::vector<std::uint32_t> cache(bindings.cache_size() * count);
  std::vector<render::DrawInstance> draws(count);
  // Instances on a square grid, spaced by the model's animated size.
  const render::FrameSettings fs = framed(place_grid(*hr, 1.2f, worlds, draws));
  std::vector<std::unique_ptr<render::InstanceGpu>> dynamic;
  for (render::DrawInstance& d : draws) {
    hr->context();
    dynamic.push_back(render::InstanceGpu::create(hr->gpu()));
    d.dynamic = dynamic.back().get();
  }
  const double start = hr->start_s(), length = std::max(1e-6, hr->end_s() - hr->start_s());
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 60.0;
    for (std::size_t i = 0; i < count; ++i) {
      const double ti = start + std::fmod(t + 0.37 * static_cast<double>(i), length);
      anim::PoseJob job{scene.get(), clip, &bindings, ti,
                        std::span<std::uint32_t>(cache.data() + i * bindings.cache_size(), bindings.cache_size()),
                        std::span<Mat4>(locals.data() + i * n, n), std::span<Mat4>(worlds.data() + i * n, n)};
      job.Run();
      draws[i].time_s = ti;
    }
    render::Context& ctx = hr->context();
    hr->renderer().render(ctx, fs, draws);
    benchmark::DoNotOptimize(ctx.read_pixels());
  }
  report(state, *hr, count);
}

void crowd_frame_time(benchmark::State& state, render::InstanceDrawing drawing) {
  std::shared_ptr<const Scene> scene;
  auto hr = open_renderer(state, std::string(ASEKIT_CORPUS_DIR) + "/directx-sdk/Media/Tiny/tiny.x", scene);
  if (!hr) return;
  const auto count = static_cast<std::size_t>(state.range(0));
  const Clip* clip = hr->clip();
  const anim::PoseBindings bindings = anim::PoseBindings::build(*scene, clip);
  const std::size_t n = scene->nodes.size();
  std::vector<Mat4> locals(n), worlds(n * count);
  std::vector<render::DrawInstance> draws(count);
  render::FrameSettings fs = framed(place_grid(*hr, 1.25f, worlds, draws));
  fs.instancing = drawing;
  const double start = hr->start_s(), length = std::max(1e-6, hr->end_s() - hr->start_s());
  double t = 0.0;
  auto frame = [&] {
    t += 1.0 / 60.0;
    for (std::size_t i = 0; i < count; ++i) {
      const double ti = start + std::fmod(t + length * static_cast<double>(i) / static_cast<double>(count), length);
      anim::PoseJob{scene.get(), clip, &bindings, ti, {}, locals, std::span<Mat4>(worlds.data() + i * n, n)}.Run();
    }
    render::Context& ctx = hr->context();
    hr->renderer().render(ctx, fs, draws);
    glFinish();
  };
  frame();  // warm-up: shader variants compiled, buffers allocated
  for (auto _ : state) frame();
  report(state, *hr, count);
}

}  // namespace

// CPU: all threads of the process (llvmpipe's rasteriser threads included),
// which a loaded machine distorts less than the wall-clock frame time.
BENCHMARK_CAPTURE(crowd_frame_time, tiny_separate, render::InstanceDrawing::kSeparate)
    ->Arg(100)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(crowd_frame_time, tiny_instanced, render::InstanceDrawing::kInstanced)
    ->Arg(100)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(frame_time, MotionCaptureROM, std::string(ASEKIT_CORPUS_DIR) + "/assimp/models/ASE/MotionCaptureROM.ase")
    ->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(frame_time, desk_lamp, std::string(ASEKIT_SOURCE_DIR) + "/samples/desk_lamp.ase")
    ->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
// GPU-skinned: 100 tiny.x drawn one after another (with their own times, read back).
BENCHMARK_CAPTURE(frame_time, tiny, std::string(ASEKIT_CORPUS_DIR) + "/directx-sdk/Media/Tiny/tiny.x")
    ->Arg(1)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
