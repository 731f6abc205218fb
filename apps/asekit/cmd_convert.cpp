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

#include "asekit/character/character.h"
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

// What converting one file said: its diagnostic lines (collapsed, printed as a
// block so parallel files do not interleave) and counts.
struct Outcome {
  bool ok = false;
  bool skipped = false;  // a character with --format obj in a folder
  std::size_t errors = 0, warnings = 0;
  std::vector<std::string> lines;
  std::string first_error;

  void error(const std::string& path, const std::string& code, const std::string& message) {
    lines.push_back(file_error_line(path, code, message));
    if (first_error.empty()) first_error = message;
    ++errors;
  }
  void warning(const std::string& path, const std::string& code, const std::string& message) {
    lines.push_back(printable(path) + ": warning: " + message + " [" + code + "]");
    ++warnings;
  }
  // An exporter's diagnostics (about Scene data, no position): each as PATH's, with its code.
  void add(const std::string& path, const Diagnostics& diags) {
    for (const Diagnostic& d : diags.entries()) {
      if (d.severity == Severity::kError) error(path, d.code, d.message);
      else if (d.severity == Severity::kWarning) warning(path, d.code, d.message);
    }
  }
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

Outcome convert_one(const ConvertArgs& a, const std::string& input, const fs::path& output, const std::string& format,
                    bool in_folder) {
  Outcome r;
  std::error_code ec;
  if (fs::exists(output, ec) && fs::equivalent(input, output, ec)) {
    r.error(input, "cli.overwrite", "the output would overwrite the input");
    return r;
  }
  InputOptions in = a.in;
  in.path = input;
  in.axes = "gl";  // glTF's convention (and the usual Y-up OBJ): converted once, at import
  in.print_diagnostics = false;  // collapsed below, as one block per file
  LoadedInput m = load_input(in);
  r.lines = collapsed_diagnostics(m.diags);
  r.errors = m.diags.error_count();
  r.warnings = m.diags.warning_count();
  for (const Diagnostic& d : m.diags.entries())
    if (d.severity == Severity::kError && r.first_error.empty()) r.first_error = d.message;
  if (exit_code(m, in) != kExitOk) {
    if (r.first_error.empty()) r.first_error = m.ok ? "error diagnostics with --strict" : "could not be loaded";
    return r;
  }
  if (m.character && format == "obj") {
    if (in_folder) {
      r.skipped = true;
      r.lines.push_back(printable(input) + ": note: skipped: a character converts to glTF (.glb / .gltf) only");
    } else {
      r.error(input, "cli.format", "a character converts to glTF (.glb / .gltf) only");
    }
    return r;
  }
  const Scene& scene = *m.scene;

  std::vector<std::pair<std::string, std::string>> files;  // name, bytes; [0] the main file
  const std::string stem = uri_stem(output.stem().string());
  if (format == "obj") {
    obj::ExportOptions opt;
    opt.stem = stem;
    opt.read_file = [](const std::string& p, std::string& b) { return read_file(p, b); };
    if (a.time.given()) {
      opt.posed = true;
      if (!resolve_time(scene, a.time, opt.clip, opt.time_s)) {
        r.first_error = "no clip named \"" + printable(a.time.clip) + "\"";
        ++r.errors;
        return r;
      }
    }
    obj::ExportResult e = obj::export_obj(scene, opt);
    r.add(input, e.diagnostics);
    if (!e.ok) return r;
    for (obj::OutputFile& f : e.files) files.emplace_back(std::move(f.name), std::move(f.bytes));
  } else {
    gltf::ExportOptions opt;
    opt.binary = format == "glb";
    opt.stem = stem;
    opt.read_file = [](const std::string& p, std::string& b) { return read_file(p, b); };
    opt.generator = std::string("asekit ") + ASEKIT_VERSION;
    gltf::ExportResult e = m.character ? gltf::export_character(*m.character, opt) : gltf::export_gltf(scene, opt);
    r.add(input, e.diagnostics);
    if (!e.ok) return r;
    for (gltf::OutputFile& f : e.files) files.emplace_back(std::move(f.name), std::move(f.bytes));
  }
  if (files.empty()) {
    r.error(input, "cli.export", "nothing to write");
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
        r.error(input, "cli.overwrite",
                "writing " + printable(target.string()) + " would overwrite a file the model was read from; nothing written");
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
      r.error(target.string(), "cli.write", "cannot write: " + err);
      return r;
    }
  }
  r.ok = true;
  return r;
}

// Models by extension, character files (.json) by content.
bool is_input(const fs::path& p) {
  const std::string e = lower_ext(p);
  if (e == "ase" || e == "x" || e == "gltf" || e == "glb") return true;
  if (e != "json") return false;
  FileBytes bytes;
  return bytes.open(p.string(), nullptr) && character::looks_like_character(bytes.view());
}

