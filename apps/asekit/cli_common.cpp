#include "cli_common.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>
#include <algorithm>
#include <fmt/format.h>

#include "asekit/core/text.h"
#include "asekit/core/file.h"
#include "asekit/import/load.h"
#include "asekit/scene/reorient.h"
#include "asekit/text/encoding.h"

namespace asekit::cli {

void add_input_options(CLI::App& cmd, InputOptions& in, bool with_axes) {
  cmd.add_option("FILE", in.path, "Model file (.ase, .x, glTF) or character file (.character.json); detected by content")->required();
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
  cmd.add_option("--ticks-per-second", in.ticks_per_second,
                 "X files: ticks per second of the animation keys, overriding AnimTicksPerSecond "
                 "and the frame-keyed rule (docs/x-notes.md)")
      ->check(CLI::PositiveNumber);
}

void add_up_option(CLI::App& cmd, std::string& up) {
  cmd.add_option("--up", up,
                 "The content's up axis in the file's own coordinates when it is not the format's "
                 "(ASE: z, X and glTF: y): y or z. The model is rotated to stand up (e.g. --up z "
                 "for an .X file exported Z-up); for a character, its model and animation sources")
      ->check(CLI::IsMember({"y", "z", "Y", "Z"}));
}

void apply_up(Scene& scene, const std::string& up) {
  const std::optional<UpAxis> u = parse_up_axis(up);
  if (!u) return;
  reorient_up(scene, native_axes(scene.format), *u);
}

const CLI::Validator kFinite(
    [](std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      return std::isfinite(v) ? std::string() : "not a finite number: " + text;
    },
    "FINITE");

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
  CLI::Option* f = cmd.add_option("--frame", t.frame, "Frame number (fractional allowed)")->check(kFinite);
  CLI::Option* s = cmd.add_option("--time", t.time_s, "Time in seconds on the clip's timeline")->check(kFinite);
  f->excludes(s);
  if (with_tick) {
    CLI::Option* k = cmd.add_option("--tick", t.tick, "Time in ticks (ASE: frames * ticks per frame)")->check(kFinite);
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
      std::vector<std::string> names;
      for (const Clip& c : s.animation.clips) names.push_back(c.name);
      usage_error(unknown_name_message("clip", a.clip, names, false));
      return false;
    }
  }
  time_s = clip ? clip->start_s : 0.0;
  if (a.time_s) time_s = *a.time_s;
  if (a.frame) time_s = *a.frame / s.time.frames_per_second;
  if (a.tick) time_s = *a.tick / s.time.ticks_per_second();
  return true;
}

namespace {

bool is_character_file(const std::string& path) {
  FileBytes bytes;
  std::string err;
  return bytes.open(path, &err) && character::looks_like_character(bytes.view());
}

}  // namespace

double clip_fps(const anim::ClipSet& set, std::int32_t clip) {
  if (clip < 0) return set.model().time.frames_per_second;
  const anim::ClipView& v = set.clips()[static_cast<std::size_t>(clip)];
  if (v.source < 0 || static_cast<std::size_t>(v.source) >= set.sources().size()) return set.model().time.frames_per_second;
  return set.sources()[static_cast<std::size_t>(v.source)].scene->time.frames_per_second;
}

namespace {

// load_model() once the file is known not to be a character.
Loaded load_plain_model(const InputOptions& in) {
  Loaded m;
  m.diags.set_file(in.path);
  ImportOptions opt;
  opt.model_path = in.path;
  opt.search_paths = in.texture_dirs;
  opt.ticks_per_second = in.ticks_per_second;
  opt.encoding = in.encoding;
  // Without --axes the output keeps the file's own convention (docs/cli.md):
  // the format is only known once the bytes are read, so ask for it then.
  const std::optional<Axes> axes = parse_axes(in.axes);
  opt.axes = axes.value_or(Axes::kMax);
  opt.axes_from_format = !axes;
  m.ok = load_model_file(in.path, opt, m.scene, m.diags);
  if (m.ok) apply_up(m.scene, in.up);
  if (in.print_diagnostics) print_diagnostics(m.diags);
  return m;
}

}  // namespace

Loaded load_model(const InputOptions& in) {
  if (!is_character_file(in.path)) return load_plain_model(in);
  Loaded m;
  m.diags.set_file(in.path);
  m.diags.error("cli.character", {}, "a character file: this command does not read characters yet "
                                     "(info, sample, mesh, render, convert, events, view and character check do)");
  if (in.print_diagnostics) print_diagnostics(m.diags);
  return m;
}

LoadedInput load_input(const InputOptions& in) {
  LoadedInput m;
  m.diags.set_file(in.path);
  if (!is_character_file(in.path)) {
    Loaded plain = load_plain_model(in);
    m.ok = plain.ok;
    m.diags = std::move(plain.diags);
    if (m.ok) {
      m.scene = std::make_shared<const Scene>(std::move(plain.scene));
      m.clips = anim::ClipSet::from_scene(m.scene);
    }
    return m;
  }
  auto c = std::make_shared<character::LoadedCharacter>();
  m.ok = character::load_character(in.path, character_options(in), *c, m.diags);
  if (in.print_diagnostics) print_diagnostics(m.diags);
  if (m.ok) {
    m.scene = c->model;
    m.clips = c->clips;
    m.character = std::move(c);
  }
  return m;
}

