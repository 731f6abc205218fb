// asekit/ase/document.h — a faithful in-memory copy of what an ASE file says.
//
// The document records keywords as written, in file order, in 3ds Max's own
// convention (right-handed, Z up, row vectors, world-space vertices, object-space
// normals, ticks for time). It performs NO coordinate conversion, NO index
// validation against other lists, NO render-data building: that is import's job
// (asekit/import/import_ase.h). `has_*` flags say whether a keyword was present.
//
// Lists keep the index written on each entry (`index`) and its source position,
// so that import can match faces to texture faces and normals by index and
// report problems at the right line. Strings keep their raw bytes (the file may
// be CP1252 or CP949; UTF-16 files are UTF-8 here, see `text_encoding`); import
// converts them to UTF-8 (asekit/text/encoding.h, docs/encodings.md).
//
// Ownership: the document owns all its data (no views into the file buffer).
// Thread safety: immutable after parse; safe to read from many threads.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/core/math.h"
#include "asekit/core/text.h"

namespace asekit::ase {

// *SCENE { ... }
struct SceneInfo {
  std::string filename;          // SCENE_FILENAME
  int first_frame = 0;           // SCENE_FIRSTFRAME
  int last_frame = 100;          // SCENE_LASTFRAME
  int frame_speed = 30;          // SCENE_FRAMESPEED (frames per second)
  int ticks_per_frame = 160;     // SCENE_TICKSPERFRAME
  Vec3 background{0.f};          // SCENE_BACKGROUND_STATIC
  Vec3 ambient{0.f};             // SCENE_AMBIENT_STATIC
  bool has_first_frame = false, has_last_frame = false, has_frame_speed = false,
       has_ticks_per_frame = false;
  SourceLoc loc;
};

// The kinds of MAP_* blocks inside a material.
enum class MapKind : std::uint8_t {
  kDiffuse, kAmbient, kSpecular, kShine, kShineStrength, kSelfIllum, kOpacity,
  kFilterColor, kBump, kReflect, kRefract, kGeneric
};
const char* to_string(MapKind k);  // "diffuse", "ambient", ... "generic"

// *MAP_DIFFUSE { *MAP_NAME "..." *MAP_CLASS "Bitmap" *BITMAP "path" *UVW_... }
// Nested maps (e.g. a Mask's sub-maps, written as further MAP_* blocks inside)
// are kept in `children`.
struct Map {
  MapKind kind = MapKind::kDiffuse;
  std::string name;              // MAP_NAME
  std::string map_class;         // MAP_CLASS ("Bitmap", "Mix", ...)
  int subno = 0;                 // MAP_SUBNO
  float amount = 1.f;            // MAP_AMOUNT
  std::string bitmap;            // BITMAP, raw bytes as written
  bool has_bitmap = false;
  std::string map_type;          // MAP_TYPE (Screen, Spherical, ...)
  float u_offset = 0.f, v_offset = 0.f;   // UVW_U_OFFSET, UVW_V_OFFSET
  float u_tiling = 1.f, v_tiling = 1.f;   // UVW_U_TILING, UVW_V_TILING
  float angle = 0.f;             // UVW_ANGLE (radians)
  float blur = 1.f, blur_offset = 0.f;    // UVW_BLUR, UVW_BLUR_OFFSET
  float noise_amount = 1.f, noise_size = 1.f, noise_phase = 0.f;  // UVW_NOUSE_AMT / UVW_NOISE_AMT, _SIZE, _PHASE
  int noise_level = 1;           // UVW_NOISE_LEVEL
  std::string bitmap_filter;     // BITMAP_FILTER (Pyramidal, SAT, None)
  std::vector<Map> children;
  SourceLoc loc;
};

// *MATERIAL n { ... }  and  *SUBMATERIAL n { ... } (same grammar, recursive).
struct Material {
  int index = 0;                 // the n written after MATERIAL / SUBMATERIAL
  std::string name;              // MATERIAL_NAME
  std::string material_class;    // MATERIAL_CLASS ("Standard", "Multi/Sub-Object", ...)
  Vec3 ambient{0.f}, diffuse{0.5f}, specular{0.f};  // MATERIAL_AMBIENT/_DIFFUSE/_SPECULAR
  float shine = 0.f;             // MATERIAL_SHINE (0..1)
  float shine_strength = 0.f;    // MATERIAL_SHINESTRENGTH (0..1)
  float transparency = 0.f;      // MATERIAL_TRANSPARENCY (= 1 − opacity)
  float wire_size = 1.f;         // MATERIAL_WIRESIZE
  std::string shading;           // MATERIAL_SHADING (Blinn, Phong, ...)
  float xp_falloff = 0.f;        // MATERIAL_XP_FALLOFF
  float self_illum = 0.f;        // MATERIAL_SELFILLUM (0..1)
  std::string falloff;           // MATERIAL_FALLOFF (In / Out)
  std::string xp_type;           // MATERIAL_XP_TYPE (Filter, ...)
  bool two_sided = false;        // MATERIAL_TWOSIDED (flag keyword)
  bool soften = false;           // MATERIAL_SOFTEN
  bool wire = false;             // MATERIAL_WIRE
  bool wire_units = false;       // MATERIAL_WIREUNITS
  bool face_map = false;         // MATERIAL_FACEMAP
  std::vector<Map> maps;         // in file order
  int declared_submaterials = 0; // NUMSUBMTLS
  bool has_numsubmtls = false;
  std::vector<Material> submaterials;  // in file order; `index` may have gaps
  SourceLoc loc;
};

// *NODE_TM { *NODE_NAME "..." *INHERIT_POS a b c ... *TM_ROW0..3 ... }
struct NodeTm {
  std::string node_name;         // NODE_NAME inside NODE_TM ("X" or "X.Target")
  int inherit_pos[3] = {0, 0, 0};  // INHERIT_POS (1 = not inherited, reported)
  int inherit_rot[3] = {0, 0, 0};  // INHERIT_ROT
  int inherit_scl[3] = {0, 0, 0};  // INHERIT_SCL
  Vec3 row[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};  // TM_ROW0..3
  bool has_row[4] = {false, false, false, false};
  Vec3 pos{0.f};                 // TM_POS
  Vec3 rot_axis{0.f, 0.f, 1.f};  // TM_ROTAXIS
  float rot_angle = 0.f;         // TM_ROTANGLE (radians)
  Vec3 scale{1.f};               // TM_SCALE
  Vec3 scale_axis{0.f};          // TM_SCALEAXIS
  float scale_axis_angle = 0.f;  // TM_SCALEAXISANG
  SourceLoc loc;

