// Loads a model through the installed library and prints its node count.
#include <cstdio>

#include "asekit/import/import_ase.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  asekit::Scene scene;
  asekit::Diagnostics diags(argv[1]);
  asekit::ImportOptions opt;
  opt.model_path = argv[1];
  if (!asekit::load_ase_file(argv[1], opt, scene, diags)) return 1;
  std::printf("%zu nodes, %zu meshes\n", scene.nodes.size(), scene.meshes.size());
  return scene.nodes.empty() ? 1 : 0;
}
