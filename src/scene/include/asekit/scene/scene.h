// asekit/scene/scene.h — the render-ready, format-neutral scene.
//
// A Scene is what every consumer (animation, renderer, exporters, the CLI) reads.
// It is built by an importer (asekit/import/import_ase.h, import_x.h,
// import_gltf.h) and is immutable after that; many model instances may share
// one Scene (asekit/anim/model.h: one immutable model, cheap instances).
//
// Axes — the one rule, the same for every format (ASE, X, glTF; also
// docs/architecture.md "Axes"):
//   - Every geometric value of the Scene is in `Scene::axes`, the convention
//     chosen at import (ImportOptions::axes, asekit/core/axes.h): Node::world and
//     Node::local, Mesh positions, normals, UVs, winding and snapshots, Helper
//     bounds, Shape points, Skin::offsets.
//   - The one exception is Scene::animation (asekit/scene/animation.h): its
//     tracks and NodeTracks::rest_* are in the Max convention (right-handed,
//     Z up, row vectors) whatever the file's format and Scene::axes. The X
//     importer converts its keys from Direct3D and the glTF importer from GL;
//     the pose job (asekit/anim/pose.h) converts each evaluated local matrix to
//     Scene::axes once, so posed matrices are in Scene::axes like the rest.
//
// Other conventions:
//   - Matrices use the row-vector meaning of asekit/core/math.h (m[3] =
//     translation; world = parent_world * local in glm).
//   - Node::world is the bind / first-frame world matrix (ASE: NODE_TM);
//     Node::local = world · inverse(parent world) (row-vector terms).
//   - Mesh data is in the node's LOCAL (object) space: world vertex ·
//     inverse(NODE_TM). Triangles wind counter-clockwise seen from the front in
//     right-handed axes (max, gl) and clockwise in d3d, i.e. as each API expects.
//     Mirrored nodes keep the file's corner order: the exporter already reversed
//     it, so triangles face outward in WORLD space (verified on the corpus).
//   - UVs: kMax keeps the file's (u, v); d3d and gl store (u, 1 − v).
// Indices are 32-bit; -1 (kNone) means "none".
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/axes.h"
#include "asekit/core/math.h"
#include "asekit/scene/animation.h"

