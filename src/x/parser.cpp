#include "asekit/x/parser.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "asekit/core/text.h"
#include "lexer.h"
#include "mszip.h"

namespace asekit::x {

const char* to_string(Encoding e) {
  switch (e) {
    case Encoding::kText: return "txt";
    case Encoding::kBinary: return "bin";
    case Encoding::kTextZip: return "tzip";
    case Encoding::kBinaryZip: return "bzip";
  }
  return "txt";
}

std::uint32_t key_stride(std::uint32_t type) {
  switch (type) {
    case 0: return 4;
    case 1: case 2: return 3;
    case 3: case 4: return 16;
    default: return 0;
  }
}

void report(Diagnostics& d, Severity s, std::string_view code, const Location& at, std::string message) {
  if (at.byte >= 0) d.report_at_byte(s, code, at.byte, std::move(message));
  else d.report(s, code, at.loc, std::move(message));
}

namespace {

using detail::Lexer;
using detail::Tok;
using detail::Token;

enum class Kind : std::uint8_t {
  kUnknown, kFrame, kFrameTransformMatrix, kMesh, kMeshNormals, kMeshTextureCoords, kMeshVertexColors,
  kMeshMaterialList, kMaterial, kTextureFilename, kEffectInstance, kEffectParamString, kEffectParamDWord,
  kEffectParamFloats, kDeclData, kFvfData, kSkinMeshHeader, kSkinWeights, kAnimTicksPerSecond,
  kAnimationSet, kAnimation, kAnimationKey, kAnimationOptions, kHeader, kTop,
};

struct KnownTemplate {
  std::string_view name;
  Kind kind;
};
constexpr std::array<KnownTemplate, 23> kKnown = {{
    {"Frame", Kind::kFrame}, {"FrameTransformMatrix", Kind::kFrameTransformMatrix}, {"Mesh", Kind::kMesh},
    {"MeshNormals", Kind::kMeshNormals}, {"MeshTextureCoords", Kind::kMeshTextureCoords},
    {"MeshVertexColors", Kind::kMeshVertexColors}, {"MeshMaterialList", Kind::kMeshMaterialList},
    {"Material", Kind::kMaterial}, {"TextureFilename", Kind::kTextureFilename},
    {"EffectInstance", Kind::kEffectInstance}, {"EffectParamString", Kind::kEffectParamString},
    {"EffectParamDWord", Kind::kEffectParamDWord}, {"EffectParamFloats", Kind::kEffectParamFloats},
    {"DeclData", Kind::kDeclData}, {"FVFData", Kind::kFvfData}, {"XSkinMeshHeader", Kind::kSkinMeshHeader},
    {"SkinWeights", Kind::kSkinWeights}, {"AnimTicksPerSecond", Kind::kAnimTicksPerSecond},
    {"AnimationSet", Kind::kAnimationSet}, {"Animation", Kind::kAnimation}, {"AnimationKey", Kind::kAnimationKey},
    {"AnimationOptions", Kind::kAnimationOptions}, {"Header", Kind::kHeader},
}};

// Standard D3DX templates asekit reads past without interpreting (no warning).
constexpr std::array<std::string_view, 27> kStandardSkipped = {
    "VertexDuplicationIndices", "MeshFaceWraps", "FaceAdjacency", "PMInfo", "PMAttributeDistribution",
    "PMVSplitRecord", "ProgressiveMesh", "CompressedAnimationSet", "Patch", "PatchMesh", "PatchMesh9",
    "InlineData", "Url", "Guid", "StringProperty", "PropertyBag", "ExternalVisual", "RightHanded",
    "MaterialWrap", "Boolean", "Boolean2d", "ColorRGBA", "ColorRGB", "Vector", "Coords2d", "Matrix4x4",
    "IndexedColor"};

const char* kind_name(Kind k) {
  for (const auto& t : kKnown)
    if (t.kind == k) return t.name.data();
  return k == Kind::kTop ? "file" : "object";
}

// Where each known template may appear (its parent's kind).
bool allowed_in(Kind child, Kind parent) {
  switch (child) {
    case Kind::kFrame: case Kind::kMesh: return parent == Kind::kTop || parent == Kind::kFrame;
    case Kind::kFrameTransformMatrix: return parent == Kind::kFrame;
    case Kind::kMeshNormals: case Kind::kMeshTextureCoords: case Kind::kMeshVertexColors:
    case Kind::kMeshMaterialList: case Kind::kDeclData: case Kind::kFvfData: case Kind::kSkinMeshHeader:
    case Kind::kSkinWeights:
      return parent == Kind::kMesh;
    // A Material inside a Frame (Blitz3D exporters) is a named, global material.
    case Kind::kMaterial:
      return parent == Kind::kTop || parent == Kind::kMeshMaterialList || parent == Kind::kFrame;
    case Kind::kTextureFilename: case Kind::kEffectInstance: return parent == Kind::kMaterial;
    case Kind::kEffectParamString: case Kind::kEffectParamDWord: case Kind::kEffectParamFloats:
      return parent == Kind::kEffectInstance;
    case Kind::kAnimTicksPerSecond: case Kind::kAnimationSet: case Kind::kHeader: return parent == Kind::kTop;
    case Kind::kAnimation: return parent == Kind::kTop || parent == Kind::kAnimationSet;
    case Kind::kAnimationKey: case Kind::kAnimationOptions: return parent == Kind::kAnimation;
    default: return false;
  }
}

// An open data object. `a` / `b` say where its data lives in the document:
// Frame a = frame; Mesh and its children a = mesh; Material a = mesh (b =
// list entry) or a = Document::materials index (b = -1); EffectInstance and
// params: the material's a / b; Animation* a = set, b = animation.
struct Open {
  Kind kind = Kind::kTop;
  std::int32_t a = -1, b = -1;
  Location loc;
  bool extra_warned = false;
  bool nested_unknown = false;  // inside an unknown subtree: nothing reported
};

class Reader {
 public:
  Reader(Lexer& lex, Diagnostics& diags, Document& doc) : lex_(lex), d_(diags), doc_(doc) {}
  void run();

