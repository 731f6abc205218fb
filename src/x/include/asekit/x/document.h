// asekit/x/document.h — a faithful in-memory copy of what a DirectX .X file says.
//
// The document records the data objects of the file as written, in the file's
// own convention (Direct3D: left-handed, Y up, row vectors, clockwise front
// faces, UV origin at the top left, ticks for time). It performs NO coordinate
// conversion, NO index validation across objects (face → vertex, skin weight →
// vertex), NO reference resolution beyond recording the names written, and NO
// render-data building: that is import's job (asekit/import/import_x.h).
//
// Storage is flat and non-recursive: frames form a tree through `parent`
// indices (parents always precede children), meshes point at their frame.
// So destroying or copying a document never recurses, however deep the file
// nests. Strings keep their raw bytes (escapes `\\` and `\"` undone); show them
// with asekit::printable().
//
// Positions (`Location`): text and compressed-text files set `loc` (1-based
// line and column; for `tzip` files in the DECOMPRESSED text); binary files set
// `byte` (offset in the file, or in the decompressed stream for `bzip`).
//
// Ownership: the document owns all its data (no views into the file buffer).
// Thread safety: immutable after parse; safe to read from many threads.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/core/math.h"

namespace asekit::x {

enum class Encoding : std::uint8_t {
  kText,        // "txt "
  kBinary,      // "bin "
  kTextZip,     // "tzip": MSZIP-compressed text
  kBinaryZip,   // "bzip": MSZIP-compressed binary
};
const char* to_string(Encoding e);  // "txt", "bin", "tzip", "bzip"

// A position in the input: text line:column, or a byte offset for binary.
struct Location {
  SourceLoc loc;            // text encodings
  std::int64_t byte = -1;   // binary encodings
};

// Reports at `at`: at its byte offset when it has one (binary files), else at
// its line and column. For the parser and the X importer alike.
void report(Diagnostics& d, Severity s, std::string_view code, const Location& at, std::string message);

// The 16-byte file header: "xof 0303txt 0032".
struct FileHeader {
  int major = 3, minor = 3;  // "0303" → 3, 3
  Encoding encoding = Encoding::kText;
  int float_bits = 32;       // 32 or 64 ("0064"; only binary float lists change)
};

// template Name { <GUID> member; ... [restrictions] }
struct TemplateDecl {
  std::string name;
  std::string guid;          // without the angle brackets, as written
  std::uint32_t members = 0; // member declarations (";"-terminated) counted
  bool open = false;         // "[...]": any child allowed
  std::vector<std::string> restrictions;  // "[A, B]": the allowed child templates
  Location loc;
};

// `{ Name }` or `{ Name <GUID> }` or `{ <GUID> }` inside a data object.
struct Reference {
  std::string name;
  std::string guid;
  Location loc;
};

// EffectParamString / EffectParamDWord / EffectParamFloats { STRING name; value }
struct EffectParam {
  enum class Kind : std::uint8_t { kString, kDWord, kFloats } kind = Kind::kString;
  std::string name;
  std::string string_value;            // kString
  std::uint32_t dword_value = 0;       // kDWord
  std::vector<float> floats;           // kFloats
  Location loc;
};

// EffectInstance { STRING effectFilename; [EffectParam*] }
struct EffectInstance {
  std::string effect_filename;
  std::vector<EffectParam> params;
  Location loc;
};

// Material [name] { ColorRGBA faceColor; FLOAT power; ColorRGB specularColor;
//                   ColorRGB emissiveColor; [TextureFilename] [EffectInstance] }
struct Material {
  std::string name;
  Vec4 face_color{1.f};
  float power = 0.f;
  Vec3 specular{0.f};
  Vec3 emissive{0.f};
  std::vector<std::string> texture_filenames;  // TextureFilename { STRING filename; }, in order
  std::vector<EffectInstance> effects;
  Location loc;
};

// One entry of a MeshMaterialList: an inline Material or a `{ Name }` reference.
struct MaterialEntry {
  bool is_reference = false;
  Reference reference;       // is_reference
  Material material;         // !is_reference
};

// MeshMaterialList { DWORD nMaterials; DWORD nFaceIndexes; array DWORD faceIndexes[]; [Material | {ref}]* }
struct MeshMaterialList {
  std::uint32_t declared_materials = 0;
  std::vector<std::uint32_t> face_materials;   // per face, as written
  std::vector<MaterialEntry> entries;          // file order
  Location loc;
};

// Faces as written: face i has face_sizes[i] corners, stored consecutively in
// face_indices (an n-gon with n ≥ 3 for valid faces; smaller ones are kept).
struct FaceList {
  std::vector<std::uint32_t> face_sizes;
  std::vector<std::uint32_t> face_indices;
  std::size_t face_count() const { return face_sizes.size(); }
};

// MeshNormals { DWORD nNormals; array Vector normals[]; DWORD nFaceNormals; array MeshFace faceNormals[]; }
struct MeshNormals {
  std::vector<Vec3> normals;
  FaceList faces;
  Location loc;
};

// MeshVertexColors { DWORD nVertexColors; array IndexedColor vertexColors[]; }  IndexedColor = { DWORD index; ColorRGBA; }
struct IndexedColor {
  std::uint32_t index = 0;
  Vec4 color{1.f};
};

// VertexElement { DWORD Type; DWORD Method; DWORD Usage; DWORD UsageIndex; } (D3DDECLTYPE / D3DDECLUSAGE values)
struct VertexElement {
  std::uint32_t type = 0, method = 0, usage = 0, usage_index = 0;
};

// DeclData { DWORD nElements; array VertexElement Elements[]; DWORD nDWords; array DWORD data[]; }
// The DWORDs are raw bits (floats reinterpreted), exactly as written.
struct DeclData {
  std::vector<VertexElement> elements;
  std::vector<std::uint32_t> data;
  Location loc;
};

// FVFData { DWORD dwFVF; DWORD nDWords; array DWORD data[]; } (raw bits)
struct FvfData {
  std::uint32_t fvf = 0;
  std::vector<std::uint32_t> data;
  Location loc;
};

// XSkinMeshHeader { WORD nMaxSkinWeightsPerVertex; WORD nMaxSkinWeightsPerFace; WORD nBones; }
struct SkinMeshHeader {
  std::uint32_t max_weights_per_vertex = 0, max_weights_per_face = 0, bones = 0;
  Location loc;
};

// SkinWeights { STRING transformNodeName; DWORD nWeights; array DWORD vertexIndices[];
//               array FLOAT weights[]; Matrix4x4 matrixOffset; }
// `offset` is the inverse bind pose, row-vector (m[i] = row i, asekit/core/math.h).
struct SkinWeights {
  std::string bone;
  std::uint32_t declared_weights = 0;
  std::vector<std::uint32_t> vertex_indices;  // unchecked
  std::vector<float> weights;                 // same count as vertex_indices (parse enforces)
  Mat4 offset{1.f};
  bool has_offset = false;
  Location loc;
};

// Mesh [name] { DWORD nVertices; array Vector vertices[]; DWORD nFaces; array MeshFace faces[]; [children] }
struct Mesh {
  std::string name;
  std::int32_t frame = -1;                 // Document::frames index, -1 at top level
  std::uint32_t declared_vertices = 0, declared_faces = 0;
  std::vector<Vec3> vertices;
  FaceList faces;
  bool has_normals = false;
  MeshNormals normals;                     // the first MeshNormals
  std::vector<std::vector<Vec2>> texcoords;  // MeshTextureCoords { DWORD n; array Coords2d[]; } each, in order
  std::vector<IndexedColor> colors;        // MeshVertexColors (all of them, concatenated)
  bool has_material_list = false;
  MeshMaterialList material_list;
  std::vector<DeclData> decl_data;
  std::vector<FvfData> fvf_data;
  bool has_skin_header = false;
  SkinMeshHeader skin_header;
  std::vector<SkinWeights> skin_weights;   // file order
  Location loc;
};

// Frame [name] { [FrameTransformMatrix] [Frame | Mesh | {ref}]* }
struct Frame {
  std::string name;
  std::int32_t parent = -1;                // Document::frames index
  Mat4 transform{1.f};                     // FrameTransformMatrix { Matrix4x4 frameMatrix; } (local, row-vector)
  bool has_transform = false;
  std::vector<std::int32_t> children;      // frames, in file order
  std::vector<std::int32_t> meshes;        // Document::meshes defined inside, in file order
  std::vector<Reference> references;       // `{ Name }` children (usually top-level meshes)
  Location loc;
};

// AnimationKey { DWORD keyType; DWORD nKeys; array TimedFloatKeys keys[]; }
// TimedFloatKeys = { DWORD time; DWORD nValues; array FLOAT values[]; }.
// key_stride(type) values per key, flat: 0 rotation (w, x, y, z, as written),
// 1 scale (x, y, z), 2 position (x, y, z), 3 and 4 a 4x4 row-vector matrix.
struct AnimationKey {
  std::uint32_t type = 0;
  std::uint32_t declared_keys = 0;
  std::vector<std::uint32_t> ticks;
  std::vector<float> values;               // ticks.size() * key_stride(type)
  Location loc;
};
// Values per key for a key type; 0 for unknown types (their keys are dropped).
std::uint32_t key_stride(std::uint32_t type);

// Animation [name] { [{FrameName}] [AnimationKey]* [AnimationOptions] }
struct Animation {
  std::string name;
  bool has_frame = false;
  Reference frame;                         // the animated frame, by name
  std::vector<AnimationKey> keys;
  bool has_options = false;
  std::uint32_t open_closed = 1;           // AnimationOptions { DWORD openclosed; DWORD positionquality; }: 0 open, 1 closed
  std::uint32_t position_quality = 1;      // 0 spline, 1 linear
  Location loc;
};

// AnimationSet [name] { [Animation]* }
struct AnimationSet {
  std::string name;
  std::vector<Animation> animations;
  bool implicit = false;                   // collects Animations written outside any set
  Location loc;
};

// A data object the parser did not interpret (kept so tools can report it).
struct UnknownObject {
  std::string template_name;
  std::string name;
  bool declared = false;   // a template of this name is declared in the file
  bool standard = false;   // a standard D3D template asekit does not interpret
  std::int32_t depth = 0;  // nesting depth (0 = top level)
  Location loc;
};

struct Document {
  FileHeader header;
  bool has_header_object = false;          // Header { WORD major; WORD minor; DWORD flags; }
  std::uint32_t header_major = 0, header_minor = 0, header_flags = 0;
  std::vector<TemplateDecl> templates;     // declared in the file, file order
  std::vector<Frame> frames;               // file order (parents first)
  std::vector<std::int32_t> root_frames;   // top-level frames
  std::vector<Mesh> meshes;                // file order; Mesh::frame says where
  std::vector<Material> materials;         // Material objects outside mesh lists (top level or in a Frame)
  std::vector<Reference> top_references;   // top-level `{ Name }` (rare)
  bool has_ticks_per_second = false;
  std::uint32_t ticks_per_second = 4800;   // AnimTicksPerSecond { DWORD }; 4800 = D3DX's default
  std::vector<AnimationSet> animation_sets;
  std::vector<UnknownObject> unknown;
  std::uint64_t decompressed_bytes = 0;    // tzip / bzip: size of the inflated stream
};

}  // namespace asekit::x
