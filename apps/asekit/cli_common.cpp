#include "cli_common.h"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "asekit/scene/load.h"
#include "asekit/text/encoding.h"

namespace asekit::cli {

void add_input_options(CLI::App& cmd, InputOptions& in, bool with_axes) {
  cmd.add_option("FILE", in.path, "Model file (.ase or .x; detected by content)")->required();
  if (with_axes) {
    cmd.add_option("--axes", in.axes,
                   "Output convention: max (the file's own, right-handed Z up), d3d (the "
                   "lecture's Direct3D: left-handed Y up), gl (right-handed Y up)")
        ->check(CLI::IsMember({"max", "d3d", "gl"}));
  }
  cmd.add_option("--texture-dir", in.texture_dirs,
                 "Extra folder to look for textures in (repeatable)");
  add_encoding_option(cmd, in.encoding);
  cmd.add_flag("--strict", in.strict, "Exit with 1 if any error diagnostic was reported");
}

void add_encoding_option(CLI::App& cmd, std::string& encoding) {
  cmd.add_option("--encoding", encoding,
                 "Code page of the file's names and paths (iconv name: CP949, CP932, CP936, CP1251, "
                 "CP1252, UTF-8, ...); default: detected (docs/encodings.md)")
      ->check(CLI::Validator(
          [](const std::string& name) {
            return text::is_known_encoding(name) ? std::string() : "unknown encoding '" + name + "' (iconv -l lists them)";
          },
          "NAME", "encoding"));
}

void add_time_options(CLI::App& cmd, TimeArgs& t, bool with_tick) {
  CLI::Option* f = cmd.add_option("--frame", t.frame, "Frame number (fractional allowed)");
  CLI::Option* s = cmd.add_option("--time", t.time_s, "Time in seconds on the clip's timeline");
  f->excludes(s);
  if (with_tick) {
    CLI::Option* k = cmd.add_option("--tick", t.tick, "Time in ticks (ASE: frames * ticks per frame)");
    k->excludes(f)->excludes(s);
  }
  cmd.add_option("--clip", t.clip, "Clip (animation set) name; default: the first");
}

bool resolve_time(const Scene& s, const TimeArgs& a, const Clip*& clip, double& time_s) {
  clip = s.animation.clips.empty() ? nullptr : &s.animation.clips.front();
  if (!a.clip.empty()) {
    clip = nullptr;
    for (const Clip& c : s.animation.clips) {
      if (c.name == a.clip) clip = &c;
    }
    if (!clip) {
      std::fprintf(stderr, "asekit: error: no clip named \"%s\"\n", printable(a.clip).c_str());
      return false;
    }
  }
  time_s = clip ? clip->start_s : 0.0;
  if (a.time_s) time_s = *a.time_s;
  if (a.frame) time_s = *a.frame / s.time.frames_per_second;
  if (a.tick) time_s = *a.tick / s.time.ticks_per_second();
  return true;
}

Loaded load_model(const InputOptions& in) {
  Loaded m;
  m.diags.set_file(in.path);
  ImportOptions opt;
  opt.model_path = in.path;
  opt.search_paths = in.texture_dirs;
  opt.encoding = in.encoding;
  // Without --axes the output keeps the file's own convention (docs/cli.md):
  // the format is only known once the bytes are read, so ask for it then.
  const std::optional<Axes> axes = parse_axes(in.axes);
  opt.axes = axes.value_or(Axes::kMax);
  opt.axes_from_format = !axes;
  m.ok = load_model_file(in.path, opt, m.scene, m.diags);
  print_diagnostics(m.diags);
  return m;
}

int exit_code(const Loaded& m, const InputOptions& in) {
  if (!m.ok) return kExitLoadFailed;
  if (in.strict && m.diags.has_errors()) return kExitLoadFailed;
  return kExitOk;
}

void print_diagnostics(const Diagnostics& diags) {
  for (const Diagnostic& d : diags.entries()) std::fprintf(stderr, "%s\n", format(d).c_str());
  if (diags.suppressed() != 0) {
    std::fprintf(stderr, "%s: note: %zu more diagnostics not shown\n",
                 printable(diags.file()).c_str(), diags.suppressed());
  }
}

nlohmann::json diagnostics_json(const Diagnostics& diags) {
  nlohmann::json out = nlohmann::json::array();
  for (const Diagnostic& d : diags.entries()) {
    nlohmann::json j = {{"severity", to_string(d.severity)}, {"code", d.code},
                        {"line", d.line}, {"column", d.column}, {"message", d.message}};
    if (d.byte_offset >= 0) j["byte_offset"] = d.byte_offset;
    out.push_back(std::move(j));
  }
  return out;
}

namespace {
// JSON has no NaN: non-finite numbers become null.
nlohmann::json num(float v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json matrix_json(const Mat4& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) rows.push_back({num(m[i][0]), num(m[i][1]), num(m[i][2]), num(m[i][3])});
  return rows;
}

nlohmann::json vec_json(const Vec3& v) { return {num(v.x), num(v.y), num(v.z)}; }

void print_json(const nlohmann::json& j) {
  const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::fwrite(s.data(), 1, s.size(), stdout);
  std::fputc('\n', stdout);
}

}  // namespace asekit::cli
