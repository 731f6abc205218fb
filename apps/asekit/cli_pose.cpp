#include "cli_pose.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "asekit/core/diagnostics.h"

namespace asekit::cli {

namespace {

bool fail(const std::string& message) {
  usage_error(message);
  return false;
}

std::optional<double> parse_number(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const std::string str(s);
  char* end = nullptr;
  const double v = std::strtod(str.c_str(), &end);
  if (end != str.c_str() + str.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return parts;
}

std::optional<std::size_t> find_clip(const anim::ClipSet& set, std::string_view name, const char* option) {
  const std::int32_t c = set.find_clip(name);
  if (c < 0) {
    fail(std::string(option) + ": no clip named \"" + printable(std::string(name)) + "\"");
    return std::nullopt;
  }
  return static_cast<std::size_t>(c);
}

}  // namespace

void add_pose_options(CLI::App& cmd, PoseArgs& p) {
  cmd.add_option("--blend", p.blend, "Blend clips at the same clip time: A=W,B=W (weights normalised)");
  cmd.add_option("--layer", p.layers,
                 "A clip on a mask over the base: MASK=CLIP[@W] (MASK: a character mask, or a node = its subtree); "
                 "repeatable");
  cmd.add_option("--transition", p.transition,
                 "Crossfade preview FROM:TO@START_S: TO starts at FROM's clip time START_S");
  cmd.add_option("--transition-duration", p.transition_s,
                 "Crossfade seconds when the character file names none (default 0.25)");
}

std::optional<PoseRecipe> PoseRecipe::create(std::shared_ptr<const anim::ClipSet> set, const PoseArgs& args,
                                             std::size_t base_clip, const PoseNames& names) {
  PoseRecipe r;
  r.set_ = std::move(set);
  const anim::ClipSet& cs = *r.set_;
  r.base_ = base_clip;
  if (!args.blend.empty()) {
    float total = 0.f;
    for (std::string_view item : split(args.blend, ',')) {
      const std::size_t eq = item.rfind('=');
      const auto w = eq == std::string_view::npos ? std::nullopt : parse_number(item.substr(eq + 1));
      if (!w || *w < 0.0) {
        fail("--blend: expected CLIP=WEIGHT (a weight >= 0), got \"" + printable(std::string(item)) + "\"");
        return std::nullopt;
      }
      const auto clip = find_clip(cs, item.substr(0, eq), "--blend");
      if (!clip) return std::nullopt;
      r.blend_.push_back({*clip, static_cast<float>(*w)});
      total += static_cast<float>(*w);
    }
    if (!(total > 0.f)) {
      fail("--blend: the weights must sum to more than 0");
      return std::nullopt;
    }
  }
  for (const std::string& spec : args.layers) {
    const std::size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) {
      fail("--layer: expected MASK=CLIP[@WEIGHT], got \"" + printable(spec) + "\"");
      return std::nullopt;
    }
    const std::string mask_name = spec.substr(0, eq);
    std::string clip_name = spec.substr(eq + 1);
    LayerSpec layer;
    if (const std::size_t at = clip_name.rfind('@'); at != std::string::npos) {
      const auto w = parse_number(std::string_view(clip_name).substr(at + 1));
      if (!w || *w < 0.0) {
        fail("--layer: the weight after @ must be a number >= 0, got \"" + printable(spec) + "\"");
        return std::nullopt;
      }
      layer.weight = static_cast<float>(*w);
      clip_name.resize(at);
    }
    const auto clip = find_clip(cs, clip_name, "--layer");
    if (!clip) return std::nullopt;
    layer.clip = *clip;
    for (const PoseNames::Mask& m : names.masks)
      if (m.name == mask_name && m.weights.size() == cs.node_count()) layer.mask = m.weights;
    if (layer.mask.empty()) {
      const std::int32_t node = cs.model().find_node(mask_name);
      if (node < 0) {
        fail("--layer: no mask or node named \"" + printable(mask_name) + "\"");
        return std::nullopt;
      }
      const std::int32_t include[] = {node};
      layer.mask = anim::mask_weights(cs.model(), include);
    }
    r.layers_.push_back(std::move(layer));
  }
  if (!args.transition.empty()) {
    const std::size_t colon = args.transition.find(':');
    const std::size_t at = args.transition.rfind('@');
    const auto start = at == std::string::npos ? std::nullopt
                                               : parse_number(std::string_view(args.transition).substr(at + 1));
    if (colon == std::string::npos || at == std::string::npos || at < colon || !start) {
      fail("--transition: expected FROM:TO@START_S, got \"" + printable(args.transition) + "\"");
      return std::nullopt;
    }
    const std::string from_name = args.transition.substr(0, colon);
    const std::string to_name = args.transition.substr(colon + 1, at - colon - 1);
    const auto from = find_clip(cs, from_name, "--transition");
    const auto to = from ? find_clip(cs, to_name, "--transition") : std::nullopt;
    if (!to) return std::nullopt;
    r.base_ = *from;
    r.to_ = *to;
    r.transition_start_s_ = *start;
    r.transition_s_ = kDefaultTransitionS;
    for (const PoseNames::Transition& t : names.transitions)
      if (t.from == from_name && t.to == to_name) r.transition_s_ = t.duration_s;
    if (args.transition_s) r.transition_s_ = *args.transition_s;
    if (!r.blend_.empty()) {
      fail("--transition and --blend cannot be combined");
      return std::nullopt;
    }
  }
  const std::size_t n = cs.node_count();
  r.pose_.resize(n);
  r.scratch_.resize(n);
  r.inputs_.assign(r.blend_.size(), std::vector<anim::NodeTransform>(n));
  return r;
}

double PoseRecipe::clip_time(std::size_t clip, double t) const {
  const anim::ClipView& v = set_->clips()[clip];
  const double d = v.duration_s();
  if (v.loop && d > 0.0 && (t < 0.0 || t > d)) {
    t = std::fmod(t, d);
    if (t < 0.0) t += d;
  }
  return t;
}

bool PoseRecipe::sample(std::size_t clip, double t, std::span<anim::NodeTransform> out) const {
  return set_->sample_local(clip, clip_time(clip, t), out);
}

bool PoseRecipe::evaluate(double clip_time_s, std::span<Mat4> locals, std::span<Mat4> worlds) {
  const anim::ClipSet& cs = *set_;
  const double t = clip_time_s;
  if (!blend_.empty()) {
    std::vector<anim::BlendInput> in;
    for (std::size_t k = 0; k < blend_.size(); ++k) {
      if (!sample(blend_[k].clip, t, inputs_[k])) return false;
      in.push_back({inputs_[k], blend_[k].weight, {}});
    }
    if (!anim::BlendJob{in, pose_}.Run()) return false;
  } else if (!sample(base_, t, pose_)) {
    return false;
  }
  if (to_ && t >= transition_start_s_) {
    // Playback seconds since the transition started; each clip advances at its speed.
    const anim::ClipView& from = cs.clips()[base_];
    const double elapsed = (t - transition_start_s_) / (from.speed > 0.0 ? from.speed : 1.0);
    if (!sample(*to_, elapsed * cs.clips()[*to_].speed, scratch_)) return false;
    const float w = transition_s_ > 0.0 ? anim::smoothstep01(elapsed / transition_s_) : 1.f;
    const anim::BlendInput in[] = {{pose_, 1.f - w, {}}, {scratch_, w, {}}};
    if (!anim::BlendJob{in, pose_}.Run()) return false;
  }
  for (const LayerSpec& l : layers_) {
    if (!sample(l.clip, t, scratch_)) return false;
    if (!anim::LayerJob{pose_, scratch_, l.weight, l.mask, {}}.Run()) return false;
  }
  return anim::ComposeJob{&cs.model(), cs.order(), pose_, locals, worlds}.Run();
}

std::shared_ptr<const Scene> borrow(const Scene& s) { return std::shared_ptr<const Scene>(std::shared_ptr<void>(), &s); }

std::optional<PoseRecipe> make_recipe(const Scene& scene, const Clip* clip, const PoseArgs& args, bool& failed) {
  failed = false;
  if (!args.given()) return std::nullopt;
  auto set = anim::ClipSet::from_scene(borrow(scene));
  const std::size_t base =
      clip && !scene.animation.clips.empty() ? static_cast<std::size_t>(clip - scene.animation.clips.data()) : 0;
  auto recipe = PoseRecipe::create(set, args, base);
  failed = !recipe;
  return recipe;
}

std::optional<PoseRecipe> make_recipe(const LoadedInput& input, std::int32_t clip, const PoseArgs& args,
                                      bool& failed) {
  failed = false;
  if (!args.given()) return std::nullopt;
  PoseNames names;
  if (input.character) {
    const Scene& model = *input.scene;
    const auto& doc = input.character->doc;
    for (std::size_t i = 0; i < doc.masks.size() && i < input.character->masks.size(); ++i) {
      PoseNames::Mask m;
      m.name = doc.masks[i].name;
      m.weights.assign(model.nodes.size(), 0.f);
      for (const std::int32_t node : input.character->masks[i])
        if (node >= 0 && static_cast<std::size_t>(node) < model.nodes.size()) m.weights[node] = 1.f;
      names.masks.push_back(std::move(m));
    }
    for (const auto& t : doc.transitions) names.transitions.push_back({t.from, t.to, t.duration_s});
  }
  auto recipe = PoseRecipe::create(input.clips, args, clip < 0 ? 0 : static_cast<std::size_t>(clip), names);
  failed = !recipe;
  return recipe;
}

PoseResult evaluate_command_pose(const LoadedInput& input, const TimeArgs& time, const PoseArgs& args,
                                 std::span<Mat4> locals, std::span<Mat4> worlds, CommandPose& out) {
  if (!resolve_clip_time(input, time, out.clip, out.clip_time_s)) return PoseResult::kBadUsage;
  bool bad = false;
  std::optional<PoseRecipe> recipe = make_recipe(input, out.clip, args, bad);
  if (bad) return PoseResult::kBadUsage;
  const Scene& s = *input.scene;
  bool ok = false;
  if (recipe) {
    ok = recipe->evaluate(out.clip_time_s, locals, worlds);
    out.source_time_s = out.clip_time_s + recipe->base_start_s();
  } else if (out.clip >= 0) {
    const auto clip = static_cast<std::size_t>(out.clip);
    ok = input.clips->sample(clip, out.clip_time_s, locals, worlds);
    out.source_time_s = input.clips->clips()[clip].source_time_s(out.clip_time_s);
  } else {
    const anim::PoseBindings rest = anim::PoseBindings::build(s, nullptr);
    ok = anim::PoseJob{&s, nullptr, &rest, 0.0, {}, locals, worlds}.Run();
    out.source_time_s = out.clip_time_s;
  }
  return ok ? PoseResult::kOk : PoseResult::kFailed;
}

}  // namespace asekit::cli
