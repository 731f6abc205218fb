// asekit info FILE [--json]: what a model holds (docs/cli.md).
#include <fmt/format.h>

#include <set>

#include "cli_common.h"

namespace asekit::cli {

namespace {

struct InfoArgs {
  InputOptions in;
  bool json = false;
};

std::set<std::int32_t> animated_nodes(const Scene& s) {
  std::set<std::int32_t> out;
  for (const Clip& c : s.animation.clips) {
    for (const NodeTracks& t : c.tracks) out.insert(t.node);
    for (const SettingsTrack& t : c.settings) out.insert(t.node);
  }
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const std::int32_t m = s.nodes[i].mesh;
    if (m != kNone && !s.meshes[static_cast<std::size_t>(m)].snapshots.empty()) {
      out.insert(static_cast<std::int32_t>(i));
    }
  }
  return out;
}

std::string material_name(const Scene& s, std::int32_t m) {
  return m == kNone ? std::string() : s.materials[static_cast<std::size_t>(m)].name;
}

nlohmann::json material_json(const Scene& s, std::int32_t index) {
  const Material& m = s.materials[static_cast<std::size_t>(index)];
  nlohmann::json maps = nlohmann::json::array();
  for (const TextureMap& t : m.maps) {
    // Scene strings are UTF-8 (docs/encodings.md); a resolved path is a file
    // name on disk, whose bytes may not be.
    maps.push_back({{"kind", to_string(t.kind)}, {"path", t.path},
                    {"resolved", t.resolved.empty() ? nlohmann::json(nullptr) : nlohmann::json(printable(t.resolved))},
                    {"matched", t.resolved.empty() ? nlohmann::json(nullptr) : nlohmann::json(to_string(t.matched))}});
    if (!t.embedded.empty()) maps.back()["embedded_bytes"] = t.embedded.size();
  }
  nlohmann::json subs = nlohmann::json::array();
  for (std::int32_t c : m.submaterials) subs.push_back(material_json(s, c));
  return {{"name", m.name},
          {"class", m.material_class},
          {"diffuse", vec_json(m.diffuse)},
          {"ambient", vec_json(m.ambient)},
          {"specular", vec_json(m.specular)},
          {"opacity", m.opacity},
          {"two_sided", m.two_sided},
          {"maps", maps},
          {"submaterials", subs}};
}

std::string node_name(const Scene& s, std::int32_t n) {
  return n < 0 || static_cast<std::size_t>(n) >= s.nodes.size() ? std::string() : printable(s.nodes[static_cast<std::size_t>(n)].name);
}

nlohmann::json or_null(const std::string& v) { return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(printable(v)); }

// A character's clips (each on its own timeline: start_s 0, end_s its duration)
// with their events, masks, transitions, attachments and hit volumes.
void character_json(const character::LoadedCharacter& c, nlohmann::json& j) {
  const character::Character& d = c.doc;
  const Scene& s = *c.model;
  j["character"] = {{"name", printable(d.name)}, {"model", printable(d.model)},
                    {"root_bone", node_name(s, c.clips->root_node())}};
  nlohmann::json clips = nlohmann::json::array();
  for (std::size_t i = 0; i < c.clips->clips().size(); ++i) {
    const anim::ClipView& v = c.clips->clips()[i];
    nlohmann::json events = nlohmann::json::array();
    for (std::size_t e = 0; e < v.event_times_s.size(); ++e) {
      const character::Event& ev = c.event(i, static_cast<std::uint32_t>(e));
      events.push_back({{"name", printable(ev.name)}, {"frame", ev.frame}, {"time_s", v.event_times_s[e]},
                        {"bone", or_null(ev.bone)},
                        {"data", ev.data_json.empty() ? nlohmann::json(nullptr) : nlohmann::json::parse(ev.data_json, nullptr, false)}});
    }
    const std::size_t tracks = c.clips->source_clip(i) ? c.clips->source_clip(i)->tracks.size() : 0;
    clips.push_back({{"name", printable(v.name)}, {"source", printable(d.clips[i].source)}, {"start_s", 0.0},
                     {"end_s", v.duration_s()}, {"source_start_s", v.start_s}, {"source_end_s", v.end_s},
                     {"loop", v.loop}, {"speed", v.speed},
                     {"root_motion", v.root_motion == anim::RootMotion::kInPlace ? "in_place" : "keep"},
                     {"animated_nodes", tracks}, {"events", events}});
  }
  j["clips"] = clips;
  nlohmann::json masks = nlohmann::json::array();
  for (std::size_t i = 0; i < c.masks.size(); ++i) {
    nlohmann::json nodes = nlohmann::json::array();
    for (std::int32_t n : c.masks[i]) nodes.push_back(node_name(s, n));
    masks.push_back({{"name", printable(d.masks[i].name)}, {"nodes", nodes}});
  }
  j["masks"] = masks;
  nlohmann::json transitions = nlohmann::json::array();
  for (const character::Transition& t : d.transitions)
    transitions.push_back({{"from", printable(t.from)}, {"to", printable(t.to)}, {"duration_s", t.duration_s}});
  j["transitions"] = transitions;
  nlohmann::json attachments = nlohmann::json::array();
  for (const character::LoadedAttachment& a : c.attachments)
    attachments.push_back({{"name", printable(a.name)}, {"bone", node_name(s, a.bone)}, {"model", printable(a.model->source_path)},
                           {"offset", matrix_json(a.offset)}});
  j["attachments"] = attachments;
  nlohmann::json volumes = nlohmann::json::array();
  for (const character::LoadedHitVolume& h : c.hit_volumes) {
    const character::HitVolume& v = d.hit_volumes[h.index];
    volumes.push_back({{"name", printable(v.name)}, {"bone", node_name(s, h.bone)}, {"shape", character::to_string(v.shape)}});
  }
  j["hit_volumes"] = volumes;
}

void print_character(const character::LoadedCharacter& c) {
  const Scene& s = *c.model;
  fmt::print("character \"{}\": model {}, root bone {}\n", printable(c.doc.name), printable(c.doc.model),
             node_name(s, c.clips->root_node()));
  fmt::print("character clips: {}\n", c.clips->clips().size());
  for (std::size_t i = 0; i < c.clips->clips().size(); ++i) {
    const anim::ClipView& v = c.clips->clips()[i];
    fmt::print("  \"{}\" 0.000s..{:.3f}s ({} {:.3f}s..{:.3f}s), {}, speed {}{}\n", printable(v.name), v.duration_s(),
               printable(c.doc.clips[i].source), v.start_s, v.end_s, v.loop ? "loop" : "once", v.speed,
               v.root_motion == anim::RootMotion::kInPlace ? ", in place" : "");
    for (std::size_t e = 0; e < v.event_times_s.size(); ++e)
      fmt::print("    event \"{}\" at {:.3f}s\n", printable(c.event(i, static_cast<std::uint32_t>(e)).name), v.event_times_s[e]);
  }
  for (std::size_t i = 0; i < c.masks.size(); ++i)
    fmt::print("mask \"{}\": {} nodes\n", printable(c.doc.masks[i].name), c.masks[i].size());
  for (const character::Transition& t : c.doc.transitions)
    fmt::print("transition \"{}\" -> \"{}\" over {}s\n", printable(t.from), printable(t.to), t.duration_s);
  for (const character::LoadedAttachment& a : c.attachments)
    fmt::print("attachment \"{}\" on {}: {}\n", printable(a.name), node_name(s, a.bone), printable(a.model->source_path));
  for (const character::LoadedHitVolume& h : c.hit_volumes)
    fmt::print("hit volume \"{}\" on {}: {}\n", printable(c.doc.hit_volumes[h.index].name), node_name(s, h.bone),
               character::to_string(c.doc.hit_volumes[h.index].shape));
}

nlohmann::json nodes_json(const Scene& s, const std::set<std::int32_t>& animated) {
  nlohmann::json nodes = nlohmann::json::array();
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    const Node& n = s.nodes[i];
    nodes.push_back({{"name", n.name},
                     {"parent", n.parent == kNone ? nlohmann::json(nullptr)
                                                  : nlohmann::json(s.nodes[static_cast<std::size_t>(n.parent)].name)},
                     {"kind", to_string(n.kind)},
                     {"source_vertices", n.source_vertices},
                     {"source_faces", n.source_faces},
                     {"mirrored", n.mirrored},
                     {"animated", animated.count(static_cast<std::int32_t>(i)) != 0}});
  }
  return nodes;
}