  // The world matrix TM_ROW0..3 (Max row-vector convention, see core/math.h).
  Mat4 matrix() const { return mat_from_rows(row[0], row[1], row[2], row[3]); }
};

// *MESH_FACE i: A: a B: b C: c [AB: x BC: y CA: z] [*MESH_SMOOTHING [g[,g...]]] [*MESH_MTLID m]
struct Face {
  std::uint32_t index = 0;       // i as written
  std::uint32_t v[3] = {0, 0, 0};  // A, B, C (vertex indices, unchecked)
  std::uint8_t edge_visible = 0; // bits 0,1,2 = AB, BC, CA
  bool has_edges = false;
  std::uint32_t smoothing = 0;   // bit (g − 1) set for each group g in 1..32
  std::int32_t mtlid = 0;        // MESH_MTLID (0 when absent)
  SourceLoc loc;                 // position of the *MESH_FACE keyword
};

// *MESH_TFACE i a b c, *MESH_CFACE i a b c (indices into the matching vertex list)
struct IndexFace {
  std::uint32_t index = 0;
  std::uint32_t v[3] = {0, 0, 0};
  SourceLoc loc;
};

// MESH_TVERTLIST + MESH_TFACELIST (channel 1) or *MESH_MAPPINGCHANNEL n { ... }.
struct MapChannel {
  int channel = 1;
  int declared_tverts = 0;       // MESH_NUMTVERTEX
  int declared_tfaces = 0;       // MESH_NUMTVFACES
  std::vector<Vec3> tverts;      // (u, v, w), position = list order
  std::vector<IndexFace> tfaces;
  SourceLoc loc;
};

// *MESH_FACENORMAL f nx ny nz followed by three *MESH_VERTEXNORMAL v nx ny nz,
// in the face's corner order. OBJECT space (see docs/ase-format.md).
struct FaceNormals {
  std::uint32_t face = 0;        // f as written
  Vec3 normal{0.f};
  std::uint32_t corner_vertex[3] = {0, 0, 0};
  Vec3 corner[3] = {Vec3{0.f}, Vec3{0.f}, Vec3{0.f}};
  std::uint8_t corner_count = 0; // how many VERTEXNORMAL lines followed (0..3)
  SourceLoc loc;
};

// *MESH { ... }
struct Mesh {
  int timevalue = 0;             // TIMEVALUE (ticks)
  int declared_vertices = 0;     // MESH_NUMVERTEX
  int declared_faces = 0;        // MESH_NUMFACES
  bool has_num_vertices = false, has_num_faces = false;
  std::vector<Vec3> vertices;    // MESH_VERTEX x y z, WORLD space; list order
  std::vector<std::uint32_t> vertex_index;  // the index written on each MESH_VERTEX
  std::vector<Face> faces;       // list order
  std::vector<MapChannel> channels;  // channel 1 first when present
  int declared_cverts = 0, declared_cfaces = 0;  // MESH_NUMCVERTEX, MESH_NUMCVFACES
  std::vector<Vec3> cverts;      // MESH_VERTCOL r g b
  std::vector<IndexFace> cfaces; // MESH_CFACE
  std::vector<FaceNormals> normals;  // MESH_NORMALS
  bool has_normals = false;
  SourceLoc loc;
};

// Which part of the transform a track animates.
enum class Channel : std::uint8_t { kPosition, kRotation, kScale };
// How the keys of a track are meant to be interpolated.
enum class Controller : std::uint8_t { kSampled, kLinear, kTcb, kBezier };

// One animation track as written: CONTROL_POS_TRACK (samples), CONTROL_POS_LINEAR,
// CONTROL_POS_TCB, CONTROL_POS_BEZIER and the ROT / SCALE equivalents.
// Key values are stored flat, `stride` floats per key, exactly as written after
// the tick (flags too, as floats). Layouts (numbers after the tick):
//   POS_SAMPLE / POS_KEY           x y z                                  (3)
//   ROT_SAMPLE / ROT_KEY           ax ay az angle                         (4)
//   SCALE_SAMPLE / SCALE_KEY       sx sy sz ax ay az angle                (7)
//   TCB_POS_KEY                    x y z T C B easeIn easeOut             (8)
//   TCB_ROT_KEY                    ax ay az angle T C B easeIn easeOut    (9)
//   TCB_SCALE_KEY                  sx sy sz ax ay az angle T C B eI eO    (12)
//   BEZIER_POS_KEY                 x y z in(3) out(3) flags               (10)
//   BEZIER_SCALE_KEY               sx sy sz ax ay az angle in(3) out(3) flags (14)
// A key line with fewer numbers than the stride is reported and dropped.
struct Track {
  Channel channel = Channel::kPosition;
  Controller controller = Controller::kSampled;
  std::string block;             // the block keyword as written, e.g. "CONTROL_ROT_TCB"
  std::uint8_t stride = 3;
  std::vector<std::int32_t> ticks;
  std::vector<float> values;     // ticks.size() * stride
  std::vector<SourceLoc> key_locs;  // one per key
  SourceLoc loc;