namespace asekit {

inline constexpr std::int32_t kNone = -1;

enum class NodeKind : std::uint8_t { kMesh, kHelper, kShape, kCamera, kLight, kTarget, kFrame, kBone };
const char* to_string(NodeKind k);  // "mesh", "helper", "shape", "camera", "light", "target", "frame", "bone"

enum class SourceFormat : std::uint8_t { kAse, kX, kGltf };
const char* to_string(SourceFormat f);  // "ase", "x", "gltf"
// The convention a format stores its coordinates in: Max (right-handed, Z up) for
// ASE, Direct3D (left-handed, Y up) for X, GL (right-handed, Y up) for glTF.
Axes native_axes(SourceFormat f);

// Scene time (ASE *SCENE). Ticks per second = frames_per_second * ticks_per_frame.
struct TimeInfo {
  int first_frame = 0;
  int last_frame = 0;
  double frames_per_second = 30.0;
  int ticks_per_frame = 160;
  double ticks_per_second() const { return frames_per_second * ticks_per_frame; }
  double frame_to_seconds(double frame) const { return frame / frames_per_second; }
  double tick_to_seconds(double tick) const { return tick / ticks_per_second(); }
};

// Which spelling of a texture path found the file (asekit/import/resolve.h).
enum class TextureMatch : std::uint8_t { kNotFound, kDecodedName, kRawBytes };
const char* to_string(TextureMatch m);  // "none", "decoded-name", "raw-bytes"

// What a texture map of a material feeds, whichever format it came from.
enum class MapKind : std::uint8_t {
  kDiffuse, kAmbient, kSpecular, kShine, kShineStrength, kSelfIllum, kOpacity,
  kFilterColor, kBump, kReflect, kRefract, kGeneric
};
// "diffuse", "ambient", "specular", "shine", "shinestrength", "selfillum",
// "opacity", "filtercolor", "bump", "reflect", "refract", "generic" (the
// spelling of `asekit info` and of messages).
const char* to_string(MapKind k);
// The importers' spellings: every to_string() name, plus "self_illum" (glTF
// extras) for kSelfIllum. Anything else: nullopt.
std::optional<MapKind> parse_map_kind(std::string_view name);

// A texture reference of a material.
struct TextureMap {
  MapKind kind = MapKind::kDiffuse;
  std::string path;              // as written in the file, converted to UTF-8
  // A readable file found by the resolver, else empty. A file-system path: its
  // bytes are those of the folder entry (not always UTF-8, see `matched`).
  std::string resolved;
  TextureMatch matched = TextureMatch::kNotFound;
  // The image's bytes when the model file itself holds them (glTF data URI or
  // bufferView, `path` then names it, e.g. "embedded:3"); empty otherwise.
  // Consumers read `embedded` first, then `resolved`.
  std::string embedded;
  std::string mime;              // of `embedded` when the file says ("image/png"), else empty
  float amount = 1.f;
  Vec2 offset{0.f}, tiling{1.f};
  float angle = 0.f;             // radians
};

// A material; multi/sub-object materials list their children in `submaterials`
// (indices into Scene::materials). Meshes always reference leaf materials.
struct Material {
  std::string name;
  std::string material_class;
  Vec3 ambient{0.f}, diffuse{0.5f}, specular{0.f};
  float shine = 0.f, shine_strength = 0.f;
  float opacity = 1.f;           // 1 − MATERIAL_TRANSPARENCY
  float self_illum = 0.f;
  Vec3 emissive{0.f};            // self-illumination colour (X: emissiveColor; ASE: 0)
  bool two_sided = false;
  std::vector<TextureMap> maps;
  std::vector<std::int32_t> submaterials;  // children in sub-material slot order
  std::vector<int> submaterial_slots;      // the SUBMATERIAL n written for each child
  std::int32_t parent = kNone;             // for sub-materials: the multi material
};

// Triangles of one material inside a mesh: indices[first_index, first_index + index_count).
struct Submesh {
  std::int32_t material = kNone;  // Scene::materials index (a leaf) or kNone
  std::uint32_t first_index = 0;
  std::uint32_t index_count = 0;
};

// Render-ready geometry: one vertex per distinct (position, normal, uv per
// channel, colour) corner.
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<std::vector<Vec2>> uvs;  // one array per UV channel (channel 1 first)
  std::vector<Vec4> colors;            // empty when the file has no vertex colours
  std::vector<std::uint32_t> indices;  // triangles, grouped by submesh
  std::vector<Submesh> submeshes;
  std::vector<std::uint32_t> source_vertex;  // render vertex → file vertex index
  std::uint32_t source_vertices = 0;   // entries read from the file (vertex list)
  std::uint32_t source_faces = 0;      // face entries read from the file
  Bounds bounds;                       // of positions (local space)
  // Vertex animation (ASE MESH_ANIMATION): per snapshot, positions and normals
  // for every render vertex (same count as `positions`) when topology matches.
  struct Snapshot {
    double time_s = 0.0;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
  };
  std::vector<Snapshot> snapshots;
  std::int32_t skin = kNone;           // Scene::skins index when the mesh is skinned (X SkinWeights)
};

// Skinning data of one mesh (X SkinWeights). Positions / normals of the skinned
// Mesh are the REST mesh in bind space ("mesh space"), kept unchanged; a skinned
// vertex is  Σ_k w_k · (v · offsets[j_k] · BoneWorld(joints[j_k]))  (row-vector),
// i.e. glm  Σ w_k · world[joints[j]] * offsets[j] * v  (asekit/anim/skinning.h).
// The mesh node's own world matrix is NOT applied on top (as D3DX draws it).
// Influences: per render vertex at most 4, the 4 largest of the file's weights
// (after merging repeats of one bone and dropping weights ≤ 0 or non-finite),
// renormalised to sum 1; unused slots have weight 0 and joint 0. A vertex with no
// influence at all is bound with weight 1 to an extra joint whose node is kNone
// and whose offset is identity (it stays at its rest position).
struct Skin {
  std::int32_t mesh = kNone;                 // Scene::meshes index
  std::vector<std::int32_t> joints;          // Scene::nodes index per joint (kNone: the rest joint above)
  std::vector<Mat4> offsets;                 // per joint: inverse bind matrix (Scene::axes, row-vector meaning)
  std::vector<std::array<std::uint16_t, 4>> joint_indices;  // per render vertex: indices into `joints`
  std::vector<Vec4> joint_weights;           // per render vertex: weights, sum 1
  std::uint32_t max_influences = 0;          // most non-zero weights any vertex kept (≤ 4)
  std::uint32_t source_max_influences = 0;   // most influences any file vertex had before the reduction
};

