// asekit view [FILE]: the interactive viewer (docs/cli.md, docs/viewer.md).
// Thin: parses the options and hands them to view::run_viewer.
#include <cstdio>

#include "cli_common.h"
#include "view_app.h"

namespace asekit::cli {

void register_view(CLI::App& root, RunFn& run) {
  auto o = std::make_shared<view::ViewerOptions>();
  auto size = std::make_shared<std::string>("1280x720");
  CLI::App* cmd = root.add_subcommand("view", "Interactive viewer (GLFW window, Dear ImGui panels)");
  cmd->add_option("FILE", o->path, "Model file (.ase, .x, glTF) or character file (.character.json), detected by content; a bad or missing file opens the viewer showing the error");
  cmd->add_option("--texture-dir", o->texture_dirs, "Extra folder to look for textures in (repeatable)");
  add_encoding_option(*cmd, o->encoding);
  add_up_option(*cmd, o->up);
  cmd->add_option("--frame", o->frame, "Start paused at this frame (fractional allowed)")->check(kFinite);
  cmd->add_option("--clip", o->clip, "Clip to play (a character's clip for a character file; default: the first)");
  cmd->add_option("--select", o->select, "Select (highlight) the node with this name at start");
  cmd->add_option("--crowd", o->crowd, "Show N instances on a grid with staggered clocks, drawn instanced (1..400)")
      ->check(CLI::Range(1, view::kMaxCrowd));
  auto* shot = cmd->add_option("--screenshot", o->screenshot, "Save the window's image to this PNG, then exit");
  auto* n = cmd->add_option("--exit-after-frames", o->exit_after_frames, "Render N frames, then exit (with --screenshot: save it first)")
                ->check(CLI::Range(1, 1000000));
  shot->needs(n);
  cmd->add_option("--size", *size, "Window size WxH in screen coordinates (default 1280x720)");
  cmd->add_option("--script", o->script,
                  "Keys to press, one per frame from the first, e.g. \"W,G,space,shift+right,wait\" (for tests)");
  cmd->add_option("--state-json", o->state_json, "On exit, write the viewer's state (overlays, clock, camera) as JSON");
  cmd->callback([o, size, &run] {
    run = [o, size]() -> int {
      int w = 0, h = 0;
      char x = 0;
      if (std::sscanf(size->c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 64 || h < 64 ||
          w > 16384 || h > 16384) {
        std::fprintf(stderr, "error: --size must be WxH (64..16384), e.g. 1280x720\n");
        return kExitUsage;
      }
      o->width = w;
      o->height = h;
      return view::run_viewer(*o);
    };
  });
}

}  // namespace asekit::cli
