// asekit convert FILE|DIR -o OUT [--format glb|gltf|obj] [--frame F | --time S]:
// glTF 2.0 / OBJ export (docs/cli.md, docs/gltf.md). A folder of inputs is
// converted in parallel into a folder of outputs with a summary at the end.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "asekit/core/file.h"
#include "asekit/core/text.h"
#include "asekit/gltf/export.h"
#include "asekit/gltf/export_character.h"
#include "asekit/obj/export.h"
#include "cli_common.h"

namespace asekit::cli {

namespace {

namespace fs = std::filesystem;

struct ConvertArgs {
  InputOptions in;
  std::string out;
  std::string format;  // glb | gltf | obj; empty: from OUT's extension
  TimeArgs time;
  unsigned jobs = 0;
};

struct Outcome {
  bool ok = false;
  std::size_t warnings = 0;
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e.empty() ? e : e.substr(1);
}

// Side files (.bin, images, .mtl) are named after the output's stem and
// referenced from the main file (glTF percent-encodes the URI): the stem keeps
// ASCII letters, digits, "-_." and UTF-8 characters (a Hangul or kana name
// stays readable); anything else (spaces, controls, other bytes) becomes '_'.
std::string uri_stem(const std::string& stem) {
  std::string s;
  for (std::size_t i = 0; i < stem.size();) {
    const auto c = static_cast<unsigned char>(stem[i]);
    const std::size_t n = c < 0x80 ? 1 : utf8_sequence_length(stem, i);
    if (n > 1 && c > 0xC2) {  // from U+00C0 on: no C1 controls or no-break space
      s.append(stem, i, n);
      i += n;
      continue;
    }
    s.push_back(std::isalnum(c) || c == '-' || c == '_' || c == '.' ? static_cast<char>(c) : '_');
    i += n == 0 ? 1 : n;
  }
  return s.empty() ? std::string("model") : s;
}

Outcome convert_one(const ConvertArgs& a, const std::string& input, const fs::path& output, const std::string& format) {
  Outcome r;
  std::error_code ec;
  if (fs::exists(output, ec) && fs::equivalent(input, output, ec)) {
    std::fprintf(stderr, "%s: error: the output would overwrite the input\n", printable(input).c_str());
    return r;
  }
  InputOptions in = a.in;
  in.path = input;
  in.axes = "gl";  // glTF's convention (and the usual Y-up OBJ): converted once, at import
  LoadedInput m = load_input(in);
  r.warnings = m.diags.warning_count();
  if (exit_code(m, in) != kExitOk) return r;
  if (m.character && format == "obj") {
    std::fprintf(stderr, "%s: error: a character converts to glTF (.glb / .gltf) only\n", printable(input).c_str());
    return r;
  }
  const Scene& scene = *m.scene;

  std::vector<std::pair<std::string, std::string>> files;  // name, bytes; [0] the main file
  std::vector<std::string> warnings;
  std::string error;
  const std::string stem = uri_stem(output.stem().string());
  if (format == "obj") {
    obj::ExportOptions opt;
    opt.stem = stem;
    opt.read_file = [](const std::string& p, std::string& b) { return read_file(p, b); };
    if (a.time.given()) {
      opt.posed = true;
      if (!resolve_time(scene, a.time, opt.clip, opt.time_s)) return r;
    }
    obj::ExportResult e = obj::export_obj(scene, opt);
    if (!e.ok) error = e.error;
    for (obj::OutputFile& f : e.files) files.emplace_back(std::move(f.name), std::move(f.bytes));
    warnings = std::move(e.warnings);
  } else {
    gltf::ExportOptions opt;
    opt.binary = format == "glb";
    opt.stem = stem;
    opt.read_file = [](const std::string& p, std::string& b) { return read_file(p, b); };
    opt.generator = std::string("asekit ") + ASEKIT_VERSION;
    gltf::ExportResult e = m.character ? gltf::export_character(*m.character, opt) : gltf::export_gltf(scene, opt);
    if (!e.ok) error = e.error;
    for (gltf::OutputFile& f : e.files) files.emplace_back(std::move(f.name), std::move(f.bytes));
    warnings = std::move(e.warnings);
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "%s: warning: %s\n", printable(input).c_str(), w.c_str());
  r.warnings += warnings.size();
  if (!error.empty() || files.empty()) {
    std::fprintf(stderr, "%s: error: %s\n", printable(input).c_str(), error.c_str());
    return r;
  }
  // Nothing the model was read from may be replaced: the input itself, its
  // external buffers and its textures (a side file named like one of them, in
  // the same folder, would be).
  const fs::path dir = output.parent_path();
  std::vector<const Scene*> read_from = {&scene};
  if (m.character) {
    for (const anim::ClipSet::Source& src : m.character->clips->sources()) read_from.push_back(src.scene.get());
    for (const character::LoadedAttachment& att : m.character->attachments) read_from.push_back(att.model.get());
  }
  std::vector<std::string> inputs = {input};
  for (const Scene* s : read_from) {
    if (s == nullptr) continue;
    inputs.push_back(s->source_path);
    inputs.insert(inputs.end(), s->source_files.begin(), s->source_files.end());
    for (const Material& mat : s->materials)
      for (const TextureMap& map : mat.maps)
        if (!map.resolved.empty()) inputs.push_back(map.resolved);
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path target = i == 0 ? output : dir / files[i].first;
    if (!fs::exists(target, ec)) continue;
    for (const std::string& in_file : inputs) {
      if (fs::equivalent(target, in_file, ec)) {
        std::fprintf(stderr, "%s: error: writing %s would overwrite a file the model was read from; nothing written\n",
                     printable(input).c_str(), printable(target.string()).c_str());
        return r;
      }
    }
  }
  // Side files first, the main file last: a reader never sees a main file whose
  // buffers are missing. Each one is written to a temporary file and renamed.
  for (std::size_t i = files.size(); i-- > 0;) {
    const fs::path target = i == 0 ? output : dir / files[i].first;
    std::string err;
    if (!write_file_atomic(target.string(), files[i].second, &err)) {
      std::fprintf(stderr, "%s: error: cannot write: %s\n", printable(target.string()).c_str(), err.c_str());
      return r;
    }
  }
  r.ok = true;
  return r;
}

bool is_model_ext(const fs::path& p) {
  const std::string e = lower_ext(p);
  return e == "ase" || e == "x" || e == "gltf" || e == "glb";
}

int run_convert(const ConvertArgs& a) {
  std::error_code ec;
  const bool dir_input = fs::is_directory(a.in.path, ec);
  std::string format = a.format;
  if (format.empty()) format = dir_input ? "glb" : lower_ext(a.out);
  if (format != "glb" && format != "gltf" && format != "obj") {
    std::fprintf(stderr, "asekit: error: cannot tell the output format from \"%s\": use .glb, .gltf or .obj, or --format\n",
                 printable(a.out).c_str());
    return kExitUsage;
  }
  if (!dir_input) {
    const fs::path out(a.out);
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path(), ec);
    return convert_one(a, a.in.path, out, format).ok ? kExitOk : kExitLoadFailed;
  }

