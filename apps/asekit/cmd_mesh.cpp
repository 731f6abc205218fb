// asekit mesh FILE [--node NAME] [--frame F | --time S] [--axes A] [--json]:
// render-ready buffers per mesh (docs/cli.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

#include "asekit/anim/pose.h"
#include "asekit/anim/skinning.h"
#include "asekit/anim/vertex_anim.h"
#include "cli_common.h"
#include "cli_pose.h"

namespace asekit::cli {

namespace {

struct MeshArgs {
  InputOptions in;
  std::string node;
  TimeArgs time;
  PoseArgs pose;
  bool json = false;
};

// The mesh as it stands at a time: vertex animation blended, then moved into
// world space by the node's animated world matrix (normals by its inverse
// transpose), so what is printed is what a renderer would draw.
// Skinned meshes (X SkinWeights) are moved by their bones alone: the mesh node's
// own matrix is not applied on top, as D3DX draws them (scene.h, Skin).
Mesh posed_mesh(const Scene& s, const Mesh& rest, const Mat4& world, std::span<const Mat4> worlds, double time_s) {
  Mesh m = rest;
  if (rest.skin != kNone) {
    anim::skin_mesh(s, s.skins[static_cast<std::size_t>(rest.skin)], worlds, m.positions, m.normals);
    m.bounds = Bounds{};
    for (const Vec3& p : m.positions) {
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) m.bounds.add(p);
    }
    return m;
  }
  anim::blend_snapshots(rest, time_s, m.positions, m.normals);
  const glm::mat3 nmat = glm::transpose(glm::inverse(glm::mat3(world)));
  m.bounds = Bounds{};
  for (Vec3& p : m.positions) {
    p = transform_point(world, p);
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) m.bounds.add(p);
  }
  for (Vec3& n : m.normals) {
    const Vec3 w = nmat * n;
    const float len = glm::length(w);
    n = len > 0.f ? w / len : w;
  }
  return m;
}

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
    subs.push_back({{"material", sm.material == kNone ? std::string() : s.materials[static_cast<std::size_t>(sm.material)].name},
                    {"first_index", sm.first_index}, {"index_count", sm.index_count}});
  }
  nlohmann::json j = {{"node", n.name},
                      {"material", n.material == kNone ? std::string() : s.materials[static_cast<std::size_t>(n.material)].name},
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
  LoadedInput m = load_input(a.in);
  if (!m.ok) return exit_code(m, a.in);
  const Scene& s = *m.scene;
  if (!a.node.empty() && s.find_node(a.node) == kNone) {
    std::vector<std::string> names;
    for (const Node& n : s.nodes) names.push_back(n.name);
    usage_error("--node: " + unknown_name_message("node", a.node, names, true));
    return kExitUsage;
  }
  // With a time, evaluate the pose once for all meshes (a character: its clip's pose).
  std::vector<Mat4> locals, worlds;
  double time_s = 0.0;
  if (a.time.given() || a.pose.given()) {
    locals.resize(s.nodes.size());
    worlds.resize(s.nodes.size());
    CommandPose pose;
    const PoseResult r = evaluate_command_pose(m, a.time, a.pose, locals, worlds, pose);
    if (r == PoseResult::kBadUsage) return kExitUsage;
    time_s = pose.source_time_s;
    if (r == PoseResult::kFailed) {
      file_error(a.in.path, "cli.pose", fmt::format("cannot evaluate the pose at {} s", pose.clip_time_s));
      return kExitLoadFailed;
    }
  }
  nlohmann::json meshes = nlohmann::json::array();
  for (std::size_t ni = 0; ni < s.nodes.size(); ++ni) {
    const Node& n = s.nodes[ni];
    if (n.mesh == kNone || (!a.node.empty() && n.name != a.node)) continue;
    Mesh posed;
    if (!worlds.empty()) posed = posed_mesh(s, s.meshes[static_cast<std::size_t>(n.mesh)], worlds[ni], worlds, time_s);
    const Mesh& mesh = worlds.empty() ? s.meshes[static_cast<std::size_t>(n.mesh)] : posed;
    if (a.json) {
      meshes.push_back(mesh_json(s, n, mesh));
    } else {
      fmt::print("{}: {} vertices, {} triangles, {} submeshes, {} uv channels{}\n", printable(n.name),
                 mesh.positions.size(), mesh.indices.size() / 3, mesh.submeshes.size(), mesh.uvs.size(),
                 mesh.colors.empty() ? "" : ", vertex colours");
      const Bounds& b = mesh.bounds;
      if (!b.empty()) {
        fmt::print("  {} bounds ({:.4f}, {:.4f}, {:.4f}) .. ({:.4f}, {:.4f}, {:.4f})\n", worlds.empty() ? "local" : "world", b.min.x,
                   b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
      }
    }
  }
  if (a.json) {
    nlohmann::json j = {{"axes", to_string(s.axes)}, {"space", worlds.empty() ? "local" : "world"}, {"meshes", meshes}};
    if (!worlds.empty()) j["time_s"] = time_s;
    print_json(j);
  }
  return exit_code(m, a.in);
}

}  // namespace

void register_mesh(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<MeshArgs>();
  CLI::App* cmd = root.add_subcommand("mesh", "Render-ready vertex and index buffers per mesh: in the node's local space, or posed in world space with --frame / --time");
  add_input_options(*cmd, args->in, true);
  cmd->add_option("--node", args->node, "Only the mesh of this node");
  add_time_options(*cmd, args->time, false);
  add_pose_options(*cmd, args->pose);
  cmd->add_flag("--json", args->json, "JSON buffers (docs/cli.md)");
  cmd->callback([args, &run] { run = [args] { return run_mesh(*args); }; });
}

}  // namespace asekit::cli