 private:
  Token next() {
    if (has_peek_) {
      has_peek_ = false;
      return peek_;
    }
    return lex_.next();
  }
  const Token& peek() {
    if (!has_peek_) {
      peek_ = lex_.next();
      has_peek_ = true;
    }
    return peek_;
  }
  void error(std::string_view code, const Location& at, std::string msg) {
    report(d_, Severity::kError, code, at, std::move(msg));
  }
  void warning(std::string_view code, const Location& at, std::string msg) {
    report(d_, Severity::kWarning, code, at, std::move(msg));
  }

  // ---- values: separators (',' ';') and GUIDs between values are skipped ----
  bool number(double& v) {
    for (;;) {
      const Token& t = peek();
      // Consuming the peeked token is just dropping it (no copy).
      if (t.kind == Tok::kSep || t.kind == Tok::kGuid) {
        has_peek_ = false;
        continue;
      }
      if (t.kind != Tok::kNumber) return false;
      v = t.num;
      has_peek_ = false;
      return true;
    }
  }
  // The fast path (Lexer::fast_reals / fast_dwords) is tried first where no
  // token is pending; whatever it leaves is read token by token below, so
  // values, positions and diagnostics are those of the token path.
  bool real(float& out) {
    if (!has_peek_ && lex_.fast_reals(&out, 1) == 1) return true;
    double v;
    if (!number(v)) return false;
    // Casting a double beyond float range is undefined; saturate to ±inf.
    out = std::abs(v) > std::numeric_limits<float>::max() && std::isfinite(v)
              ? (v < 0 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity())
              : static_cast<float>(v);
    return true;
  }
  bool dword(std::uint32_t& out) {
    if (!has_peek_ && lex_.fast_dwords(&out, 1) == 1) return true;
    const Location at = peek().loc;
    double v;
    if (!number(v)) return false;
    if (!(v >= 0.0 && v <= 4294967295.0) || v != std::floor(v)) {
      error("x.syntax", at, fmt::format("expected a non-negative integer, found {}", v));
      return false;
    }
    out = static_cast<std::uint32_t>(v);
    return true;
  }
  bool string(std::string& out) {
    for (;;) {
      const Token& t = peek();
      if (t.kind == Tok::kSep) {
        next();
        continue;
      }
      // Some exporters leave file names unquoted; take a bare name too.
      if (t.kind != Tok::kString && t.kind != Tok::kName) return false;
      out.assign(t.text);
      next();
      return true;
    }
  }
  bool vec(float* v, int n) {
    int i = has_peek_ ? 0 : static_cast<int>(lex_.fast_reals(v, static_cast<std::size_t>(n)));
    for (; i < n; ++i)
      if (!real(v[i])) return false;
    return true;
  }
  bool matrix(Mat4& m) {
    float f[16];
    if (!vec(f, 16)) return false;
    for (int r = 0; r < 4; ++r) m[r] = Vec4(f[4 * r], f[4 * r + 1], f[4 * r + 2], f[4 * r + 3]);
    return true;
  }
  // How many items of `numbers` values each the bytes left could still hold:
  // the cap on any reservation driven by a count in the file.
  std::size_t cap(std::uint32_t count, std::size_t numbers) const {
    const std::size_t fit = lex_.bytes_left() / (2 * std::max<std::size_t>(numbers, 1)) + 1;
    return std::min<std::size_t>(count, fit);
  }
  void short_read(const Location& obj, std::string_view what, std::size_t declared, std::size_t got) {
    error("x.count-mismatch", peek().loc,
          fmt::format("{} declares {} {}, {} read (object at {})", kind_name(stack_.back().kind), declared, what, got,
                      where(obj)));
  }
  std::string where(const Location& l) const {
    return l.byte >= 0 ? fmt::format("@{}", l.byte) : fmt::format("{}:{}", l.loc.line, l.loc.column);
  }
  bool faces(FaceList& out, std::uint32_t count, const Location& obj) {
    out.face_sizes.reserve(cap(count, 4));
    for (std::uint32_t i = 0; i < count; ++i) {
      std::uint32_t k;
      if (!dword(k)) {
        short_read(obj, "faces", count, i);
        return false;
      }
      if (k > lex_.bytes_left()) {
        error("x.count-mismatch", peek().loc, fmt::format("face {} claims {} corners, more than the file holds", i, k));
        return false;
      }
      const std::size_t first = out.face_indices.size();
      if (!dwords(out.face_indices, k)) {
        out.face_indices.resize(first);
        short_read(obj, "faces", count, i);
        return false;
      }
      out.face_sizes.push_back(k);
    }
    return true;
  }

  // Face corners come three or four at a time: a call to memmove each would cost more than the copy.
  template <class T>
  static void append(std::vector<T>& out, const T* v, std::uint32_t n) {
    if (n <= 8) {
      for (std::uint32_t i = 0; i < n; ++i) out.push_back(v[i]);
    } else {
      out.insert(out.end(), v, v + n);
    }
  }
  // Appends `n` DWORDs to `out`, in chunks through the fast path; false when
  // the token path finds fewer (`out` then holds those read).
  bool dwords(std::vector<std::uint32_t>& out, std::uint32_t n) {
    std::uint32_t buf[64];
    for (std::uint32_t done = 0; done < n;) {
      const std::uint32_t want = std::min<std::uint32_t>(n - done, 64);
      const auto got = has_peek_ ? 0 : static_cast<std::uint32_t>(lex_.fast_dwords(buf, want));
      append(out, buf, got);
      done += got;
      if (got < want) {
        std::uint32_t v;
        if (!dword(v)) return false;
        out.push_back(v);
        ++done;
      }
    }
    return true;
  }
  // The same for FLOATs.
  bool reals(std::vector<float>& out, std::uint32_t n) {
    float buf[64];
    for (std::uint32_t done = 0; done < n;) {
      const std::uint32_t want = std::min<std::uint32_t>(n - done, 64);
      const auto got = has_peek_ ? 0 : static_cast<std::uint32_t>(lex_.fast_reals(buf, want));
      append(out, buf, got);
      done += got;
      if (got < want) {
        float v;
        if (!real(v)) return false;
        out.push_back(v);
        ++done;
      }
    }
    return true;
  }

