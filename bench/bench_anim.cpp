// Pose evaluation: MotionCaptureROM.ase (31 nodes) for 1,000 instances at
// different times, and the hierarchy of the generated 50 MB file
// (python3 ../shared/tools/gen_ase.py --size-mb 50 --seed 1 -o /tmp/synth_50mb.ase,
// or $ASEKIT_SYNTH_50MB). Reports ns per node per evaluation and heap
// allocations per evaluated frame (global operator new is counted here).
//
// The character runtime's speed targets (issue 14), one case each:
//   one clip per node            BM_AnimatorOneClip1000      ns_per_node <= 20
//   two-clip crossfade           BM_AnimatorCrossfade1000    <= 2 x one clip
//   clip + masked layer          BM_AnimatorLayer1000        <= 2.5 x one clip
//   CPU skinning, positions      BM_SkinTinyPositions        >= 150 M vertices/s (one core)
//   CPU skinning, with normals   BM_SkinTinyNormals          >= 100 M vertices/s (one core)
//   1000 tiny.x animators        BM_CrowdTiny1000/2          <= 10 ms per frame on 2 threads
// The classic Model / Instance path (PoseJob alone) is BM_PoseMotionCapture1000.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "asekit/anim/animator.h"
#include "asekit/anim/crowd.h"
#include "asekit/anim/model.h"
#include "asekit/anim/skinning.h"
#include "asekit/import/load.h"
#include "asekit/import/import_ase.h"
#include "support/counting_alloc.h"  // this executable counts global operator new