character::LoadOptions character_options(const InputOptions& in) {
  character::LoadOptions opt;
  const std::optional<Axes> axes = parse_axes(in.axes);
  opt.axes = axes.value_or(Axes::kMax);
  opt.axes_from_format = !axes;
  opt.search_dirs = in.texture_dirs;
  opt.encoding = in.encoding;
  opt.ticks_per_second = in.ticks_per_second;
  opt.cache = in.cache;
  opt.up = parse_up_axis(in.up);
  return opt;
}

int exit_code(const LoadedInput& m, const InputOptions& in) {
  if (!m.ok) return kExitLoadFailed;
  if (in.strict && m.diags.has_errors()) return kExitLoadFailed;
  return kExitOk;
}

bool resolve_clip_time(const LoadedInput& m, const TimeArgs& a, std::int32_t& clip, double& clip_time_s) {
  const anim::ClipSet& set = *m.clips;
  clip = set.clips().empty() ? -1 : 0;
  if (!a.clip.empty()) {
    clip = set.find_clip(a.clip);
    if (clip < 0) {
      std::vector<std::string> names;
      for (const anim::ClipView& v : set.clips()) names.push_back(v.name);
      usage_error(unknown_name_message("clip", a.clip, names, false));
      return false;
    }
  }
  const double start = clip < 0 ? 0.0 : set.clips()[static_cast<std::size_t>(clip)].start_s;
  const TimeInfo& time = m.scene->time;
  if (!m.character) {
    // The scene timeline (docs/cli.md), measured from the clip's start.
    double t = start;
    if (a.time_s) t = *a.time_s;
    if (a.frame) t = *a.frame / time.frames_per_second;
    if (a.tick) t = *a.tick / time.ticks_per_second();
    clip_time_s = t - start;
    return true;
  }
  const double fps = clip_fps(set, clip);
  clip_time_s = 0.0;
  if (a.time_s) clip_time_s = *a.time_s;
  if (a.frame) clip_time_s = *a.frame / fps;
  if (a.tick) clip_time_s = *a.tick / (fps * time.ticks_per_frame);
  return true;
}

int exit_code(const Loaded& m, const InputOptions& in) {
  if (!m.ok) return kExitLoadFailed;
  if (in.strict && m.diags.has_errors()) return kExitLoadFailed;
  return kExitOk;
}

void usage_error(const std::string& message) { std::fprintf(stderr, "asekit: error: %s\n", message.c_str()); }

std::string diagnostic_line(const Diagnostic& d) { return d.code.empty() ? format(d) : format(d) + " [" + d.code + "]"; }

std::string file_error_line(const std::string& path, const std::string& code, const std::string& message) {
  return printable(path) + ": error: " + message + " [" + code + "]";
}

void file_error(const std::string& path, const std::string& code, const std::string& message) {
  std::fprintf(stderr, "%s\n", file_error_line(path, code, message).c_str());
}

void print_diagnostics(const Diagnostics& diags) {
  for (const Diagnostic& d : diags.entries()) std::fprintf(stderr, "%s\n", diagnostic_line(d).c_str());
  if (diags.suppressed() != 0) {
    std::fprintf(stderr, "%s: note: %zu more diagnostics not shown\n",
                 printable(diags.file()).c_str(), diags.suppressed());
  }
}

std::vector<std::string> collapsed_diagnostics(const Diagnostics& diags) {
  struct Group {
    const Diagnostic* first;
    std::size_t count;
  };
  std::vector<Group> groups;
  std::map<std::tuple<Severity, std::string, std::string, std::string>, std::size_t> index;
  for (const Diagnostic& d : diags.entries()) {
    const auto it = index.try_emplace({d.severity, d.file, d.code, d.message}, groups.size()).first;
    if (it->second == groups.size()) groups.push_back({&d, 0});
    ++groups[it->second].count;
  }
  std::vector<std::string> lines;
  for (const Group& g : groups) {
    std::string l = diagnostic_line(*g.first);
    if (g.count > 1) l += " (" + std::to_string(g.count - 1) + " more like this)";
    lines.push_back(std::move(l));
  }
  if (diags.suppressed() != 0)
    lines.push_back(printable(diags.file()) + ": note: " + std::to_string(diags.suppressed()) + " more diagnostics not shown");
  return lines;
}

namespace {

// Levenshtein distance, case-insensitive (names are short: a row of ints).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string unknown_name_message(const char* what, const std::string& name, const std::vector<std::string>& known,
                                 bool closest_only) {
  constexpr std::size_t kListed = 5;
  std::string msg = fmt::format("no {} named \"{}\"", what, printable(name));
  if (known.empty()) return msg + fmt::format(" (there are no {}s)", what);
  std::vector<std::string> shown = known;
  if (closest_only) {
    // Names containing the given one (case-insensitive) first, then by edit distance.
    const std::string want = to_lower_ascii(name);
    std::vector<std::pair<std::size_t, std::string>> ranked;
    for (const std::string& k : known) {
      const std::string l = to_lower_ascii(k);
      ranked.emplace_back(l.find(want) != std::string::npos ? 0 : 1 + edit_distance(want, l), k);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    shown.clear();
    for (std::size_t i = 0; i < ranked.size() && i < kListed; ++i) shown.push_back(ranked[i].second);
  }
  std::string list;
  for (std::size_t i = 0; i < shown.size() && i < 20; ++i) list += (i ? ", \"" : "\"") + printable(shown[i]) + "\"";
  if (shown.size() > 20) list += fmt::format(", ... ({} in all)", shown.size());
  return msg + (closest_only ? "; closest: " : fmt::format("; the {}s are: ", what)) + list;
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
