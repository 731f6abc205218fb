// The pose options of `sample`, `mesh` and `render`: --blend, --layer and
// --transition (docs/cli.md "Blending"), parsed once and evaluated per time.
//
// Times: the command resolves --time / --frame for its --clip as without these
// options, giving a CLIP time (seconds since that clip's start); every clip named
// here is sampled at that same clip time (with --transition it is FROM's), looping
// clips wrap, one-shot clips hold their ends.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/anim/blend.h"
#include "asekit/anim/clip_set.h"
#include "cli_common.h"

namespace asekit::cli {

struct PoseArgs {
  std::string blend;                // "A=W,B=W"
  std::vector<std::string> layers;  // "MASK=CLIP[@W]", repeatable
  std::string transition;           // "FROM:TO@START_S"
  std::optional<double> transition_s;  // --transition-duration
  bool given() const { return !blend.empty() || !layers.empty() || !transition.empty(); }
};
void add_pose_options(CLI::App& cmd, PoseArgs& p);

// What a character file adds (empty for a plain model): named masks and transition
// durations. A mask name that is not here is looked up as a node name, meaning that
// node's subtree.
struct PoseNames {
  struct Mask {
    std::string name;
    std::vector<float> weights;  // one per model node (anim::mask_weights)
  };
  struct Transition {
    std::string from, to;
    double duration_s = 0.0;
  };
  std::vector<Mask> masks;
  std::vector<Transition> transitions;
};

inline constexpr double kDefaultTransitionS = 0.25;

class PoseRecipe {
 public:
  // Parses the options and binds their names to clips of `set` (`base_clip`: the
  // --clip's view, whose timeline the command's time is on). Prints
  // "asekit: error: ..." to stderr and returns nullopt on bad syntax, an unknown
  // clip or mask, or weights that do not sum to more than 0.
  static std::optional<PoseRecipe> create(std::shared_ptr<const anim::ClipSet> set, const PoseArgs& args,
                                          std::size_t base_clip, const PoseNames& names = {});

  // The pose at clip time `clip_time_s` (seconds since the base clip's start; every
  // clip named is sampled at this clip time): locals and worlds of set.node_count()
  // entries, in the model's axes.
  bool evaluate(double clip_time_s, std::span<Mat4> locals, std::span<Mat4> worlds);
  // The base clip's start on its source timeline (scene seconds = clip time + this).
  double base_start_s() const { return set_->clips()[base_].start_s; }

 private:
  struct Weighted {
    std::size_t clip = 0;
    float weight = 1.f;
  };
  struct LayerSpec {
    std::size_t clip = 0;
    float weight = 1.f;
    std::vector<float> mask;
  };
  double clip_time(std::size_t clip, double t) const;
  bool sample(std::size_t clip, double t, std::span<anim::NodeTransform> out) const;

  std::shared_ptr<const anim::ClipSet> set_;
  std::size_t base_ = 0;
  std::vector<Weighted> blend_;
  std::vector<LayerSpec> layers_;
  std::optional<std::size_t> to_;
  double transition_start_s_ = 0.0, transition_s_ = kDefaultTransitionS;
  std::vector<anim::NodeTransform> pose_, scratch_;
  std::vector<std::vector<anim::NodeTransform>> inputs_;
};

}  // namespace asekit::cli

namespace asekit::cli {
// The scene as a shared pointer that does not own it (the ClipSet of a command
// lives no longer than the command's Loaded scene).
std::shared_ptr<const Scene> borrow(const Scene& s);
// pose_args.given(): the recipe over ClipSet::from_scene(scene) for --clip `clip`
// (nullptr: the first); otherwise nullopt without a message. `failed` is set when
// the options are bad (the message is printed).
std::optional<PoseRecipe> make_recipe(const Scene& scene, const Clip* clip, const PoseArgs& args, bool& failed);
// The same over a model or character file (cli_common.h load_input): a character's
// masks and transition durations are used by name; `clip` is the --clip's view (-1:
// none, then the first).
std::optional<PoseRecipe> make_recipe(const LoadedInput& input, std::int32_t clip, const PoseArgs& args,
                                      bool& failed);

// The one pose `sample` and `mesh` print: --clip and --time / --frame / --tick
// resolved (resolve_clip_time), then the pose options' recipe, else the clip's
// pose, else (no clip) the rest pose, into spans of the model's node count.
struct CommandPose {
  std::int32_t clip = -1;      // the --clip's view, -1: none
  double clip_time_s = 0.0;    // seconds since that clip's start
  double source_time_s = 0.0;  // on the source timeline (vertex animation runs there)
};
enum class PoseResult : std::uint8_t { kOk, kBadUsage, kFailed };
PoseResult evaluate_command_pose(const LoadedInput& input, const TimeArgs& time, const PoseArgs& args,
                                 std::span<Mat4> locals, std::span<Mat4> worlds, CommandPose& out);
}  // namespace asekit::cli