  std::vector<fs::path> inputs;
  for (fs::recursive_directory_iterator it(a.in.path, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_model_ext(it->path())) inputs.push_back(it->path());
  }
  std::sort(inputs.begin(), inputs.end());
  const fs::path out_root(a.out);
  fs::create_directories(out_root, ec);
  if (!fs::is_directory(out_root)) {
    std::fprintf(stderr, "asekit: error: -o must be a folder when the input is one: %s\n", printable(a.out).c_str());
    return kExitLoadFailed;
  }
  std::atomic<std::size_t> next{0}, done{0}, converted{0}, failed{0}, warnings{0};
  std::mutex progress_mutex;
  const bool tty = isatty(STDERR_FILENO) != 0;
  const auto progress = [&] {
    if (!tty) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    const std::size_t d = done.load(), n = inputs.size();
    const std::size_t filled = n == 0 ? 30 : d * 30 / n;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu", std::string(filled, '#').c_str(), std::string(30 - filled, ' ').c_str(), d, n);
    std::fflush(stderr);
  };
  const auto worker = [&] {
    for (std::size_t i; (i = next++) < inputs.size();) {
      const fs::path rel = fs::relative(inputs[i], a.in.path, ec);
      fs::path out = out_root / (rel.empty() ? inputs[i].filename() : rel);
      out.replace_extension("." + format);
      std::error_code ec2;
      fs::create_directories(out.parent_path(), ec2);
      const Outcome o = convert_one(a, inputs[i].string(), out, format);
      (o.ok ? converted : failed)++;
      warnings += o.warnings;
      done++;
      progress();
    }
  };
  const unsigned n_threads =
      std::max(1u, std::min<unsigned>(a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency()),
                                      static_cast<unsigned>(std::max<std::size_t>(1, inputs.size()))));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < n_threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (tty) std::fputc('\n', stderr);
  std::fprintf(stderr, "asekit convert: %zu converted, %zu warnings, %zu failed\n", converted.load(), warnings.load(),
               failed.load());
  return failed == 0 ? kExitOk : kExitLoadFailed;
}

}  // namespace

void register_convert(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = root.add_subcommand(
      "convert", "Export to glTF 2.0 (.glb / .gltf + .bin) or OBJ + MTL; a folder converts every model inside");
  add_input_options(*cmd, args->in, false);
  add_up_option(*cmd, args->in.up);
  cmd->add_option("-o,--output", args->out, "Output file (.glb, .gltf, .obj), or a folder when FILE is one")->required();
  cmd->add_option("--format", args->format, "Output format (default: from the output's extension; folders: glb)")
      ->check(CLI::IsMember({"glb", "gltf", "obj"}));
  cmd->add_option("-j,--jobs", args->jobs, "Worker threads for a folder (default: one per core)");
  add_time_options(*cmd, args->time, false);
  cmd->callback([args, &run] { run = [args] { return run_convert(*args); }; });
}

}  // namespace asekit::cli
