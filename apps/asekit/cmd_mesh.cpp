// asekit mesh FILE [--node NAME] [--frame F | --time S] [--axes A] [--json]:
// render-ready buffers per mesh (docs/cli.md).
#include <fmt/format.h>

#include "cli_common.h"

namespace asekit::cli {

namespace {

struct MeshArgs {
  InputOptions in;
  std::string node;
  bool json = false;
};

nlohmann::json mesh_json(const Scene& s, const Node& n, const Mesh& mesh) {
  nlohmann::json pos = nlohmann::json::array(), nor = nlohmann::json::array(),
                 uvs = nlohmann::json::array(), idx = nlohmann::json::array();
  for (const Vec3& p : mesh.positions) pos.push_back(vec_json(p));
  for (const Vec3& p : mesh.normals) nor.push_back(vec_json(p));
  if (!mesh.uvs.empty()) {
    for (const Vec2& t : mesh.uvs[0]) uvs.push_back({t.x, t.y});
  }
  for (std::uint32_t i : mesh.indices) idx.push_back(i);
  nlohmann::json subs = nlohmann::json::array();
  for (const Submesh& sm : mesh.submeshes) {
    subs.push_back({{"material", sm.material == kNone ? std::string() : printable(s.materials[static_cast<std::size_t>(sm.material)].name)},
                    {"first_index", sm.first_index}, {"index_count", sm.index_count}});
  }
  nlohmann::json j = {{"node", printable(n.name)},
                      {"material", n.material == kNone ? std::string() : printable(s.materials[static_cast<std::size_t>(n.material)].name)},
                      {"positions", pos}, {"normals", nor}, {"uvs", uvs}, {"indices", idx},
                      {"submeshes", subs}};
  if (mesh.uvs.size() > 1) {
    nlohmann::json extra = nlohmann::json::array();
    for (std::size_t c = 1; c < mesh.uvs.size(); ++c) {
      nlohmann::json ch = nlohmann::json::array();
      for (const Vec2& t : mesh.uvs[c]) ch.push_back({t.x, t.y});
      extra.push_back(ch);
    }
    j["uv_channels"] = extra;
  }
  if (!mesh.colors.empty()) {
    nlohmann::json col = nlohmann::json::array();
    for (const Vec4& c : mesh.colors) col.push_back({c.r, c.g, c.b, c.a});
    j["colors"] = col;
  }
  return j;
}

int run_mesh(const MeshArgs& a) {
  Loaded m = load_model(a.in);
  if (!m.ok) return exit_code(m, a.in);
  const Scene& s = m.scene;
  if (!a.node.empty() && s.find_node(a.node) == kNone) {
    std::fprintf(stderr, "%s: error: no node named \"%s\"\n", printable(a.in.path).c_str(),
                 printable(a.node).c_str());
    return kExitUsage;
  }
  nlohmann::json meshes = nlohmann::json::array();
  for (const Node& n : s.nodes) {
    if (n.mesh == kNone || (!a.node.empty() && n.name != a.node)) continue;
    const Mesh& mesh = s.meshes[static_cast<std::size_t>(n.mesh)];
    if (a.json) {
      meshes.push_back(mesh_json(s, n, mesh));
    } else {
      fmt::print("{}: {} vertices, {} triangles, {} submeshes, {} uv channels{}\n", printable(n.name),
                 mesh.positions.size(), mesh.indices.size() / 3, mesh.submeshes.size(), mesh.uvs.size(),
                 mesh.colors.empty() ? "" : ", vertex colours");
      const Bounds& b = mesh.bounds;
      if (!b.empty()) {
        fmt::print("  local bounds ({:.4f}, {:.4f}, {:.4f}) .. ({:.4f}, {:.4f}, {:.4f})\n", b.min.x,
                   b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
      }
    }
  }
  if (a.json) print_json({{"axes", to_string(s.axes)}, {"meshes", meshes}});
  return exit_code(m, a.in);
}

}  // namespace

void register_mesh(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<MeshArgs>();
  CLI::App* cmd = root.add_subcommand("mesh", "Render-ready vertex and index buffers per mesh, in the node's local space");
  add_input_options(*cmd, args->in, true);
  cmd->add_option("--node", args->node, "Only the mesh of this node");
  cmd->add_flag("--json", args->json, "JSON buffers (docs/cli.md)");
  cmd->callback([args, &run] { run = [args] { return run_mesh(*args); }; });
}

}  // namespace asekit::cli
