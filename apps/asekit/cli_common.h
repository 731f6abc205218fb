// The pieces every asekit subcommand shares: loading by content, printing
// diagnostics, exit codes (docs/cli.md), and JSON for matrices.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asekit/anim/clip_set.h"
#include "asekit/character/loaded.h"
#include "asekit/core/axes.h"
#include "asekit/core/diagnostics.h"
#include "asekit/scene/scene.h"

namespace asekit::cli {

// Exit codes of docs/cli.md.
inline constexpr int kExitOk = 0;
inline constexpr int kExitLoadFailed = 1;
inline constexpr int kExitUsage = 2;

using RunFn = std::function<int()>;

// Options every command that reads a model takes.
struct InputOptions {
  std::string path;
  std::string axes = "";            // empty: the format's default
  std::vector<std::string> texture_dirs;
  std::string encoding;             // --encoding: the strings' code page; empty: detected
  bool strict = false;
  double ticks_per_second = 0.0;    // X: overrides AnimTicksPerSecond; 0 = the file's
  bool print_diagnostics = true;    // false: load_* leave printing to the caller
  character::ModelCache* cache = nullptr;  // a character's models: shared through it (null: a private cache)
  std::string up;                   // --up y|z: the content's up axis in the file's coordinates; empty: the format's
};
void add_input_options(CLI::App& cmd, InputOptions& in, bool with_axes);
// --up y|z (render, convert, view): the model is rotated after loading so that
// that axis of the file stands up (asekit/scene/reorient.h); model files only.
void add_up_option(CLI::App& cmd, std::string& up);
// Applies InputOptions::up to a loaded model (nothing when it is empty): the
// rotation of asekit/scene/reorient.h for the file's own convention.
void apply_up(Scene& scene, const std::string& up);
// --encoding NAME, checked against iconv (part of add_input_options).
void add_encoding_option(CLI::App& cmd, std::string& encoding);

struct Loaded {
  Scene scene;
  Diagnostics diags;
  bool ok = false;                  // the file could be read and recognised
};

// When to evaluate: exactly one of --frame / --time (/ --tick), on a clip's
// timeline (docs/cli.md: --frame F is F / frames_per_second seconds).
struct TimeArgs {
  std::optional<double> frame, time_s, tick;
  std::string clip;  // empty: the first clip
  bool given() const { return frame || time_s || tick; }
};
// Refuses NaN and infinities in a number option: a usage error (exit 2), the
// same for every command and every time option.
extern const CLI::Validator kFinite;
// Adds --frame, --time (and --tick when with_tick) as mutually exclusive
// options (finite numbers), plus --clip.
void add_time_options(CLI::App& cmd, TimeArgs& t, bool with_tick);
// Picks the clip (nullptr when the scene has none) and the time in seconds.
// Returns false, with a message on stderr, for an unknown --clip name.
bool resolve_time(const Scene& s, const TimeArgs& a, const Clip*& clip, double& time_s);

// Reads, detects the format by content, parses and imports. Diagnostics are
// printed to stderr as they stand after loading (one per line).
Loaded load_model(const InputOptions& in);

// 0, or 1 when the model could not be loaded or --strict saw an error.
int exit_code(const Loaded& m, const InputOptions& in);

// A model file or a character file (docs/character.md; detected by content: a
// JSON object with the key "asekit_character"), as the model Scene and its
// clips. For a plain model the clips are anim::ClipSet::from_scene (one view
// per clip, its full range); for a character, one view per character clip.
// Diagnostics are printed to stderr as they stand after loading.
struct LoadedInput {
  std::shared_ptr<const Scene> scene;                            // the model (null when !ok)
  std::shared_ptr<const anim::ClipSet> clips;                    // never null when ok
  std::shared_ptr<const character::LoadedCharacter> character;   // null for a plain model
  Diagnostics diags;
  bool ok = false;  // the file (and a character's model) could be read and recognised
};
LoadedInput load_input(const InputOptions& in);
// The character load options load_input uses for `in` (axes, --texture-dir, encoding, cache).
character::LoadOptions character_options(const InputOptions& in);
int exit_code(const LoadedInput& m, const InputOptions& in);

// The clip view --clip names (default: the first) and the time on its own
// timeline in seconds (clip time, 0..duration, what ClipSet::sample takes).
// Plain models keep docs/cli.md's meaning of --time / --frame / --tick (the
// scene timeline; the clip's start when none is given); for a character they
// are clip time (--frame F = F / fps of the clip's source). `clip` is -1 for a
// model without clips. False, with a message on stderr, for an unknown name.
bool resolve_clip_time(const LoadedInput& m, const TimeArgs& a, std::int32_t& clip, double& clip_time_s);
// The frame rate --frame counts in for view `clip` of `set` (its source scene's).
double clip_fps(const anim::ClipSet& set, std::int32_t clip);

// Messages on stderr (docs/cli.md "Messages"): problems with the command line are
// "asekit: error: MESSAGE"; problems with a file "PATH[:LINE:COL]: error: MESSAGE [CODE]".
void usage_error(const std::string& message);  // prints "asekit: error: MESSAGE"
std::string diagnostic_line(const Diagnostic& d);  // format(d) + " [CODE]"
std::string file_error_line(const std::string& path, const std::string& code, const std::string& message);
// Prints file_error_line to stderr.
void file_error(const std::string& path, const std::string& code, const std::string& message);
void print_diagnostics(const Diagnostics& diags);
// The lines print_diagnostics would print, with repeats collapsed: diagnostics of
// the same severity, code and message (at other positions) are printed once, at
// the first, followed by " (N more like this)".
std::vector<std::string> collapsed_diagnostics(const Diagnostics& diags);
// "no clip named X" plus the clips there are; "no node named X" plus up to five
// close names (shared prefix, then edit distance). For usage_error.
std::string unknown_name_message(const char* what, const std::string& name, const std::vector<std::string>& known,
                                 bool closest_only);
nlohmann::json diagnostics_json(const Diagnostics& diags);
nlohmann::json matrix_json(const Mat4& m);  // 4 rows; row i = m[i]
nlohmann::json vec_json(const Vec3& v);

// Prints JSON to stdout (numbers as compact as they round-trip).
void print_json(const nlohmann::json& j);

// The subcommands.
void register_info(CLI::App& root, RunFn& run);
void register_mesh(CLI::App& root, RunFn& run);
void register_sample(CLI::App& root, RunFn& run);
void register_render(CLI::App& root, RunFn& run);  // with ASEKIT_HAVE_RENDER
void register_convert(CLI::App& root, RunFn& run);
void register_character(CLI::App& root, RunFn& run);  // character init | check
void register_events(CLI::App& root, RunFn& run);
void register_view(CLI::App& root, RunFn& run);    // with ASEKIT_HAVE_VIEWER

}  // namespace asekit::cli