  Material* material_of(const Open& o) {
    if (o.b >= 0) return &doc_.meshes[o.a].material_list.entries[o.b].material;
    return &doc_.materials[o.a];
  }

  void open_object(const Token& name_tok);
  void body(Open& o, const Open& parent);
  void read_frame(Open& o, const Open& parent);
  void read_frame_transform(Open& o, const Open& parent);
  void read_mesh(Open& o, const Open& parent);
  void read_mesh_normals(Open& o, const Open& parent);
  void read_texture_coords(Open& o, const Open& parent);
  void read_vertex_colors(Open& o, const Open& parent);
  void read_material_list(Open& o, const Open& parent);
  void read_material(Open& o, const Open& parent);
  void read_texture_filename(Open& o, const Open& parent);
  void read_effect_instance(Open& o, const Open& parent);
  void read_effect_param(Open& o, const Open& parent);
  void read_decl_data(Open& o, const Open& parent);
  void read_fvf_data(Open& o, const Open& parent);
  void read_skin_header(Open& o, const Open& parent);
  void read_skin_weights(Open& o, const Open& parent);
  void read_ticks_per_second(Open& o);
  void read_animation_set(Open& o);
  void read_animation(Open& o, const Open& parent);
  void read_animation_key(Open& o, const Open& parent);
  void read_animation_options(Open& o, const Open& parent);
  void read_header();
  void read_template(const Token& t);
  void read_reference(const Token& t);
  void close_top();