nlohmann::json meshes_json(const Scene& s) {
  nlohmann::json meshes = nlohmann::json::array();
  for (const Node& n : s.nodes) {
    if (n.mesh == kNone) continue;
    const Mesh& mesh = s.meshes[static_cast<std::size_t>(n.mesh)];
    nlohmann::json subs = nlohmann::json::array();
    for (const Submesh& sm : mesh.submeshes) {
      subs.push_back({{"material", material_name(s, sm.material)}, {"triangles", sm.index_count / 3}});
    }
    meshes.push_back({{"node", n.name},
                      {"material", material_name(s, n.material)},
                      {"vertices", mesh.positions.size()},
                      {"triangles", mesh.indices.size() / 3},
                      {"uv_channels", mesh.uvs.size()},
                      {"has_colors", !mesh.colors.empty()},
                      {"vertex_animation_snapshots", mesh.snapshots.size()},
                      {"submeshes", subs}});
  }
  return meshes;
}

// The --json form: one object with the file, its encoding and time, nodes,
// meshes, materials, clips, the character if there is one, and diagnostics.
void print_info_json(const InfoArgs& a, const LoadedInput& m) {
  const Scene& s = *m.scene;
  nlohmann::json j;
  j["file"] = printable(a.in.path);
  j["format"] = to_string(s.format);
  j["encoding"] = s.text.encoding;
  j["encoding_guessed"] = s.text.guessed;
  j["encoding_source"] = s.text.decided_by;
  j["time"] = {{"first_frame", s.time.first_frame}, {"last_frame", s.time.last_frame},
               {"frames_per_second", s.time.frames_per_second},
               {"ticks_per_frame", s.time.ticks_per_frame}};
  j["nodes"] = nodes_json(s, animated_nodes(s));
  j["meshes"] = meshes_json(s);
  nlohmann::json mats = nlohmann::json::array();
  for (std::size_t i = 0; i < s.top_level_materials; ++i) mats.push_back(material_json(s, static_cast<std::int32_t>(i)));
  j["materials"] = mats;
  nlohmann::json clips = nlohmann::json::array();
  for (const Clip& c : s.animation.clips) {
    clips.push_back({{"name", c.name}, {"start_s", c.start_s}, {"end_s", c.end_s},
                     {"animated_nodes", c.tracks.size()}});
  }
  j["clips"] = clips;
  if (m.character) character_json(*m.character, j);
  j["diagnostics"] = diagnostics_json(m.diags);
  print_json(j);
}

