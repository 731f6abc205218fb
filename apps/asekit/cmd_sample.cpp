// asekit sample FILE (--frame F | --time S | --tick T) [--clip NAME] [--node NAME] [--blend ..] [--layer ..]
// [--transition ..] [--axes A] [--json]:
// the evaluated pose, one entry per node in file order (docs/cli.md).
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "asekit/anim/clip_set.h"
#include "asekit/anim/pose.h"
#include "asekit/anim/time.h"
#include "cli_common.h"
#include "cli_pose.h"

namespace asekit::cli {

namespace {

struct SampleArgs {
  InputOptions in;
  TimeArgs time;
  PoseArgs pose;
  std::string node;  // --node: print only this one
  bool json = false;
};

void print_matrix(const Mat4& m) {
  for (int r = 0; r < 4; ++r) fmt::print("    {: .6f} {: .6f} {: .6f} {: .6f}\n", m[r][0], m[r][1], m[r][2], m[r][3]);
}

int run_sample(const SampleArgs& a) {
  LoadedInput m = load_input(a.in);
  if (!m.ok) return exit_code(m, a.in);
  const Scene& s = *m.scene;
  std::int32_t only = kNone;
  if (!a.node.empty()) {
    only = s.find_node(a.node);
    if (only == kNone) {
      std::vector<std::string> names;
      for (const Node& n : s.nodes) names.push_back(n.name);
      usage_error("--node: " + unknown_name_message("node", a.node, names, true));
      return kExitUsage;
    }
  }
  const auto shown = [only](std::size_t i) { return only == kNone || static_cast<std::int32_t>(i) == only; };

  std::vector<Mat4> locals(s.nodes.size()), worlds(s.nodes.size());
  CommandPose pose;
  const PoseResult r = evaluate_command_pose(m, a.time, a.pose, locals, worlds, pose);
  if (r == PoseResult::kBadUsage) return kExitUsage;
  const std::int32_t clip = pose.clip;
  const double clip_t = pose.clip_time_s;
  if (r == PoseResult::kFailed) {
    usage_error(fmt::format("cannot evaluate the pose at time {}", clip_t));
    return kExitUsage;
  }
  // Plain models print the scene timeline (docs/cli.md), characters the clip's own.
  const double t = m.character || clip < 0 ? clip_t : clip_t + m.clips->clips()[static_cast<std::size_t>(clip)].start_s;
  const anim::ClipView* view = clip < 0 ? nullptr : &m.clips->clips()[static_cast<std::size_t>(clip)];
  const double frame = anim::seconds_to_frames(s.time, t);
  const double tick = anim::seconds_to_ticks(s.time, t);
  if (a.json) {
    nlohmann::json j;
    j["time_s"] = t;
    j["frame"] = frame;
    j["tick"] = tick;
    j["axes"] = std::string(to_string(s.axes));
    j["clip"] = view ? nlohmann::json(printable(view->name)) : nlohmann::json(nullptr);
    nlohmann::json nodes = nlohmann::json::array();
    for (std::size_t i = 0; i < s.nodes.size(); ++i)
      if (shown(i)) nodes.push_back({{"name", s.nodes[i].name}, {"local", matrix_json(locals[i])},
                       {"world", matrix_json(worlds[i])}});
    j["nodes"] = nodes;
    print_json(j);
    return exit_code(m, a.in);
  }
  fmt::print("{}: time {} s (frame {}, tick {}), axes {}\n", printable(a.in.path), t, frame, tick, to_string(s.axes));
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    if (!shown(i)) continue;
    fmt::print("{}\n  local:\n", printable(s.nodes[i].name));
    print_matrix(locals[i]);
    fmt::print("  world:\n");
    print_matrix(worlds[i]);
  }
  return exit_code(m, a.in);
}

}  // namespace

void register_sample(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<SampleArgs>();
  CLI::App* cmd = root.add_subcommand(
      "sample", "Evaluate the pose (local and world matrices) at a time: one of --frame, --time, --tick is required");
  add_input_options(*cmd, args->in, true);
  add_time_options(*cmd, args->time, true);
  add_pose_options(*cmd, args->pose);
  cmd->add_option("--node", args->node, "Print only this node (its name as info lists it)");
  cmd->footer("One of --frame, --time or --tick is required.");
  cmd->add_flag("--json", args->json, "One JSON object (docs/cli.md)");
  cmd->callback([args, &run] {
    if (!args->time.given())
      throw CLI::RequiredError("one of --frame, --time, --tick");
    run = [args] { return run_sample(*args); };
  });
}

}  // namespace asekit::cli
