// asekit character init MODEL [-o FILE] | asekit character check FILE
// (docs/cli.md, docs/character.md).
#include <cstdio>
#include <filesystem>

#include "asekit/character/character.h"
#include "asekit/character/edit.h"
#include "cli_common.h"

namespace asekit::cli {

namespace {

namespace fs = std::filesystem;

struct InitArgs {
  InputOptions in;
  std::string output;  // empty: stdout
};

struct CheckArgs {
  InputOptions in;
};

// The model's path as the character file names it: relative to the file's folder.
std::string model_reference(const std::string& model, const std::string& output) {
  std::error_code ec;
  const fs::path m = fs::weakly_canonical(fs::absolute(model, ec), ec);
  const fs::path dir = output.empty() ? fs::current_path(ec) : fs::weakly_canonical(fs::absolute(output, ec), ec).parent_path();
  const fs::path rel = fs::relative(m, dir, ec);
  return (ec || rel.empty() ? m : rel).generic_string();
}

int run_init(const InitArgs& a) {
  Loaded m = load_model(a.in);
  if (!m.ok) return exit_code(m, a.in);
  const character::Character c = character::init_character(m.scene, model_reference(a.in.path, a.output));
  if (a.output.empty()) {
    const std::string text = character::to_json(c);
    std::fwrite(text.data(), 1, text.size(), stdout);
    return exit_code(m, a.in);
  }
  std::string err;
  if (!character::save_character(a.output, c, &err)) {
    file_error(a.output, "cli.write", "cannot write: " + err);
    return kExitLoadFailed;
  }
  std::printf("%s\n", a.output.c_str());
  return exit_code(m, a.in);
}

int run_check(const CheckArgs& a) {
  LoadedInput m = load_input(a.in);
  if (m.ok && !m.character) {
    file_error(a.in.path, "cli.not-character", "not a character file (a JSON object with the key \"asekit_character\")");
    return kExitLoadFailed;
  }
  // The character's own errors fail the check; the model files' own errors
  // (printed above) only with --strict: the character can do nothing about them.
  std::size_t own = 0;
  for (const Diagnostic& d : m.diags.entries()) own += d.severity == Severity::kError && d.code.rfind("character.", 0) == 0;
  std::printf("%s: %zu errors, %zu warnings (%zu errors in the character file)\n", printable(a.in.path).c_str(),
              m.diags.error_count(), m.diags.warning_count(), own);
  return m.ok && own == 0 ? exit_code(m, a.in) : kExitLoadFailed;
}

}  // namespace

void register_character(CLI::App& root, RunFn& run) {
  CLI::App* cmd = root.add_subcommand("character", "Create or check a character file (docs/character.md)");
  cmd->require_subcommand(1);

  auto init = std::make_shared<InitArgs>();
  CLI::App* i = cmd->add_subcommand("init", "A character with one clip per clip of MODEL");
  i->add_option("MODEL", init->in.path, "Model file (.ase, .x, glTF)")->required();
  i->add_option("-o,--output", init->output, "Character file to write (atomically); default: stdout");
  add_encoding_option(*i, init->in.encoding);
  i->callback([init, &run] { run = [init] { return run_init(*init); }; });

  auto check = std::make_shared<CheckArgs>();
  CLI::App* c = cmd->add_subcommand("check", "Diagnostics of a character file; exit 1 on any error");
  add_input_options(*c, check->in, false);
  c->callback([check, &run] { run = [check] { return run_check(*check); }; });
}

}  // namespace asekit::cli