// The tree, parents before children, depth-first without recursion.
void print_node_tree(const Scene& s) {
  const auto animated = animated_nodes(s);
  std::vector<std::vector<std::int32_t>> children(s.nodes.size());
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    if (s.nodes[i].parent != kNone) children[static_cast<std::size_t>(s.nodes[i].parent)].push_back(static_cast<std::int32_t>(i));
  }
  std::vector<std::pair<std::int32_t, int>> stack;
  for (auto it = s.roots.rbegin(); it != s.roots.rend(); ++it) stack.emplace_back(*it, 1);
  while (!stack.empty()) {
    auto [i, depth] = stack.back();
    stack.pop_back();
    const Node& n = s.nodes[static_cast<std::size_t>(i)];
    std::string extra;
    if (n.mesh != kNone) {
      const Mesh& mesh = s.meshes[static_cast<std::size_t>(n.mesh)];
      extra = fmt::format(" {} verts / {} faces in file, {} render verts / {} tris", n.source_vertices,
                          n.source_faces, mesh.positions.size(), mesh.indices.size() / 3);
    }
    if (n.mirrored) extra += " mirrored";
    if (animated.count(i)) extra += " animated";
    fmt::print("{:{}}{} [{}]{}\n", "", depth * 2, printable(n.name), to_string(n.kind), extra);
    const auto& ch = children[static_cast<std::size_t>(i)];
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.emplace_back(*it, depth + 1);
  }
}