struct Camera {
  bool has_target = false;       // target camera: aims at its ".Target" node
  std::int32_t target_node = kNone;
  float fov_y = 0.7854f;         // radians (ASE CAMERA_FOV is horizontal; see importer docs)
  float fov_x = 0.7854f;
  float near_clip = 0.1f, far_clip = 1000.f;
  float target_distance = 0.f;
};

enum class LightType : std::uint8_t { kOmni, kSpot, kDirectional };
struct Light {
  LightType type = LightType::kOmni;
  bool has_target = false;
  std::int32_t target_node = kNone;
  Vec3 color{1.f};
  float intensity = 1.f;
  float hotspot = 0.7505f;       // radians, full cone angle
  float falloff = 0.7854f;       // radians, full cone angle
  bool enabled = true;
  bool shadows = false;
};

struct Helper {
  std::string helper_class;
  Bounds bounds;                 // local space
};

struct Shape {
  struct Line {
    std::vector<Vec3> points;    // local space
    bool closed = false;
  };
  std::vector<Line> lines;
};

// What a node was added for beyond the model (glTF import of a character
// export, docs/gltf.md "Characters"): not part of the model's skeleton.
enum class NodeRole : std::uint8_t { kModel, kAttachment, kHitVolume };

struct Node {
  std::string name;
  std::int32_t parent = kNone;
  NodeKind kind = NodeKind::kHelper;
  Mat4 world{1.f};               // bind / first-frame world matrix
  Mat4 local{1.f};               // world · inverse(parent world)
  std::int32_t mesh = kNone;     // Scene::meshes
  std::int32_t camera = kNone;   // Scene::cameras
  std::int32_t light = kNone;    // Scene::lights
  std::int32_t helper = kNone;   // Scene::helpers
  std::int32_t shape = kNone;    // Scene::shapes
  std::int32_t material = kNone; // the node's material (ASE MATERIAL_REF), maybe a multi
  std::int32_t target_of = kNone;  // kTarget nodes: the camera / light node they belong to
  bool mirrored = false;         // det(world) < 0
  std::optional<Vec3> wireframe_color;
  std::uint32_t source_vertices = 0;  // file entries (0 for nodes without a mesh)
  std::uint32_t source_faces = 0;
  NodeRole role = NodeRole::kModel;
  // kAttachment / kHitVolume: the node's extras.asekit_attachment /
  // extras.asekit_hit_volume object as compact JSON text (a hit volume's
  // shape, centre, radius ... in its bone's space); empty otherwise.
  std::string role_json;
};

// How the file's strings became the Scene's UTF-8 (docs/encodings.md).
struct TextInfo {
  std::string encoding = "UTF-8";  // the file's: "CP949", "UTF-16BE", "ASCII", ...
  std::string decided_by = "format";  // "bom", "option", "ascii", "utf-8", "detected"; glTF: "format"
  bool guessed = false;            // inferred (decided_by "utf-8" or "detected")
  std::string detector;            // libuchardet's answer when detected ("UHC", "" for none)
  std::size_t undecodable = 0;     // strings with bytes that did not convert (now U+FFFD)
};

// Every string of a Scene (names, classes, TextureMap::path, clip names) is
// valid UTF-8; file-system paths (source_path, TextureMap::resolved) are not
// promised to be.
struct Scene {
  SourceFormat format = SourceFormat::kAse;
  TextInfo text;
  std::string source_path;
  // Other files the import read besides source_path and the textures (which
  // TextureMap::resolved names): glTF's external buffers. Writers must not
  // overwrite any of them.
  std::vector<std::string> source_files;
  // glTF import: the scene's `extras` other than asekit's own "asekit" key,
  // as compact JSON object text (a character export's masks and transitions,
  // "asekit_character"); empty when there are none or for other formats.
  std::string extras_json;
  Axes axes = Axes::kMax;
  TimeInfo time;
  std::vector<Node> nodes;       // file order (docs/cli.md `nodes`)
  std::vector<std::int32_t> order;  // parent-before-child evaluation order
  std::vector<std::int32_t> roots;
  std::vector<Mesh> meshes;
  std::vector<Material> materials;  // top-level materials first (file order), then sub-materials
  std::size_t top_level_materials = 0;
  std::vector<Camera> cameras;
  std::vector<Light> lights;
  std::vector<Helper> helpers;
  std::vector<Shape> shapes;
  Animation animation;           // clips and tracks, see asekit/scene/animation.h
  std::vector<Skin> skins;       // X skinned meshes (Mesh::skin points here)

  std::int32_t find_node(std::string_view name) const;  // kNone when absent
  Bounds world_bounds() const;   // bind pose, all meshes
};

}  // namespace asekit