  Lexer& lex_;
  Diagnostics& d_;
  Document& doc_;
  Token peek_;
  bool has_peek_ = false;
  std::vector<Open> stack_;
  std::int32_t implicit_set_ = -1;
  int top_level_noise_ = 0;
  std::string name_;  // instance name of the object being opened
};

void Reader::run() {
  stack_.push_back(Open{});  // the file itself
  for (;;) {
    const Token t = next();
    switch (t.kind) {
      case Tok::kEof:
        if (stack_.size() > 1) {
          const Open& inner = stack_.back();
          error("x.unbalanced", t.loc,
                fmt::format("end of file inside {} open object(s); the innermost, {}, opened at {}",
                            stack_.size() - 1, inner.kind == Kind::kUnknown ? "an unknown object" : kind_name(inner.kind),
                            where(inner.loc)));
          while (stack_.size() > 1) close_top();
        }
        return;
      case Tok::kCBrace:
        if (stack_.size() == 1) error("x.unbalanced", t.loc, "'}' without a matching '{'");
        else close_top();
        break;
      case Tok::kTemplate: read_template(t); break;
      case Tok::kOBrace: read_reference(t); break;
      case Tok::kName: open_object(t); break;
      case Tok::kSep: break;
      default: {
        Open& top = stack_.back();
        if (top.kind == Kind::kTop) {
          if (t.kind != Tok::kError && top_level_noise_++ < 8)
            error("x.syntax", t.loc, "unexpected value outside any data object");
        } else if (top.kind != Kind::kUnknown && !top.extra_warned && t.kind != Tok::kError) {
          top.extra_warned = true;
          warning("x.extra-data", t.loc,
                  fmt::format("{} has more values than its template declares; ignored", kind_name(top.kind)));
        }
        break;
      }
    }
  }
}

// template Name { <GUID> member; ... [restrictions] }
void Reader::read_template(const Token& t) {
  TemplateDecl decl;
  decl.loc = t.loc;
  Token n = next();
  if (n.kind == Tok::kName) {
    decl.name.assign(n.text);
    n = next();
  } else {
    error("x.syntax", n.loc, "template without a name");
  }
  if (n.kind != Tok::kOBrace) {
    error("x.syntax", n.loc, "expected '{' after the template name");
    if (n.kind == Tok::kEof) return;
  }
  int depth = 1;
  bool in_restriction = false;
  Tok prev = Tok::kOBrace;
  while (depth > 0) {
    const Token u = next();
    if (u.kind == Tok::kEof) {
      error("x.unbalanced", u.loc, fmt::format("end of file inside template '{}'", printable(decl.name)));
      break;
    }
    if (u.kind == Tok::kOBrace) ++depth;
    else if (u.kind == Tok::kCBrace) --depth;
    else if (u.kind == Tok::kGuid && decl.guid.empty()) decl.guid.assign(u.text);
    else if (u.kind == Tok::kSep && depth == 1 && !in_restriction && u.text != ",") ++decl.members;
    else if (u.kind == Tok::kOther && u.text == "[" && prev != Tok::kName) in_restriction = true;
    else if (u.kind == Tok::kOther && u.text == "]") in_restriction = false;
    else if (in_restriction && u.kind == Tok::kOther && u.text == ".") decl.open = true;
    else if (in_restriction && u.kind == Tok::kName && u.text.find_first_not_of('.') == std::string_view::npos)
      decl.open = true;  // text "[...]" lexes as one name of dots
    else if (in_restriction && u.kind == Tok::kName) decl.restrictions.emplace_back(u.text);
    prev = u.kind;
  }
  doc_.templates.push_back(std::move(decl));
}

// { Name [<GUID>] }  or  { <GUID> }
void Reader::read_reference(const Token& t) {
  Reference r;
  r.loc = t.loc;
  Token u = next();
  if (u.kind == Tok::kName) {
    r.name.assign(u.text);
    u = next();
  }
  if (u.kind == Tok::kGuid) {
    r.guid.assign(u.text);
    u = next();
  }
  if (u.kind != Tok::kCBrace) {
    // Not a reference: read past it as an anonymous block, keeping the token.
    if (!stack_.back().nested_unknown) error("x.syntax", u.loc, "expected '}' to end a reference '{ Name }'");
    peek_ = u;
    has_peek_ = true;
    Open o;
    o.kind = Kind::kUnknown;
    o.loc = t.loc;
    o.nested_unknown = true;
    stack_.push_back(o);
    return;
  }
  Open& top = stack_.back();
  switch (top.kind) {
    case Kind::kFrame: doc_.frames[top.a].references.push_back(std::move(r)); break;
    case Kind::kMeshMaterialList: {
      MaterialEntry e;
      e.is_reference = true;
      e.reference = std::move(r);
      doc_.meshes[top.a].material_list.entries.push_back(std::move(e));
      break;
    }
    case Kind::kAnimation: {
      Animation& an = doc_.animation_sets[top.a].animations[top.b];
      if (an.has_frame) warning("x.duplicate", r.loc, "Animation names a second frame; the first is kept");
      else {
        an.frame = std::move(r);
        an.has_frame = true;
      }
      break;
    }
    case Kind::kTop: doc_.top_references.push_back(std::move(r)); break;
    case Kind::kUnknown: break;
    default:
      warning("x.misplaced", r.loc, fmt::format("reference '{}' inside {} ignored", printable(r.name), kind_name(top.kind)));
  }
}

// TemplateName [instanceName] { members... children... }
void Reader::open_object(const Token& name_tok) {
  const std::string tname(name_tok.text);
  std::string inst;
  if (peek().kind == Tok::kName) {
    inst.assign(peek().text);
    next();
  }
  if (peek().kind == Tok::kGuid) next();
  if (peek().kind != Tok::kOBrace) {
    if (!stack_.back().nested_unknown)
      error("x.syntax", peek().loc, fmt::format("expected '{{' after '{}'", printable(tname)));
    return;
  }
  next();
  const Open& parent = stack_.back();
  Open o;
  o.loc = name_tok.loc;
  o.kind = Kind::kUnknown;
  if (parent.kind == Kind::kUnknown) {
    o.nested_unknown = true;
    stack_.push_back(o);
    return;
  }
  for (const auto& k : kKnown)
    if (iequals_ascii(k.name, tname)) o.kind = k.kind;
  if (o.kind != Kind::kUnknown && !allowed_in(o.kind, parent.kind)) {
    warning("x.misplaced", o.loc, fmt::format("{} inside {} is not read", printable(tname), kind_name(parent.kind)));
    o.kind = Kind::kUnknown;
  }
  if (o.kind == Kind::kUnknown) {
    UnknownObject u;
    u.template_name = tname;
    u.name = inst;
    u.loc = o.loc;
    u.depth = static_cast<std::int32_t>(stack_.size() - 1);
    for (const auto& s : kStandardSkipped)
      if (iequals_ascii(s, tname)) u.standard = true;
    for (const auto& t : doc_.templates)
      if (iequals_ascii(t.name, tname)) u.declared = true;
    for (const auto& k : kKnown)
      if (iequals_ascii(k.name, tname)) u.standard = true;  // misplaced: reported above
    if (!u.standard && !u.declared)
      warning("x.unknown-template", o.loc, fmt::format("unknown template '{}' skipped", printable(tname)));
    doc_.unknown.push_back(std::move(u));
    stack_.push_back(o);
    return;
  }
  // The name is needed by bodies that create named things.
  name_ = std::move(inst);
  const Open parent_copy = parent;
  stack_.push_back(o);
  body(stack_.back(), parent_copy);
}

void Reader::close_top() {
  const Open o = stack_.back();
  stack_.pop_back();
  if (o.kind == Kind::kSkinWeights) {
    SkinWeights& s = doc_.meshes[o.a].skin_weights.back();
    if (s.weights.size() != s.vertex_indices.size()) {
      const std::size_t n = std::min(s.weights.size(), s.vertex_indices.size());
      s.weights.resize(n);
      s.vertex_indices.resize(n);
    }
  }
}

// One reader per known template; each names the template and its grammar.
void Reader::body(Open& o, const Open& parent) {
  switch (o.kind) {
    case Kind::kFrame: return read_frame(o, parent);
    case Kind::kFrameTransformMatrix: return read_frame_transform(o, parent);
    case Kind::kMesh: return read_mesh(o, parent);
    case Kind::kMeshNormals: return read_mesh_normals(o, parent);
    case Kind::kMeshTextureCoords: return read_texture_coords(o, parent);
    case Kind::kMeshVertexColors: return read_vertex_colors(o, parent);
    case Kind::kMeshMaterialList: return read_material_list(o, parent);
    case Kind::kMaterial: return read_material(o, parent);
    case Kind::kTextureFilename: return read_texture_filename(o, parent);
    case Kind::kEffectInstance: return read_effect_instance(o, parent);
    case Kind::kEffectParamString:
    case Kind::kEffectParamDWord:
    case Kind::kEffectParamFloats: return read_effect_param(o, parent);
    case Kind::kDeclData: return read_decl_data(o, parent);
    case Kind::kFvfData: return read_fvf_data(o, parent);
    case Kind::kSkinMeshHeader: return read_skin_header(o, parent);
    case Kind::kSkinWeights: return read_skin_weights(o, parent);
    case Kind::kAnimTicksPerSecond: return read_ticks_per_second(o);
    case Kind::kAnimationSet: return read_animation_set(o);
    case Kind::kAnimation: return read_animation(o, parent);
    case Kind::kAnimationKey: return read_animation_key(o, parent);
    case Kind::kAnimationOptions: return read_animation_options(o, parent);
    case Kind::kHeader: return read_header();
    case Kind::kUnknown: case Kind::kTop: return;
  }
}

// Frame [name] { [FrameTransformMatrix] [Frame | Mesh | {ref}]* }
void Reader::read_frame(Open& o, const Open& parent) {
  Frame f;
  f.name = std::move(name_);
  f.loc = o.loc;
  f.parent = parent.kind == Kind::kFrame ? parent.a : -1;
  o.a = static_cast<std::int32_t>(doc_.frames.size());
  if (f.parent >= 0) doc_.frames[f.parent].children.push_back(o.a);
  else doc_.root_frames.push_back(o.a);
  doc_.frames.push_back(std::move(f));
}

// FrameTransformMatrix { Matrix4x4 frameMatrix; }
void Reader::read_frame_transform(Open& o, const Open& parent) {
  o.a = parent.a;
  Frame& f = doc_.frames[o.a];
  if (f.has_transform) warning("x.duplicate", o.loc, "second FrameTransformMatrix in a frame; it replaces the first");
  Mat4 m(1.f);
  if (!matrix(m)) {
    error("x.count-mismatch", peek().loc, "FrameTransformMatrix needs 16 numbers");
    return;
  }
  f.transform = m;
  f.has_transform = true;
}

// Mesh [name] { DWORD nVertices; Vector vertices[]; DWORD nFaces; MeshFace faces[]; ... }
void Reader::read_mesh(Open& o, const Open& parent) {
  Mesh m;
  m.name = std::move(name_);
  m.loc = o.loc;
  m.frame = parent.kind == Kind::kFrame ? parent.a : -1;
  o.a = static_cast<std::int32_t>(doc_.meshes.size());
  if (m.frame >= 0) doc_.frames[m.frame].meshes.push_back(o.a);
  doc_.meshes.push_back(std::move(m));
  Mesh& mesh = doc_.meshes.back();
  if (!dword(mesh.declared_vertices)) {
    error("x.syntax", peek().loc, "Mesh: expected the vertex count");
    return;
  }
  mesh.vertices.reserve(cap(mesh.declared_vertices, 3));
  for (std::uint32_t i = 0; i < mesh.declared_vertices; ++i) {
    Vec3 v;
    if (!vec(&v.x, 3)) return short_read(o.loc, "vertices", mesh.declared_vertices, i);
    mesh.vertices.push_back(v);
  }
  if (!dword(mesh.declared_faces)) {
    error("x.syntax", peek().loc, "Mesh: expected the face count");
    return;
  }
  faces(mesh.faces, mesh.declared_faces, o.loc);
}

// MeshNormals { DWORD nNormals; Vector normals[]; DWORD nFaceNormals; MeshFace faceNormals[]; }
void Reader::read_mesh_normals(Open& o, const Open& parent) {
  o.a = parent.a;
  Mesh& mesh = doc_.meshes[o.a];
  MeshNormals n;
  n.loc = o.loc;
  std::uint32_t count = 0, nfaces = 0;
  bool ok = dword(count);
  if (ok) {
    n.normals.reserve(cap(count, 3));
    for (std::uint32_t i = 0; ok && i < count; ++i) {
      Vec3 v;
      if (!vec(&v.x, 3)) {
        short_read(o.loc, "normals", count, i);
        ok = false;
        break;
      }
      n.normals.push_back(v);
    }
  }
  if (ok && dword(nfaces)) faces(n.faces, nfaces, o.loc);
  else if (ok) error("x.syntax", peek().loc, "MeshNormals: expected the face count");
  if (mesh.has_normals) {
    warning("x.duplicate", o.loc, "second MeshNormals in a mesh; the first is kept");
    return;
  }
  mesh.normals = std::move(n);
  mesh.has_normals = true;
}

// MeshTextureCoords { DWORD nTextureCoords; Coords2d textureCoords[]; }
void Reader::read_texture_coords(Open& o, const Open& parent) {
  o.a = parent.a;
  std::vector<Vec2> uv;
  std::uint32_t count = 0;
  if (dword(count)) {
    uv.reserve(cap(count, 2));
    for (std::uint32_t i = 0; i < count; ++i) {
      Vec2 v;
      if (!vec(&v.x, 2)) {
        short_read(o.loc, "texture coordinates", count, i);
        break;
      }
      uv.push_back(v);
    }
  }
  doc_.meshes[o.a].texcoords.push_back(std::move(uv));
}

// MeshVertexColors { DWORD nVertexColors; IndexedColor vertexColors[]; }
void Reader::read_vertex_colors(Open& o, const Open& parent) {
  o.a = parent.a;
  std::uint32_t count = 0;
  if (!dword(count)) return;
  auto& colors = doc_.meshes[o.a].colors;
  colors.reserve(colors.size() + cap(count, 5));
  for (std::uint32_t i = 0; i < count; ++i) {
    IndexedColor c;
    if (!dword(c.index) || !vec(&c.color.x, 4)) return short_read(o.loc, "vertex colours", count, i);
    colors.push_back(c);
  }
}

// MeshMaterialList { DWORD nMaterials; DWORD nFaceIndexes; DWORD faceIndexes[]; [Material | {ref}]* }
void Reader::read_material_list(Open& o, const Open& parent) {
  o.a = parent.a;
  Mesh& mesh = doc_.meshes[o.a];
  if (mesh.has_material_list) {
    warning("x.duplicate", o.loc, "second MeshMaterialList in a mesh; it replaces the first");
    mesh.material_list = MeshMaterialList{};
  }
  mesh.has_material_list = true;
  MeshMaterialList& l = mesh.material_list;
  l.loc = o.loc;
  std::uint32_t count = 0;
  if (!dword(l.declared_materials) || !dword(count)) {
    error("x.syntax", peek().loc, "MeshMaterialList: expected the material and face counts");
    return;
  }
  l.face_materials.reserve(cap(count, 1));
  if (!dwords(l.face_materials, count))
    return short_read(o.loc, "face indexes", count, l.face_materials.size());
}

// Material [name] { ColorRGBA faceColor; FLOAT power; ColorRGB specular; ColorRGB emissive; ... }
void Reader::read_material(Open& o, const Open& parent) {
  Material m;
  m.name = std::move(name_);
  m.loc = o.loc;
  if (parent.kind == Kind::kMeshMaterialList) {
    auto& entries = doc_.meshes[parent.a].material_list.entries;
    o.a = parent.a;
    o.b = static_cast<std::int32_t>(entries.size());
    entries.emplace_back();
    entries.back().material = std::move(m);
  } else {
    o.a = static_cast<std::int32_t>(doc_.materials.size());
    doc_.materials.push_back(std::move(m));
  }
  Material* mat = material_of(o);
  float f[11];
  for (int i = 0; i < 11; ++i) {
    if (!real(f[i])) {
      error("x.count-mismatch", peek().loc, fmt::format("Material needs 11 numbers, {} read", i));
      return;
    }
  }
  mat->face_color = Vec4(f[0], f[1], f[2], f[3]);
  mat->power = f[4];
  mat->specular = Vec3(f[5], f[6], f[7]);
  mat->emissive = Vec3(f[8], f[9], f[10]);
}

// TextureFilename { STRING filename; }
void Reader::read_texture_filename(Open& o, const Open& parent) {
  o.a = parent.a;
  o.b = parent.b;
  std::string s;
  if (!string(s)) {
    error("x.syntax", peek().loc, "TextureFilename: expected a string");
    return;
  }
  material_of(o)->texture_filenames.push_back(std::move(s));
}

// EffectInstance { STRING effectFilename; [EffectParam*] }
void Reader::read_effect_instance(Open& o, const Open& parent) {
  o.a = parent.a;
  o.b = parent.b;
  EffectInstance e;
  e.loc = o.loc;
  if (!string(e.effect_filename)) error("x.syntax", peek().loc, "EffectInstance: expected a string");
  material_of(o)->effects.push_back(std::move(e));
}

// EffectParamString { STRING name; STRING value; }
// EffectParamDWord { STRING name; DWORD value; }
// EffectParamFloats { STRING name; DWORD nFloats; FLOAT floats[]; }
void Reader::read_effect_param(Open& o, const Open& parent) {
  o.a = parent.a;
  o.b = parent.b;
  EffectParam p;
  p.loc = o.loc;
  bool ok = string(p.name);
  if (o.kind == Kind::kEffectParamString) {
    p.kind = EffectParam::Kind::kString;
    ok = ok && string(p.string_value);
  } else if (o.kind == Kind::kEffectParamDWord) {
    p.kind = EffectParam::Kind::kDWord;
    ok = ok && dword(p.dword_value);
  } else {
    p.kind = EffectParam::Kind::kFloats;
    std::uint32_t count = 0;
    ok = ok && dword(count);
    if (ok) {
      p.floats.reserve(cap(count, 1));
      if (!reals(p.floats, count)) short_read(o.loc, "floats", count, p.floats.size());
    }
  }
  if (!ok) error("x.syntax", peek().loc, fmt::format("{}: incomplete", kind_name(o.kind)));
  material_of(o)->effects.back().params.push_back(std::move(p));
}

// DeclData { DWORD nElements; VertexElement Elements[]; DWORD nDWords; DWORD data[]; }
void Reader::read_decl_data(Open& o, const Open& parent) {
  o.a = parent.a;
  DeclData dd;
  dd.loc = o.loc;
  std::uint32_t count = 0;
  bool ok = dword(count);
  if (ok) dd.elements.reserve(cap(count, 4));
  for (std::uint32_t i = 0; ok && i < count; ++i) {
    VertexElement e;
    if (!dword(e.type) || !dword(e.method) || !dword(e.usage) || !dword(e.usage_index)) {
      short_read(o.loc, "elements", count, i);
      ok = false;
    } else {
      dd.elements.push_back(e);
    }
  }
  if (ok && dword(count)) {
    dd.data.reserve(cap(count, 1));
    if (!dwords(dd.data, count)) short_read(o.loc, "DWORDs", count, dd.data.size());
  }
  doc_.meshes[o.a].decl_data.push_back(std::move(dd));
}

// FVFData { DWORD dwFVF; DWORD nDWords; DWORD data[]; }
void Reader::read_fvf_data(Open& o, const Open& parent) {
  o.a = parent.a;
  FvfData f;
  f.loc = o.loc;
  std::uint32_t count = 0;
  if (dword(f.fvf) && dword(count)) {
    f.data.reserve(cap(count, 1));
    if (!dwords(f.data, count)) short_read(o.loc, "DWORDs", count, f.data.size());
  }
  doc_.meshes[o.a].fvf_data.push_back(std::move(f));
}

// XSkinMeshHeader { WORD maxPerVertex; WORD maxPerFace; WORD nBones; }
void Reader::read_skin_header(Open& o, const Open& parent) {
  o.a = parent.a;
  Mesh& mesh = doc_.meshes[o.a];
  SkinMeshHeader h;
  h.loc = o.loc;
  if (!dword(h.max_weights_per_vertex) || !dword(h.max_weights_per_face) || !dword(h.bones))
    error("x.count-mismatch", peek().loc, "XSkinMeshHeader needs 3 numbers");
  mesh.skin_header = h;
  mesh.has_skin_header = true;
}

// SkinWeights { STRING bone; DWORD n; DWORD vertexIndices[n]; FLOAT weights[n]; Matrix4x4 offset; }
void Reader::read_skin_weights(Open& o, const Open& parent) {
  o.a = parent.a;
  auto& list = doc_.meshes[o.a].skin_weights;
  list.emplace_back();
  SkinWeights& s = list.back();
  s.loc = o.loc;
  if (!string(s.bone)) {
    error("x.syntax", peek().loc, "SkinWeights: expected the bone name");
    return;
  }
  if (!dword(s.declared_weights)) {
    error("x.syntax", peek().loc, "SkinWeights: expected the weight count");
    return;
  }
  s.vertex_indices.reserve(cap(s.declared_weights, 2));
  if (!dwords(s.vertex_indices, s.declared_weights))
    return short_read(o.loc, "vertex indices", s.declared_weights, s.vertex_indices.size());
  s.weights.reserve(s.vertex_indices.size());
  if (!reals(s.weights, s.declared_weights))
    return short_read(o.loc, "weights", s.declared_weights, s.weights.size());
  if (!matrix(s.offset)) {
    error("x.count-mismatch", peek().loc, "SkinWeights: the offset matrix needs 16 numbers");
    return;
  }
  s.has_offset = true;
}

// AnimTicksPerSecond { DWORD AnimTicksPerSecond; }
void Reader::read_ticks_per_second(Open& o) {
  std::uint32_t v = 0;
  if (!dword(v)) {
    error("x.syntax", peek().loc, "AnimTicksPerSecond: expected a number");
    return;
  }
  if (v == 0) {
    warning("x.ticks", o.loc, "AnimTicksPerSecond is 0; 4800 used");
    v = 4800;
  }
  doc_.ticks_per_second = v;
  doc_.has_ticks_per_second = true;
}

// AnimationSet [name] { [Animation]* }
void Reader::read_animation_set(Open& o) {
  AnimationSet s;
  s.name = std::move(name_);
  s.loc = o.loc;
  o.a = static_cast<std::int32_t>(doc_.animation_sets.size());
  doc_.animation_sets.push_back(std::move(s));
}

// Animation [name] { [{FrameName}] [AnimationKey]* [AnimationOptions] }
void Reader::read_animation(Open& o, const Open& parent) {
  if (parent.kind == Kind::kAnimationSet) {
    o.a = parent.a;
  } else {
    if (implicit_set_ < 0) {
      warning("x.loose-animation", o.loc, "Animation outside an AnimationSet; collected in an unnamed set");
      implicit_set_ = static_cast<std::int32_t>(doc_.animation_sets.size());
      AnimationSet s;
      s.implicit = true;
      s.loc = o.loc;
      doc_.animation_sets.push_back(std::move(s));
    }
    o.a = implicit_set_;
  }
  auto& anims = doc_.animation_sets[o.a].animations;
  o.b = static_cast<std::int32_t>(anims.size());
  Animation an;
  an.name = std::move(name_);
  an.loc = o.loc;
  anims.push_back(std::move(an));
}

// AnimationKey { DWORD keyType; DWORD nKeys; TimedFloatKeys keys[]; } keys = { DWORD time; DWORD n; FLOAT v[n]; }
void Reader::read_animation_key(Open& o, const Open& parent) {
  o.a = parent.a;
  o.b = parent.b;
  AnimationKey k;
  k.loc = o.loc;
  if (!dword(k.type) || !dword(k.declared_keys)) {
    error("x.syntax", peek().loc, "AnimationKey: expected the key type and count");
    return;
  }
  const std::uint32_t stride = key_stride(k.type);
  if (stride == 0) warning("x.key-type", o.loc, fmt::format("AnimationKey type {} is not 0-4; its keys are ignored", k.type));
  k.ticks.reserve(cap(k.declared_keys, 2 + stride));
  k.values.reserve(k.ticks.capacity() * stride);
  bool warned = false;
  for (std::uint32_t i = 0; i < k.declared_keys; ++i) {
    std::uint32_t tick = 0, n = 0;
    // Where this key starts, worked out only if a diagnostic needs it.
    const bool peeked = has_peek_;
    const Location peek_at = peeked ? peek_.loc : Location{};
    const Lexer::Mark mark = lex_.mark();
    auto key_loc = [&] { return peeked ? peek_at : lex_.next_loc_from(mark); };
    if (!dword(tick) || !dword(n)) {
      short_read(o.loc, "keys", k.declared_keys, i);
      break;
    }
    if (n > lex_.bytes_left()) {
      error("x.count-mismatch", key_loc(),
            fmt::format("key {} claims {} values, more than the file holds", i, n));
      break;
    }
    std::array<float, 16> v{};
    bool ok = true;
    std::uint32_t j =
        has_peek_ ? 0 : static_cast<std::uint32_t>(lex_.fast_reals(v.data(), std::min<std::uint32_t>(n, 16)));
    for (; j < n; ++j) {
      float f;
      if (!real(f)) {
        ok = false;
        break;
      }
      if (j < v.size()) v[j] = f;
    }
    if (!ok) {
      short_read(o.loc, "keys", k.declared_keys, i);
      break;
    }
    if (stride == 0) continue;
    if (n != stride) {
      if (!warned)
        error("x.key-values", key_loc(),
              fmt::format("key {} of type {} has {} values, {} expected; such keys are dropped", i, k.type, n,
                          stride));
      warned = true;
      continue;
    }
    k.ticks.push_back(tick);
    k.values.insert(k.values.end(), v.begin(), v.begin() + stride);
  }
  doc_.animation_sets[o.a].animations[o.b].keys.push_back(std::move(k));
}

// AnimationOptions { DWORD openclosed; DWORD positionquality; }
void Reader::read_animation_options(Open& o, const Open& parent) {
  o.a = parent.a;
  o.b = parent.b;
  Animation& an = doc_.animation_sets[o.a].animations[o.b];
  if (!dword(an.open_closed) || !dword(an.position_quality))
    error("x.count-mismatch", peek().loc, "AnimationOptions needs 2 numbers");
  an.has_options = true;
}

// Header { WORD major; WORD minor; DWORD flags; }
void Reader::read_header() {
  if (!dword(doc_.header_major) || !dword(doc_.header_minor) || !dword(doc_.header_flags))
    error("x.count-mismatch", peek().loc, "Header needs 3 numbers");
  doc_.has_header_object = true;
}

int digits(std::string_view s) {
  int v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

std::uint32_t le32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
std::uint16_t le16(const char* p) {
  std::uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}

}  // namespace

bool looks_like_x(std::string_view bytes) {
  if (bytes.size() < 16 || bytes.substr(0, 4) != "xof ") return false;
  const std::string_view f = bytes.substr(8, 4);
  return digits(bytes.substr(4, 4)) >= 0 && (f == "txt " || f == "bin " || f == "tzip" || f == "bzip");
}

constexpr std::uint64_t kInflateFloor = 64u << 20;
constexpr std::uint64_t kInflateRatio = 32;

bool inflate_mszip(std::string_view body, std::string& out, Diagnostics& diags) {
  out.clear();
  if (body.size() < 4) {
    diags.report_at_byte(Severity::kError, "x.inflate", 16, "compressed file ends before its size field");
    return false;
  }
  const std::uint32_t total = le32(body.data());
  // Never more than the file declares, nor more than a budget proportional to
  // the compressed bytes (real files inflate 3.6x to 13x): the rest is a bomb.
  const std::uint64_t limit =
      std::min<std::uint64_t>(total >= 16 ? total - 16u : 0u, kInflateFloor + kInflateRatio * body.size());
  z_stream zs{};
  if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) {
    diags.report_at_byte(Severity::kError, "x.inflate", 16, "zlib could not be initialised");
    return false;
  }
  // One allocation for what the chunk headers promise (within the limit), so
  // growing the output never holds two copies of it.
  std::uint64_t promised = 0;
  for (std::size_t at = 4; body.size() - at >= 4 && promised < limit;) {
    promised += le16(body.data() + at);
    at += 4 + std::size_t{le16(body.data() + at + 2)};
    if (at > body.size()) break;
  }
  out.reserve(static_cast<std::size_t>(std::min(promised, limit)));
  std::vector<unsigned char> chunk(65536);
  std::size_t pos = 4, prev_start = 0, prev_len = 0;
  bool ok = true;
  int index = 0;
  while (pos < body.size()) {
    const auto at = static_cast<std::int64_t>(16 + pos);
    if (body.size() - pos < 4) {
      diags.report_at_byte(Severity::kError, "x.inflate", at, "truncated chunk header");
      ok = false;
      break;
    }
    const std::uint16_t raw_size = le16(body.data() + pos);
    const std::uint16_t packed = le16(body.data() + pos + 2);
    pos += 4;
    if (packed < 2 || body.size() - pos < packed || body[pos] != 'C' || body[pos + 1] != 'K') {
      diags.report_at_byte(Severity::kError, "x.inflate", at,
                           fmt::format("chunk {}: bad size or missing 'CK' signature", index));
      ok = false;
      break;
    }
    if (out.size() + raw_size > limit) {
      diags.report_at_byte(Severity::kError, "x.inflate-size", at,
                           fmt::format("chunk {} would inflate past {} bytes (the declared size {} less the header, "
                                       "at most 64 MiB + {} x the compressed size); the rest is dropped",
                                       index, limit, total, kInflateRatio));
      ok = false;
      break;
    }
    inflateReset(&zs);
    // Each chunk continues the previous one: its output is the dictionary.
    if (index > 0 && prev_len > 0)
      inflateSetDictionary(&zs, reinterpret_cast<const Bytef*>(out.data() + prev_start), static_cast<uInt>(prev_len));
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(body.data() + pos + 2));
    zs.avail_in = packed - 2u;
    zs.next_out = chunk.data();
    zs.avail_out = raw_size;
    const int r = inflate(&zs, Z_FINISH);
    const std::size_t produced = raw_size - zs.avail_out;
    pos += packed;
    if ((r != Z_STREAM_END && r != Z_OK && r != Z_BUF_ERROR) || produced != raw_size) {
      diags.report_at_byte(Severity::kError, "x.inflate", at,
                           fmt::format("chunk {} inflates to {} bytes, its header says {}{}", index, produced, raw_size,
                                       zs.msg ? fmt::format(" ({})", zs.msg) : std::string()));
      out.append(reinterpret_cast<const char*>(chunk.data()), produced);
      ok = false;
      break;
    }
    prev_start = out.size();
    prev_len = produced;
    out.append(reinterpret_cast<const char*>(chunk.data()), produced);
    ++index;
  }
  inflateEnd(&zs);
  // Fewer bytes than declared means lost chunks (a truncated file): an error.
  if (ok && static_cast<std::uint64_t>(total) != out.size() + 16)
    diags.report_at_byte(Severity::kError, "x.inflate-size", 16,
                         fmt::format("compressed file declares {} bytes, {} inflated (+16 header)", total, out.size()));
  return ok;
}

