// asekit: the command-line tool. Thin: parse arguments, call the library,
// print diagnostics, set the exit code (docs/cli.md).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli_common.h"

int main(int argc, char** argv) {
  CLI::App app{"asekit: load, inspect, animate, render and convert 3D models: 3ds Max ASCII Scene Export (ASE, .ase),\n"
              "DirectX .X (text and binary), glTF 2.0 (.gltf / .glb) and asekit character files (.character.json)"};
  // One prefix for every command-line error (docs/cli.md "Messages").
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("asekit: error: ") + e.what() + "\n(run with --help for the options)\n";
  });
  app.set_version_flag("--version", std::string("asekit ") + ASEKIT_VERSION);
  app.require_subcommand(0, 1);
  asekit::cli::RunFn run;
  asekit::cli::register_info(app, run);
  asekit::cli::register_mesh(app, run);
  asekit::cli::register_sample(app, run);
  asekit::cli::register_convert(app, run);
  asekit::cli::register_character(app, run);
  asekit::cli::register_events(app, run);
#ifdef ASEKIT_HAVE_RENDER
  asekit::cli::register_render(app, run);
#endif
#ifdef ASEKIT_HAVE_VIEWER
  asekit::cli::register_view(app, run);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : asekit::cli::kExitUsage;
  }
  if (!run) {
    std::fputs(app.help().c_str(), stdout);
    return asekit::cli::kExitUsage;
  }
  return run();
}