  std::size_t key_count() const { return ticks.size(); }
  const float* key(std::size_t i) const { return values.data() + i * stride; }
};

// *TM_ANIMATION { *NODE_NAME "..." tracks... }
struct TmAnimation {
  std::string node_name;         // "X" or "X.Target"
  std::vector<Track> tracks;     // file order
  SourceLoc loc;
};

// *CAMERA_SETTINGS { *TIMEVALUE t *CAMERA_NEAR n *CAMERA_FAR f *CAMERA_FOV a *CAMERA_TDIST d }
struct CameraSettings {
  int timevalue = 0;
  float near_clip = 0.f, far_clip = 1000.f;
  float fov = 0.7854f;           // radians
  float target_distance = 0.f;
  SourceLoc loc;
};

// *LIGHT_SETTINGS { *TIMEVALUE t *LIGHT_COLOR r g b *LIGHT_INTENS i ... }
struct LightSettings {
  int timevalue = 0;
  Vec3 color{1.f};
  float intensity = 1.f;         // LIGHT_INTENS
  float aspect = 1.f;            // LIGHT_ASPECT
  float hotspot = 43.f;          // LIGHT_HOTSPOT (degrees)
  float falloff = 45.f;          // LIGHT_FALLOFF (degrees)
  float target_distance = 0.f;   // LIGHT_TDIST
  float map_bias = 0.f, map_range = 0.f, ray_bias = 0.f;  // LIGHT_MAPBIAS/_MAPRANGE/_RAYBIAS
  int map_size = 0;              // LIGHT_MAPSIZE
  SourceLoc loc;
};

// *SHAPE_LINE i { *SHAPE_VERTEXCOUNT n *SHAPE_VERTEX_KNOT j x y z | *SHAPE_VERTEX_INTERP j x y z ... [*SHAPE_CLOSED] }
struct ShapeLine {
  int index = 0;
  bool closed = false;
  int declared_vertices = 0;
  std::vector<Vec3> points;      // world space, file order
  std::vector<bool> is_knot;     // KNOT (true) or INTERP (false), per point
  SourceLoc loc;
};

enum class ObjectKind : std::uint8_t { kGeom, kHelper, kShape, kCamera, kLight };

// One scene object: *GEOMOBJECT, *HELPEROBJECT, *SHAPEOBJECT, *CAMERAOBJECT or *LIGHTOBJECT.
struct Object {
  ObjectKind kind = ObjectKind::kGeom;
  std::string name;              // NODE_NAME
  std::string parent;            // NODE_PARENT (raw; empty when absent)
  bool has_parent = false;
  std::vector<std::string> groups;  // enclosing GROUP names, outermost first
  std::vector<NodeTm> tms;       // 1 (or 2: the second is "<name>.Target")
  std::optional<Mesh> mesh;      // GEOMOBJECT's MESH
  std::vector<Mesh> mesh_animation;  // MESH_ANIMATION { MESH {...} ... }
  std::vector<TmAnimation> tm_animations;  // 0, 1, or 2 (target)
  int material_ref = -1;         // MATERIAL_REF
  std::optional<Vec3> wireframe_color;  // WIREFRAME_COLOR
  int prop_motionblur = 0, prop_castshadow = 1, prop_recvshadow = 1;  // PROP_*
  // HELPEROBJECT
  std::string helper_class;      // HELPER_CLASS
  std::optional<Vec3> bbox_min, bbox_max;  // BOUNDINGBOX_MIN / _MAX
  // SHAPEOBJECT
  std::vector<ShapeLine> lines;  // SHAPE_LINE blocks (SHAPE_LINECOUNT declared_lines)
  int declared_lines = 0;
  // CAMERAOBJECT
  std::string camera_type;       // CAMERA_TYPE (Target / Free)
  std::vector<CameraSettings> camera;  // CAMERA_SETTINGS then CAMERA_ANIMATION entries
  // LIGHTOBJECT
  std::string light_type;        // LIGHT_TYPE (Omni, Target, Directional, Free)
  std::string light_shadows;     // LIGHT_SHADOWS (Off, Mapped, Raytraced)
  bool light_use = true;         // LIGHT_USELIGHT
  std::string light_spotshape;   // LIGHT_SPOTSHAPE (Circle / Rect)
  bool light_use_global = false; // LIGHT_USEGLOBAL
  bool light_abs_map_bias = false;  // LIGHT_ABSMAPBIAS
  bool light_overshoot = false;  // LIGHT_OVERSHOOT
  std::vector<LightSettings> light;  // LIGHT_SETTINGS then LIGHT_ANIMATION entries
  SourceLoc loc;
};

// A keyword or block the parser does not know; kept with its location.
struct Unknown {
  std::string keyword;           // without the '*'
  bool is_block = false;
  SourceLoc loc;
};

// The whole file.
struct Document {
  // What the file's first bytes said (asekit/core/text.h): kBytes for 8-bit
  // text; otherwise the strings below are already UTF-8.
  TextEncoding text_encoding = TextEncoding::kBytes;
  int version = 0;               // 3DSMAX_ASCIIEXPORT
  bool has_version = false;
  std::vector<std::string> comments;  // COMMENT
  SceneInfo scene;
  bool has_scene = false;
  int declared_materials = 0;    // MATERIAL_COUNT
  std::vector<Material> materials;  // MATERIAL_LIST, file order (`index` as written)
  std::vector<Object> objects;   // every object, file order, groups flattened
  std::vector<Unknown> unknown;
};

}  // namespace asekit::ase