Document parse(std::string_view bytes, Diagnostics& diags) {
  Document doc;
  if (bytes.size() < 16 || bytes.substr(0, 4) != "xof ") {
    diags.error("x.header", SourceLoc{1, 1}, bytes.empty() ? "empty file" : "missing 'xof ' header");
    return doc;
  }
  const int major = digits(bytes.substr(4, 2)), minor = digits(bytes.substr(6, 2));
  const std::string_view fmt_tag = bytes.substr(8, 4), fsize = bytes.substr(12, 4);
  if (fmt_tag == "txt ") doc.header.encoding = Encoding::kText;
  else if (fmt_tag == "bin ") doc.header.encoding = Encoding::kBinary;
  else if (fmt_tag == "tzip") doc.header.encoding = Encoding::kTextZip;
  else if (fmt_tag == "bzip") doc.header.encoding = Encoding::kBinaryZip;
  else {
    diags.error("x.header", SourceLoc{1, 9}, fmt::format("unknown format '{}'", printable(fmt_tag)));
    return doc;
  }
  if (major < 0 || minor < 0) diags.warning("x.header", SourceLoc{1, 5}, "malformed version number");
  doc.header.major = std::max(major, 0);
  doc.header.minor = std::max(minor, 0);
  if (doc.header.major != 3 || (doc.header.minor != 2 && doc.header.minor != 3))
    diags.warning("x.header", SourceLoc{1, 5}, fmt::format("version {:02}{:02} (expected 0302 or 0303); read anyway",
                                                           doc.header.major, doc.header.minor));
  if (fsize == "0064") doc.header.float_bits = 64;
  else if (fsize != "0032") diags.warning("x.header", SourceLoc{1, 13}, "float size is neither 0032 nor 0064; 32 assumed");

  std::string inflated;
  std::string_view body;
  std::size_t start = 16;
  std::int64_t base = 16;
  if (doc.header.encoding == Encoding::kTextZip || doc.header.encoding == Encoding::kBinaryZip) {
    inflate_mszip(bytes.substr(16), inflated, diags);
    doc.decompressed_bytes = inflated.size();
    body = inflated;
    start = 0;
    base = 0;
  } else {
    body = bytes;
  }
  const bool binary = doc.header.encoding == Encoding::kBinary || doc.header.encoding == Encoding::kBinaryZip;
  if (binary && start == 16) {
    body = bytes.substr(16);
    start = 0;
  }
  Lexer lex(body, start, binary, doc.header.float_bits, base, diags);
  Reader reader(lex, diags, doc);
  reader.run();
  return doc;
}

}  // namespace asekit::x