// Top-level materials in file order, each followed by its sub-materials.
void print_material_tree(const Scene& s) {
  std::vector<std::pair<std::int32_t, int>> mstack;
  for (std::size_t i = s.top_level_materials; i-- > 0;) mstack.emplace_back(static_cast<std::int32_t>(i), 1);
  while (!mstack.empty()) {
    auto [mi, depth] = mstack.back();
    mstack.pop_back();
    const Material& mat = s.materials[static_cast<std::size_t>(mi)];
    fmt::print("{:{}}{} ({})\n", "", depth * 2, printable(mat.name), printable(mat.material_class));
    for (const TextureMap& t : mat.maps) {
      fmt::print("{:{}}{} map {} -> {}\n", "", depth * 2 + 2, to_string(t.kind), printable(t.path),
                 !t.embedded.empty() ? fmt::format("(embedded, {} bytes{}{})", t.embedded.size(), t.mime.empty() ? "" : ", ",
                                                   printable(t.mime))
                 : t.resolved.empty() ? std::string("(not found)")
                                      : printable(t.resolved) + " (" + to_string(t.matched) + ")");
    }
    for (auto it = mat.submaterials.rbegin(); it != mat.submaterials.rend(); ++it) mstack.emplace_back(*it, depth + 1);
  }
}

// The text form: a header with encoding and time, then the node tree,
// materials, clips, the character if there is one, and diagnostic counts.
void print_info_text(const InfoArgs& a, const LoadedInput& m) {
  const Scene& s = *m.scene;
  fmt::print("{} ({})\n", printable(a.in.path), to_string(s.format));
  fmt::print("encoding: {} ({}{}{})\n", s.text.encoding, s.text.guessed ? "guessed: " : "", s.text.decided_by,
             s.text.detector.empty() ? "" : ", detector said " + printable(s.text.detector));
  fmt::print("time: frames {}..{} at {} fps, {} ticks per frame\n", s.time.first_frame,
             s.time.last_frame, s.time.frames_per_second, s.time.ticks_per_frame);
  fmt::print("nodes: {}\n", s.nodes.size());
  print_node_tree(s);
  fmt::print("materials: {}\n", s.top_level_materials);
  print_material_tree(s);
  fmt::print("clips: {}\n", s.animation.clips.size());
  for (const Clip& c : s.animation.clips) {
    fmt::print("  \"{}\" {:.3f}s..{:.3f}s, {} animated nodes\n", printable(c.name), c.start_s, c.end_s,
               c.tracks.size());
  }
  if (m.character) print_character(*m.character);
  fmt::print("diagnostics: {} errors, {} warnings\n", m.diags.error_count(), m.diags.warning_count());
}

int run_info(const InfoArgs& a) {
  LoadedInput m = load_input(a.in);
  if (!m.ok) return exit_code(m, a.in);
  if (a.json) {
    print_info_json(a, m);
  } else {
    print_info_text(a, m);
  }
  return exit_code(m, a.in);
}

}  // namespace

void register_info(CLI::App& root, RunFn& run) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = root.add_subcommand("info", "Summarise a model: node tree, meshes, materials, clips, time");
  add_input_options(*cmd, args->in, false);
  cmd->add_flag("--json", args->json, "One JSON object (docs/cli.md)");
  cmd->callback([args, &run] { run = [args] { return run_info(*args); }; });
}

}  // namespace asekit::cli
