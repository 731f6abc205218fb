// asekit events FILE --clip NAME --from S --to S [--step S] [--json]: the events a
// character clip fires while it plays (docs/character.md, docs/cli.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "cli_common.h"

namespace asekit::cli {

namespace {

struct EventsArgs {
  InputOptions in;
  std::string clip;
  double from_s = 0.0, to_s = 0.0, step_s = 1.0 / 30.0;
  bool json = false;
};

// Clip time after `play_s` seconds of playback from the clip's start (a clock at speed s).
double clip_time_at(const anim::ClipView& v, double play_s) {
  const double t = play_s * v.speed, d = v.duration_s();
  if (!(d > 0.0)) return 0.0;
  if (!v.loop) return std::clamp(t, 0.0, d);
  const double w = std::fmod(t, d);
  return w < 0.0 ? w + d : w;
}

// Clip time `delta` after clip time t: wrapped (loop) or held at the end.
double advance(const anim::ClipView& v, double t, double delta) {
  const double d = v.duration_s();
  if (!(d > 0.0)) return 0.0;
  t += delta;
  if (!v.loop) return std::min(t, d);
  if (t >= d) t = t - d < d ? t - d : std::fmod(t, d);
  return t;
}

struct Fired {
  double time_s, clip_time_s;
  std::uint32_t id;
};

// Event `id` of view `clip`: the character's, or the model's own
// (Clip::events, e.g. a character's GLB read back); none when it has neither.
struct EventText {
  std::string name, bone, data_json;
};
std::optional<EventText> event_text(const LoadedInput& m, std::size_t clip, std::uint32_t id) {
  if (m.character) {
    const character::Event& e = m.character->event(clip, id);
    return EventText{e.name, e.bone, e.data_json};
  }
  const anim::ClipView& v = m.clips->clips()[clip];
  const auto& clips = m.scene->animation.clips;
  if (v.source != 0 || v.source_clip < 0 || static_cast<std::size_t>(v.source_clip) >= clips.size()) return std::nullopt;
  const std::vector<ClipEvent>& events = clips[static_cast<std::size_t>(v.source_clip)].events;
  if (id >= events.size()) return std::nullopt;
  return EventText{events[id].name, events[id].bone, events[id].data_json};
}

std::vector<Fired> play(const anim::ClipView& v, const EventsArgs& a) {
  std::vector<Fired> out;
  std::vector<anim::FiredEvent> buf(v.event_times_s.size() + 1);
  double clip_t = clip_time_at(v, a.from_s);
  // Counted steps, so a fractional step cannot drift past --to; at least one
  // (of length 0 when --from == --to) so that a start event fires.
  const double span = a.to_s - a.from_s;
  if (span < 0.0) return out;  // playing backwards fires nothing
  const long long steps = span > 0.0 ? std::max(1LL, static_cast<long long>(std::ceil(span / a.step_s - 1e-9))) : 1;
  for (long long i = 0; i < steps; ++i) {
    const double t0 = a.from_s + static_cast<double>(i) * a.step_s;
    const double dt = std::clamp(a.to_s - t0, 0.0, a.step_s);
    const bool starting = i == 0;
    std::size_t n = anim::fire_events(v.event_times_s, v.duration_s(), v.loop, clip_t, dt * v.speed, starting, buf);
    if (n > buf.size()) {
      buf.resize(n);
      n = anim::fire_events(v.event_times_s, v.duration_s(), v.loop, clip_t, dt * v.speed, starting, buf);
    }
    for (std::size_t k = 0; k < n; ++k) out.push_back({t0 + buf[k].after_s / v.speed, buf[k].clip_time_s, buf[k].id});
    // The next step starts exactly where this one ended, so an event on a step
    // boundary fires once, not twice (recomputing from the playback time rounds).
    clip_t = advance(v, clip_t, dt * v.speed);
  }
  return out;
}

int run_events(const EventsArgs& a) {
  if (!(a.step_s > 0.0) || !std::isfinite(a.from_s) || !std::isfinite(a.to_s)) {
    usage_error("--step must be > 0 and --from / --to finite");
    return kExitUsage;
  }
  if ((a.to_s - a.from_s) / a.step_s > 1e7) {
    usage_error("more than 10^7 steps; use a larger --step");
    return kExitUsage;
  }
  LoadedInput m = load_input(a.in);
  if (!m.ok) return exit_code(m, a.in);
  const std::int32_t ci = m.clips->find_clip(a.clip);
  if (ci < 0) {
    std::vector<std::string> names;
    for (const anim::ClipView& v : m.clips->clips()) names.push_back(v.name);
    usage_error(unknown_name_message("clip", a.clip, names, false));
    return kExitUsage;
  }
  const auto c = static_cast<std::size_t>(ci);
  const anim::ClipView& v = m.clips->clips()[c];
  const std::vector<Fired> fired = play(v, a);
  nlohmann::json arr = nlohmann::json::array();
  for (const Fired& f : fired) {
    const std::optional<EventText> e = event_text(m, c, f.id);
    const std::string name = e ? e->name : fmt::format("event{}", f.id);
    if (!a.json) {
      fmt::print("{:.6f} {:.6f} {}{}{}\n", f.time_s, f.clip_time_s, printable(name),
                 e && !e->bone.empty() ? " bone " + printable(e->bone) : "",
                 e && !e->data_json.empty() ? " data " + e->data_json : "");
      continue;
    }
    nlohmann::json j = {{"time_s", f.time_s}, {"clip_time_s", f.clip_time_s}, {"name", printable(name)}};
    j["bone"] = e && !e->bone.empty() ? nlohmann::json(printable(e->bone)) : nlohmann::json(nullptr);
    j["data"] = e && !e->data_json.empty() ? nlohmann::json::parse(e->data_json, nullptr, false) : nlohmann::json(nullptr);
    arr.push_back(std::move(j));
  }
  if (a.json) print_json(arr);
  return exit_code(m, a.in);
}

}  // namespace

void register_events(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<EventsArgs>();
  CLI::App* cmd = root.add_subcommand("events", "The events a character clip fires while it plays");
  add_input_options(*cmd, args->in, false);
  cmd->add_option("--clip", args->clip, "Character clip")->required();
  cmd->add_option("--from", args->from_s, "Playback time to start at, seconds (speed applies)")->required();
  cmd->add_option("--to", args->to_s, "Playback time to stop at, seconds")->required();
  cmd->add_option("--step", args->step_s, "Playback step, seconds (default 1/30)");
  cmd->add_flag("--json", args->json, "An array, one object per event (docs/cli.md)");
  cmd->callback([args, &run] { run = [args] { return run_events(*args); }; });
}

}  // namespace asekit::cli
