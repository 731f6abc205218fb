// Load benchmarks: parse + import into the Scene, MB/s, side by side with
// Assimp (aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, its
// "render-ready"), on MotionCaptureROM.ase and generated 10 MB / 50 MB files.
//
//   bench_load                       Google Benchmark run (set ASEKIT_BENCH_DATA
//                                    to a folder holding synth_10mb.ase and
//                                    synth_50mb.ase from gen_ase.py; see
//                                    bench/run.sh)
//   bench_load --peak-rss asekit F   load F once, print peak resident memory
//   bench_load --peak-rss assimp F   the same with Assimp
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "asekit/import/import_ase.h"

#ifdef ASEKIT_HAVE_ASSIMP
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#endif

namespace {

std::string data_file(const char* name) {
  const char* dir = std::getenv("ASEKIT_BENCH_DATA");
  return std::string(dir ? dir : "bench-data") + "/" + name;
}

std::string corpus_file(const char* rel) { return std::string(ASEKIT_CORPUS_DIR) + "/" + rel; }

bool load_asekit(const std::string& path) {
  asekit::ImportOptions opt;
  opt.model_path = path;
  opt.resolve_textures = false;
  asekit::Scene scene;
  asekit::Diagnostics diags(path);
  const bool ok = asekit::load_ase_file(path, opt, scene, diags);
  benchmark::DoNotOptimize(scene.meshes.data());
  return ok;
}

#ifdef ASEKIT_HAVE_ASSIMP
bool load_assimp(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  benchmark::DoNotOptimize(s);
  return s != nullptr;
}
#endif

void run(benchmark::State& state, const std::string& path, bool (*load)(const std::string&)) {
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path + " (run bench/run.sh)").c_str());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  for (auto _ : state) {
    if (!load(path)) {
      state.SkipWithError("load failed");
      return;
    }
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}

void register_all() {
  struct Input {
    const char* name;
    std::string path;
  };
  const Input inputs[] = {
      {"MotionCaptureROM", corpus_file("assimp/models/ASE/MotionCaptureROM.ase")},
      {"synth_10mb", data_file("synth_10mb.ase")},
      {"synth_50mb", data_file("synth_50mb.ase")},
  };
  for (const Input& in : inputs) {
    const std::string p = in.path;
    benchmark::RegisterBenchmark((std::string("load/asekit/") + in.name).c_str(),
                                 [p](benchmark::State& s) { run(s, p, load_asekit); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
#ifdef ASEKIT_HAVE_ASSIMP
    benchmark::RegisterBenchmark((std::string("load/assimp/") + in.name).c_str(),
                                 [p](benchmark::State& s) { run(s, p, load_assimp); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
#endif
  }
}

int peak_rss(const char* which, const char* path) {
  bool ok = false;
  if (std::strcmp(which, "asekit") == 0) ok = load_asekit(path);
#ifdef ASEKIT_HAVE_ASSIMP
  else if (std::strcmp(which, "assimp") == 0) ok = load_assimp(path);
#endif
  else {
    std::fprintf(stderr, "unknown loader %s\n", which);
    return 2;
  }
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const double file_mib = static_cast<double>(std::filesystem::file_size(path)) / (1024.0 * 1024.0);
  const double rss_mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
  std::printf("%s %s: file %.1f MiB, peak RSS %.1f MiB (%.2f x file; budget 1.3 x file + 16 = %.1f MiB)%s\n",
              which, path, file_mib, rss_mib, rss_mib / file_mib, 1.3 * file_mib + 16.0,
              ok ? "" : " LOAD FAILED");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--peak-rss") == 0) return peak_rss(argv[2], argv[3]);
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