// stderr for a folder conversion: each file's lines as one block; on a terminal
// a progress line below them, redrawn with '\r' and cleared before each block;
// no progress at all when stderr is not a terminal.
class Console {
 public:
  explicit Console(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
  void file_done(const std::vector<std::string>& lines) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    clear();
    for (const std::string& l : lines) std::fprintf(stderr, "%s\n", l.c_str());
    if (tty_) {
      const std::size_t filled = total_ == 0 ? 30 : done_ * 30 / total_;
      std::fprintf(stderr, "[%s%s] %zu/%zu", std::string(filled, '#').c_str(), std::string(30 - filled, ' ').c_str(),
                   done_, total_);
      shown_ = true;
    }
    std::fflush(stderr);
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    clear();
  }

 private:
  void clear() {
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }
  std::mutex mutex_;
  std::size_t done_ = 0;
  const std::size_t total_;
  const bool tty_;
  bool shown_ = false;
};

int run_convert(const ConvertArgs& a) {
  std::error_code ec;
  const bool dir_input = fs::is_directory(a.in.path, ec);
  std::string format = a.format;
  if (format.empty()) format = dir_input ? "glb" : lower_ext(a.out);
  if (format != "glb" && format != "gltf" && format != "obj") {
    usage_error("cannot tell the output format from \"" + printable(a.out) + "\": use .glb, .gltf or .obj, or --format");
    return kExitUsage;
  }
  if (!dir_input) {
    const fs::path out(a.out);
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path(), ec);
    const Outcome o = convert_one(a, a.in.path, out, format, false);
    for (const std::string& l : o.lines) std::fprintf(stderr, "%s\n", l.c_str());
    return o.ok ? kExitOk : kExitLoadFailed;
  }

  std::vector<fs::path> inputs;
  for (fs::recursive_directory_iterator it(a.in.path, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_input(it->path())) inputs.push_back(it->path());
  }
  std::sort(inputs.begin(), inputs.end());
  const fs::path out_root(a.out);
  fs::create_directories(out_root, ec);
  if (!fs::is_directory(out_root)) {
    usage_error("-o must be a folder when the input is one: " + printable(a.out));
    return kExitLoadFailed;
  }
  std::atomic<std::size_t> next{0};
  std::vector<Outcome> outcomes(inputs.size());
  Console console(inputs.size());
  const auto worker = [&] {
    for (std::size_t i; (i = next++) < inputs.size();) {
      std::error_code ec2;
      const fs::path rel = fs::relative(inputs[i], a.in.path, ec2);
      fs::path out = out_root / (rel.empty() ? inputs[i].filename() : rel);
      out.replace_extension("." + format);
      fs::create_directories(out.parent_path(), ec2);
      outcomes[i] = convert_one(a, inputs[i].string(), out, format, true);
      console.file_done(outcomes[i].lines);
    }
  };
  const unsigned n_threads =
      std::max(1u, std::min<unsigned>(a.jobs ? a.jobs : std::max(1u, std::thread::hardware_concurrency()),
                                      static_cast<unsigned>(std::max<std::size_t>(1, inputs.size()))));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < n_threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  console.finish();
  std::size_t converted = 0, failed = 0, skipped = 0, errors = 0, warnings = 0;
  for (const Outcome& o : outcomes) {
    converted += o.ok, skipped += o.skipped, failed += !o.ok && !o.skipped;
    errors += o.errors, warnings += o.warnings;
  }
  std::fprintf(stderr, "asekit convert: %zu converted, %zu failed, %zu skipped; %zu errors, %zu warnings\n", converted,
               failed, skipped, errors, warnings);
  if (failed != 0) {
    std::fprintf(stderr, "failed:\n");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const Outcome& o = outcomes[i];
      if (!o.ok && !o.skipped) std::fprintf(stderr, "  %s: %s\n", printable(inputs[i].string()).c_str(), o.first_error.c_str());
    }
  }
  return failed == 0 ? kExitOk : kExitLoadFailed;
}

}  // namespace

void register_convert(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = root.add_subcommand(
      "convert", "Export to glTF 2.0 (.glb / .gltf + .bin) or OBJ + MTL; a folder converts every model inside");
  cmd->footer(
      "FILE may be a folder: every .ase, .x, .gltf, .glb and character (.json) file under it is converted, in\n"
      "parallel, into -o FOLDER with the same structure (characters to glTF only). Each file's diagnostics are\n"
      "printed as one block, repeats collapsed; a progress line on a terminal; a summary at the end names the\n"
      "files that failed. Exit 1 when any file failed.");
  add_input_options(*cmd, args->in, false);
  add_up_option(*cmd, args->in.up);
  cmd->add_option("-o,--output", args->out, "Output file (.glb, .gltf, .obj), or a folder when FILE is a folder")->required();
  cmd->add_option("--format", args->format, "Output format (default: from the output's extension; folders: glb)")
      ->check(CLI::IsMember({"glb", "gltf", "obj"}));
  cmd->add_option("-j,--jobs", args->jobs, "Worker threads for a folder (default: one per core)");
  add_time_options(*cmd, args->time, false);
  cmd->callback([args, &run] { run = [args] { return run_convert(*args); }; });
}

}  // namespace asekit::cli
