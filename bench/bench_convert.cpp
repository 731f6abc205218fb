// Conversion benchmarks: load (axes gl) + glTF export + atomic write of a .glb,
// for the 50 MB generated ASE file and tiny_4anim.x, next to Assimp's own
// command-line converter (`assimp export IN OUT.glb`, Debian assimp-utils) run
// as a child process on the same input. Compare the two real times.
// Then the way back: reading asekit's .glb of each input into a Scene
// (asekit/import/import_gltf.h, through load_model_file) next to Assimp's glTF 2
// importer reading the same file (in process, Triangulate | JoinIdenticalVertices
// as bench_load does for ASE).
//   ASEKIT_BENCH_DATA=build-bench/bench-data bench_convert
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "asekit/ase/parser.h"
#include "asekit/core/file.h"
#include "asekit/gltf/export.h"
#include "asekit/import/import_ase.h"
#include "asekit/import/load.h"
#include "asekit/import/import_x.h"
#include "asekit/x/parser.h"

#ifdef ASEKIT_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace {

namespace fs = std::filesystem;

std::string input(const char* which) {
  if (std::string(which) == "synth_50mb") {
    const char* dir = std::getenv("ASEKIT_BENCH_DATA");
    return std::string(dir ? dir : ASEKIT_SOURCE_DIR "/build-bench/bench-data") + "/synth_50mb.ase";
  }
  return std::string(ASEKIT_CORPUS_DIR) + "/directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x";
}

std::string output(const char* which, const char* who) {
  return (fs::temp_directory_path() / (std::string("asekit_bench_") + which + "_" + who + ".glb")).string();
}

void BM_AsekitConvert(benchmark::State& state, const char* which) {
  const std::string in = input(which), out = output(which, "asekit");
  if (!fs::exists(in)) return state.SkipWithError("missing input (bench/run.sh generates it)");
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::string err;
    asekit::ImportOptions opt;
    opt.axes = asekit::Axes::kGL;
    opt.model_path = in;
    asekit::Scene scene;
    asekit::Diagnostics diags(in);
    if (!asekit::load_model_file(in, opt, scene, diags)) return state.SkipWithError("load failed");
    asekit::gltf::ExportOptions eo;
    eo.binary = true;
    const asekit::gltf::ExportResult r = asekit::gltf::export_gltf(scene, eo);
    if (!r.ok || !asekit::write_file_atomic(out, r.files[0].bytes, &err)) return state.SkipWithError("export failed");
    bytes = r.files[0].bytes.size();
  }
  state.counters["glb_MB"] = static_cast<double>(bytes) / 1e6;
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(in)));
}

void BM_AssimpExport(benchmark::State& state, const char* which) {
  const std::string in = input(which), out = output(which, "assimp");
  if (!fs::exists(in)) return state.SkipWithError("missing input");
  const std::string cmd = "assimp export '" + in + "' '" + out + "' > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) return state.SkipWithError("assimp export failed (is assimp-utils installed?)");
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(in)));
}

// The .glb BM_AsekitConvert wrote (it runs first).
void BM_AsekitReadGlb(benchmark::State& state, const char* which) {
  const std::string in = output(which, "asekit");
  if (!fs::exists(in)) return state.SkipWithError("missing .glb (BM_AsekitConvert writes it)");
  for (auto _ : state) {
    asekit::ImportOptions opt;
    opt.axes = asekit::Axes::kGL;
    opt.resolve_textures = false;
    asekit::Scene scene;
    asekit::Diagnostics diags(in);
    if (!asekit::load_model_file(in, opt, scene, diags)) return state.SkipWithError("load failed");
    benchmark::DoNotOptimize(scene.meshes.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(in)));
}

#ifdef ASEKIT_HAVE_ASSIMP
void BM_AssimpReadGlb(benchmark::State& state, const char* which) {
  const std::string in = output(which, "asekit");
  if (!fs::exists(in)) return state.SkipWithError("missing .glb (BM_AsekitConvert writes it)");
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* s = importer.ReadFile(in, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!s) return state.SkipWithError(importer.GetErrorString());
    benchmark::DoNotOptimize(s);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(fs::file_size(in)));
}
#endif

BENCHMARK_CAPTURE(BM_AsekitConvert, synth_50mb, "synth_50mb")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK_CAPTURE(BM_AssimpExport, synth_50mb, "synth_50mb")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK_CAPTURE(BM_AsekitConvert, tiny_4anim, "tiny_4anim")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_AssimpExport, tiny_4anim, "tiny_4anim")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(BM_AsekitReadGlb, synth_50mb, "synth_50mb")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK_CAPTURE(BM_AsekitReadGlb, tiny_4anim, "tiny_4anim")->Unit(benchmark::kMillisecond)->UseRealTime();
#ifdef ASEKIT_HAVE_ASSIMP
BENCHMARK_CAPTURE(BM_AssimpReadGlb, synth_50mb, "synth_50mb")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);
BENCHMARK_CAPTURE(BM_AssimpReadGlb, tiny_4anim, "tiny_4anim")->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
