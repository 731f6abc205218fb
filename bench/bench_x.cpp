// X benchmarks: parse + import into the Scene (MB/s) for tiny.x, tiny_4anim.x
// (text), island.x (binary) and wall_with_pillars.x / Dwarf.x (bzip), next to
// Assimp (aiProcess_Triangulate | aiProcess_JoinIdenticalVertices) when it is
// found; parse alone; and CPU skinning throughput (vertices per second, 4
// influences, one thread) on tiny.x's mesh at a pose of its walk.
//   bench_x [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/core/file.h"
#include "asekit/import/import_x.h"
#include "asekit/x/parser.h"

#ifdef ASEKIT_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace {

std::string corpus_file(const char* rel) { return std::string(ASEKIT_CORPUS_DIR) + "/" + rel; }

const char* const kFiles[] = {"directx-sdk/Media/Tiny/tiny.x", "directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x",
                              "directx-sdk/Media/IslandScene/island.x", "directx-sdk/Media/PRT Demo/wall_with_pillars.x",
                              "directx-sdk/Media/Dwarf/Dwarf.x"};

void bytes_processed(benchmark::State& state, const std::string& path) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}

void BM_LoadAsekit(benchmark::State& state, const char* rel) {
  const std::string path = corpus_file(rel);
  if (!std::filesystem::exists(path)) return state.SkipWithError("missing corpus file");
  for (auto _ : state) {
    asekit::ImportOptions opt;
    opt.resolve_textures = false;
    asekit::Scene scene;
    asekit::Diagnostics diags(path);
    asekit::load_x_file(path, opt, scene, diags);
    benchmark::DoNotOptimize(scene.meshes.data());
  }
  bytes_processed(state, path);
}

void BM_ParseOnly(benchmark::State& state, const char* rel) {
  const std::string path = corpus_file(rel);
  asekit::FileBytes bytes;
  std::string err;
  if (!bytes.open(path, &err)) return state.SkipWithError("missing corpus file");
  for (auto _ : state) {
    asekit::Diagnostics diags(path);
    const asekit::x::Document doc = asekit::x::parse(bytes.view(), diags);
    benchmark::DoNotOptimize(doc.meshes.data());
  }
  bytes_processed(state, path);
}

#ifdef ASEKIT_HAVE_ASSIMP
void BM_LoadAssimp(benchmark::State& state, const char* rel) {
  const std::string path = corpus_file(rel);
  if (!std::filesystem::exists(path)) return state.SkipWithError("missing corpus file");
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    benchmark::DoNotOptimize(s);
  }
  bytes_processed(state, path);
}
#endif

void BM_SkinTiny(benchmark::State& state) {
  const std::string path = corpus_file("directx-sdk/Media/Tiny/tiny.x");
  asekit::Scene scene;
  asekit::Diagnostics diags(path);
  if (!asekit::load_x_file(path, {}, scene, diags) || scene.skins.empty())
    return state.SkipWithError("tiny.x did not load");
  const asekit::Skin& skin = scene.skins[0];
  const asekit::Mesh& mesh = scene.meshes[skin.mesh];
  const asekit::Clip* clip = scene.animation.clips.empty() ? nullptr : &scene.animation.clips[0];
  auto bindings = asekit::anim::PoseBindings::build(scene, clip);
  std::vector<asekit::Mat4> locals(scene.nodes.size()), worlds(scene.nodes.size()), palette(skin.joints.size());
  asekit::anim::PoseJob pose{&scene, clip, &bindings, 0.5, {}, locals, worlds};
  pose.Run();
  asekit::anim::SkinPaletteJob pj{&skin, worlds, palette, {}};
  pj.Run();
  std::vector<asekit::Vec3> out(mesh.positions.size()), out_n(mesh.positions.size());
  const bool normals = state.range(0) != 0;
  asekit::anim::SkinningJob job{palette, {}, skin.joint_indices, skin.joint_weights, mesh.positions,
                                normals ? std::span<const asekit::Vec3>(mesh.normals) : std::span<const asekit::Vec3>(),
                                out, normals ? std::span<asekit::Vec3>(out_n) : std::span<asekit::Vec3>()};
  for (auto _ : state) {
    job.Run();
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(out.size()));
  state.counters["vertices"] = static_cast<double>(out.size());
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* f : kFiles) {
    benchmark::RegisterBenchmark((std::string("load_asekit/") + f).c_str(), BM_LoadAsekit, f)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("parse_only/") + f).c_str(), BM_ParseOnly, f)->Unit(benchmark::kMillisecond);
#ifdef ASEKIT_HAVE_ASSIMP
    benchmark::RegisterBenchmark((std::string("load_assimp/") + f).c_str(), BM_LoadAssimp, f)->Unit(benchmark::kMillisecond);
#endif
  }
  benchmark::RegisterBenchmark("skin_tiny/positions", BM_SkinTiny)->Arg(0);
  benchmark::RegisterBenchmark("skin_tiny/positions+normals", BM_SkinTiny)->Arg(1);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