namespace {

using namespace asekit;

std::shared_ptr<const anim::Model> load_model(const std::string& path, Axes axes) {
  auto scene = std::make_shared<Scene>();
  Diagnostics d(path);
  ImportOptions o;
  o.axes = axes;
  o.resolve_textures = false;
  if (!load_ase_file(path, o, *scene, d)) return nullptr;
  return anim::Model::create(std::shared_ptr<const Scene>(std::move(scene)));
}

void run_instances(benchmark::State& state, const std::shared_ptr<const anim::Model>& model, int count) {
  if (!model) {
    state.SkipWithError("model not found");
    return;
  }
  std::vector<anim::Instance> instances;
  instances.reserve(static_cast<std::size_t>(count));
  const double len = model->make_clock().end_s() - model->make_clock().start_s();
  for (int i = 0; i < count; ++i) {
    instances.emplace_back(model);
    instances.back().clock().seek(model->make_clock().start_s() + len * i / count);
  }
  const std::size_t before = allocation_count();
  for (auto _ : state) {
    for (auto& inst : instances) inst.frame_move(1.0 / 60.0);
    benchmark::DoNotOptimize(instances.front().worlds().data());
    benchmark::ClobberMemory();
  }
  const std::size_t allocs = allocation_count() - before;
  const double evaluations = static_cast<double>(state.iterations()) * count;
  state.counters["nodes"] = static_cast<double>(model->node_count());
  state.counters["animated"] = model->clip() ? static_cast<double>(model->clip()->tracks.size()) : 0.0;
  state.counters["ns_per_node"] = benchmark::Counter(evaluations * static_cast<double>(model->node_count()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / evaluations;
}

void BM_PoseMotionCapture1000(benchmark::State& state) {
  static const auto model = load_model(std::string(ASEKIT_CORPUS_DIR) + "/assimp/models/ASE/MotionCaptureROM.ase",
                                       static_cast<Axes>(state.range(0)));
  run_instances(state, model, 1000);
}
BENCHMARK(BM_PoseMotionCapture1000)->Arg(static_cast<int>(Axes::kMax))->Unit(benchmark::kMicrosecond);

void BM_PoseMotionCapture1000D3D(benchmark::State& state) {
  static const auto model = load_model(std::string(ASEKIT_CORPUS_DIR) + "/assimp/models/ASE/MotionCaptureROM.ase",
                                       Axes::kD3D);
  run_instances(state, model, 1000);
}
BENCHMARK(BM_PoseMotionCapture1000D3D)->Unit(benchmark::kMicrosecond);

void BM_PoseSynth50MB(benchmark::State& state) {
  const char* env = std::getenv("ASEKIT_SYNTH_50MB");
  static const auto model = load_model(env ? env : "/tmp/synth_50mb.ase", Axes::kMax);
  run_instances(state, model, 8);
}
BENCHMARK(BM_PoseSynth50MB)->Unit(benchmark::kMicrosecond);

// ---- the character runtime (anim/animator.h): MotionCaptureROM × 1000 animators ----

std::shared_ptr<const Scene> load_scene(const std::string& path) {
  auto scene = std::make_shared<Scene>();
  Diagnostics d(path);
  ImportOptions o;
  o.resolve_textures = false;
  if (!load_model_file(path, o, *scene, d)) return nullptr;
  return scene;
}

// Two views of MotionCaptureROM's one clip (its first and second half), so a
// crossfade and a layer blend two different poses.
std::shared_ptr<const anim::ClipSet> mocap_set() {
  static const auto set = []() -> std::shared_ptr<const anim::ClipSet> {
    auto scene = load_scene(std::string(ASEKIT_CORPUS_DIR) + "/assimp/models/ASE/MotionCaptureROM.ase");
    if (!scene || scene->animation.clips.empty()) return nullptr;
    const Clip& c = scene->animation.clips[0];
    std::vector<anim::ClipView> views(2);
    const double mid = 0.5 * (c.start_s + c.end_s);
    views[0].name = "first", views[0].source = 0, views[0].source_clip = 0, views[0].start_s = c.start_s;
    views[0].end_s = mid;
    views[1] = views[0];
    views[1].name = "second", views[1].start_s = mid, views[1].end_s = c.end_s;
    return anim::ClipSet::create(scene, {anim::ClipSet::Source{scene, {}}}, views, -1);
  }();
  return set;
}

enum class Mode { kOneClip, kCrossfade, kLayer };

void run_animators(benchmark::State& state, Mode mode) {
  const auto set = mocap_set();
  if (!set) {
    state.SkipWithError("MotionCaptureROM.ase not found");
    return;
  }
  constexpr int kCount = 1000;
  std::vector<anim::Animator> animators;
  animators.reserve(kCount);
  // The layer's mask: the subtree of the node with the most descendants below the root's children.
  std::vector<float> mask;
  if (mode == Mode::kLayer) {
    const Scene& m = set->model();
    const std::int32_t include[] = {m.nodes.size() > 2 ? static_cast<std::int32_t>(m.nodes.size() / 2) : 0};
    mask = anim::mask_weights(m, include);
  }
  for (int i = 0; i < kCount; ++i) {
    animators.emplace_back(set, 1);
    if (mode == Mode::kLayer) animators.back().set_layer(0, 1, mask, 1.f);
  }
  anim::stagger(animators, 0);
  std::size_t frame = 0;
  const std::size_t before = allocation_count();
  for (auto _ : state) {
    // A crossfade restarted every 20 frames, so every update blends two clips.
    if (mode == Mode::kCrossfade && frame++ % 20 == 0)
      for (auto& a : animators) a.transition_to(a.clip() == 0 ? 1 : 0, 1.0);
    for (auto& a : animators) a.update(1.0 / 60.0);
    benchmark::DoNotOptimize(animators.front().worlds().data());
    benchmark::ClobberMemory();
  }
  const std::size_t allocs = allocation_count() - before;
  const double evaluations = static_cast<double>(state.iterations()) * kCount;
  state.counters["nodes"] = static_cast<double>(set->node_count());
  state.counters["ns_per_node"] = benchmark::Counter(evaluations * static_cast<double>(set->node_count()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_frame"] = static_cast<double>(allocs) / evaluations;
}

void BM_AnimatorOneClip1000(benchmark::State& state) { run_animators(state, Mode::kOneClip); }
void BM_AnimatorCrossfade1000(benchmark::State& state) { run_animators(state, Mode::kCrossfade); }
void BM_AnimatorLayer1000(benchmark::State& state) { run_animators(state, Mode::kLayer); }
BENCHMARK(BM_AnimatorOneClip1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimatorCrossfade1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AnimatorLayer1000)->Unit(benchmark::kMicrosecond);

// 1000 tiny.x instances, each with its own Animator, updated on N threads.
void BM_CrowdTiny1000(benchmark::State& state) {
  static const auto scene = load_scene(std::string(ASEKIT_CORPUS_DIR) + "/directx-sdk/Media/Tiny/tiny.x");
  if (!scene) {
    state.SkipWithError("tiny.x not found");
    return;
  }
  static const auto set = anim::ClipSet::from_scene(scene);
  std::vector<anim::Animator> crowd;
  crowd.reserve(1000);
  for (int i = 0; i < 1000; ++i) crowd.emplace_back(set, 0);
  anim::stagger(crowd, 0);
  anim::CrowdUpdater updater(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    updater.update(crowd, 1.0 / 60.0);
    benchmark::DoNotOptimize(crowd.front().worlds().data());
    benchmark::ClobberMemory();
  }
  state.counters["nodes"] = static_cast<double>(set->node_count());
}
BENCHMARK(BM_CrowdTiny1000)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// CPU skinning of tiny.x's mesh (one thread) at its clip's pose at 0.5 s:
// items_per_second is vertices per second.
void run_skinning(benchmark::State& state, bool normals) {
  static const auto scene = load_scene(std::string(ASEKIT_CORPUS_DIR) + "/directx-sdk/Media/Tiny/tiny.x");
  if (!scene || scene->skins.empty()) {
    state.SkipWithError("tiny.x not found");
    return;
  }
  const Skin& skin = scene->skins[0];
  const Mesh& mesh = scene->meshes[skin.mesh];
  const Clip* clip = scene->animation.clips.empty() ? nullptr : &scene->animation.clips[0];
  const auto bindings = anim::PoseBindings::build(*scene, clip);
  std::vector<Mat4> locals(scene->nodes.size()), worlds(scene->nodes.size()), palette(skin.joints.size());
  anim::PoseJob{scene.get(), clip, &bindings, 0.5, {}, locals, worlds}.Run();
  anim::SkinPaletteJob{&skin, worlds, palette, {}}.Run();
  std::vector<Vec3> out(mesh.positions.size()), out_normals(mesh.positions.size());
  const anim::SkinningJob job{palette,
                              {},
                              skin.joint_indices,
                              skin.joint_weights,
                              mesh.positions,
                              normals ? std::span<const Vec3>(mesh.normals) : std::span<const Vec3>(),
                              out,
                              normals ? std::span<Vec3>(out_normals) : std::span<Vec3>()};
  if (!job.Validate()) {
    state.SkipWithError("tiny.x's skin does not fit the skinning job");
    return;
  }
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(out_normals.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(out.size()));
  state.counters["vertices"] = static_cast<double>(out.size());
}

void BM_SkinTinyPositions(benchmark::State& state) { run_skinning(state, false); }
void BM_SkinTinyNormals(benchmark::State& state) { run_skinning(state, true); }
BENCHMARK(BM_SkinTinyPositions);
BENCHMARK(BM_SkinTinyNormals);

}  // namespace

BENCHMARK_MAIN();
