#include "asekit/ase/parser.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "asekit/core/text.h"
#include "keywords.h"
#include "lexer.h"
#include "number.h"

namespace asekit::ase {

const char* to_string(MapKind k) {
  switch (k) {
    case MapKind::kDiffuse: return "diffuse";
    case MapKind::kAmbient: return "ambient";
    case MapKind::kSpecular: return "specular";
    case MapKind::kShine: return "shine";
    case MapKind::kShineStrength: return "shinestrength";
    case MapKind::kSelfIllum: return "selfillum";
    case MapKind::kOpacity: return "opacity";
    case MapKind::kFilterColor: return "filtercolor";
    case MapKind::kBump: return "bump";
    case MapKind::kReflect: return "reflect";
    case MapKind::kRefract: return "refract";
    case MapKind::kGeneric: return "generic";
  }
  return "unknown";
}

namespace {

using detail::keyword_name;
using detail::Kw;
using detail::Lexer;
using detail::LineCursor;
using detail::Token;
using detail::TokenKind;

// Deeper material / map nesting than this is reported and skipped, so that the
// recursion of those (naturally recursive) grammars stays bounded.
constexpr int kMaxRecursion = 32;
constexpr std::size_t kProgressStep = 1u << 20;

// The fewest bytes one entry of a list can take ("*MESH_VERTEX 0 0 0 0\n" is 21);
// a declared count is only trusted up to bytes_left / this.
constexpr std::size_t kMinVertexBytes = 20;
constexpr std::size_t kMinFaceBytes = 30;
constexpr std::size_t kMinIndexFaceBytes = 18;
constexpr std::size_t kMinNormalBytes = 24;
constexpr std::size_t kMinBlockBytes = 8;

std::string quoted(std::string_view s) {
  std::string out = "'";
  out += printable(s.substr(0, 64));
  if (s.size() > 64) out += "...";
  out += "'";
  return out;
}

std::string kw_text(const Token& t) { return "*" + printable(t.text.substr(0, 64)); }

// MSVC writes non-finite numbers as 1.#QNAN, -1.#IND, 1.#INF.
bool parse_msvc_nonfinite(const char* p, const char* e, bool negative, float& v) {
  if (p == e || *p != '#') return false;
  const std::string_view rest(p + 1, static_cast<std::size_t>(e - p - 1));
  if (rest.starts_with("INF")) {
    v = negative ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  } else if (rest.starts_with("QNAN") || rest.starts_with("SNAN") || rest.starts_with("IND")) {
    v = std::numeric_limits<float>::quiet_NaN();
  } else {
    return false;
  }
  return true;
}

bool parse_float(std::string_view s, float& v) {
  if (parse_fixed_point_fast(s, v)) return true;
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc() && p == e) return true;
  if (ec == std::errc()) return parse_msvc_nonfinite(p, e, b != e && *b == '-', v);
  if (ec == std::errc::result_out_of_range) {
    double d = 0;
    auto [p2, ec2] = std::from_chars(b, e, d);
    if (p2 != e) return false;
    if (ec2 == std::errc::result_out_of_range) {
      // Beyond double too: a negative exponent underflows to 0, anything else overflows.
      const std::string_view t(b, static_cast<std::size_t>(e - b));
      const bool tiny = t.find("e-") != std::string_view::npos || t.find("E-") != std::string_view::npos;
      d = tiny ? 0.0 : std::numeric_limits<double>::infinity();
      if (*b == '-') d = -d;
    } else if (ec2 != std::errc()) {
      return false;
    }
    if (d > static_cast<double>(std::numeric_limits<float>::max())) {
      v = std::numeric_limits<float>::infinity();
    } else if (d < -static_cast<double>(std::numeric_limits<float>::max())) {
      v = -std::numeric_limits<float>::infinity();
    } else {
      v = static_cast<float>(d);
    }
    return true;
  }
  return false;
}

// "A:", "AB:", "A:0": a letter first and a ':' within the first three bytes.
bool looks_like_label(std::string_view s) {
  if (s.empty() || s[0] < 'A' || s[0] > 'Z') return false;
  return s.substr(0, 3).find(':') != std::string_view::npos;
}

bool parse_i64(std::string_view s, std::int64_t& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  // The common case, without from_chars' generality.
  std::int64_t x = 0;
  if (const char* q = b; scan_int(q, e, x) && q == e) {
    v = x;
    return true;
  }
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc() && p == e) return true;
  // Some writers print integers as floats ("1.0000").
  float f = 0;
  if (!parse_float(s, f) || !std::isfinite(f) || std::fabs(f) > 9.0e18f) return false;
  v = static_cast<std::int64_t>(f);
  return true;
}

class Parser {
 public:
  Parser(const DecodedText& decoded, Diagnostics& diags, const ParseOptions& options,
         void (*on_progress)(void*, std::size_t), void* user, std::size_t progress_base)
      : lex_(decoded.text, &decoded),
        diags_(diags),
        options_(options),
        on_progress_(on_progress),
        user_(user),
        progress_base_(progress_base) {}

  Document run();

 private:
  // ---- diagnostics -------------------------------------------------------
  SourceLoc loc(const Token& t) const { return lex_.loc(t); }
  void error(std::string_view code, const Token& t, std::string msg) { diags_.error(code, loc(t), std::move(msg)); }
  void warning(std::string_view code, const Token& t, std::string msg) {
    diags_.warning(code, loc(t), std::move(msg));
  }

  // ---- argument helpers --------------------------------------------------
  bool has_arg() {
    const Token& t = lex_.peek();
    return !t.newline_before && (t.kind == TokenKind::kWord || t.kind == TokenKind::kString);
  }
  void skip_args() {
    while (has_arg()) lex_.next();
  }
  std::size_t bytes_left() const { return lex_.size() - std::min(lex_.offset(), lex_.size()); }
  std::size_t cap(std::int64_t declared, std::size_t min_bytes) const {
    if (declared <= 0) return 0;
    std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(declared), bytes_left() / min_bytes);
    if (options_.max_list_entries != 0) n = std::min(n, options_.max_list_entries);
    return n;
  }
  // True while a list may take one more entry (ParseOptions::max_list_entries).
  bool room(std::size_t size, const Token& kw) {
    if (options_.max_list_entries == 0 || size < options_.max_list_entries) return true;
    if (!limit_reported_) {
      limit_reported_ = true;
      warning("ase.list-limit", kw, "list longer than max_list_entries; further entries ignored");
    }
    return false;
  }

  bool number_token(const Token& t, float& v) {
    if (!parse_float(t.text, v)) {
      error("ase.syntax", t, quoted(t.text) + " is not a number");
      return false;
    }
    if (!std::isfinite(v)) warning("ase.non-finite", t, quoted(t.text) + " is not a finite number (kept)");
    return true;
  }
  bool number_token(const Token& t, std::int64_t& v) {
    if (!parse_i64(t.text, v)) {
      error("ase.syntax", t, quoted(t.text) + " is not an integer");
      return false;
    }
    return true;
  }
  // Like room(), for the fast paths: false (and nothing reported) when the
  // list is full, so that the token path reports it.
  bool fits(std::size_t size) const { return options_.max_list_entries == 0 || size < options_.max_list_entries; }
  SourceLoc loc(const LineCursor& c) const { return lex_.loc_at(c.line(), c.line_start(), c.keyword_offset()); }
  bool missing(const Token& kw, const char* what) {
    error("ase.syntax", kw, kw_text(kw) + ": expected " + what);
    return false;
  }

  bool read_float(const Token& kw, float& v) {
    if (!has_arg()) return missing(kw, "a number");
    return number_token(lex_.next(), v);
  }
  bool read_i64(const Token& kw, std::int64_t& v) {
    if (!has_arg()) return missing(kw, "an integer");
    return number_token(lex_.next(), v);
  }
  bool read_int(const Token& kw, int& v) {
    std::int64_t x = 0;
    if (!read_i64(kw, x)) return false;
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
      error("ase.syntax", kw, kw_text(kw) + ": integer out of range");
      return false;
    }
    v = static_cast<int>(x);
    return true;
  }
  // An index as written on list entries ("12" or "12:").
  bool read_index(const Token& kw, std::uint32_t& v) {
    if (!has_arg()) return missing(kw, "an index");
    const Token t = lex_.next();
    std::string_view s = t.text;
    if (!s.empty() && s.back() == ':') s.remove_suffix(1);
    std::int64_t x = 0;
    if (!parse_i64(s, x) || x < 0 || x > std::numeric_limits<std::uint32_t>::max()) {
      error("ase.syntax", t, quoted(t.text) + " is not a valid index");
      return false;
    }
    v = static_cast<std::uint32_t>(x);
    return true;
  }
  bool read_vec3(const Token& kw, Vec3& v) {
    Vec3 r;
    if (!read_float(kw, r.x) || !read_float(kw, r.y) || !read_float(kw, r.z)) return false;
    v = r;
    return true;
  }
  bool read_int3(const Token& kw, int (&v)[3]) {
    int r[3];
    if (!read_int(kw, r[0]) || !read_int(kw, r[1]) || !read_int(kw, r[2])) return false;
    std::copy(r, r + 3, v);
    return true;
  }
  // A string argument: quoted, or a bare word (CAMERA_TYPE Target).
  bool read_string(const Token& kw, std::string& out) {
    if (!has_arg()) return missing(kw, "a string");
    const Token t = lex_.next();
    if (t.unterminated) error("ase.unterminated-string", t, "string has no closing quote on its line");
    out.assign(t.text);
    return true;
  }
  // A flag keyword: present = true, or an explicit 0/1 after it.
  void read_flag(bool& flag) {
    flag = true;
    if (has_arg()) {
      std::int64_t x = 0;
      if (parse_i64(lex_.peek().text, x)) {
        lex_.next();
        flag = x != 0;
      }
    }
  }
  void read_bool(const Token& kw, bool& flag) {
    int x = 0;
    if (read_int(kw, x)) flag = x != 0;
  }

  // ---- blocks ------------------------------------------------------------
  // After a block keyword and its arguments: consumes the '{'.
  bool open_block(const Token& kw) {
    skip_args();
    if (lex_.peek().kind == TokenKind::kOpen) {
      lex_.next();
      return true;
    }
    error("ase.syntax", kw, kw_text(kw) + ": expected '{'");
    return false;
  }

  void unbalanced(const Token& open) {
    if (eof_reported_) return;
    eof_reported_ = true;
    error("ase.unbalanced", open,
          (open.kind == TokenKind::kKeyword ? kw_text(open) + " block" : std::string("block")) +
              " is not closed before the end of the file");
  }

  // Skips a block whose '{' was just consumed, to its matching '}', iteratively.
  void skip_block(const Token& open) {
    std::size_t depth = 1;
    for (;;) {
      const Token t = lex_.next();
      if (t.kind == TokenKind::kEnd) {
        unbalanced(open);
        return;
      }
      if (t.kind == TokenKind::kOpen) {
        ++depth;
      } else if (t.kind == TokenKind::kClose) {
        if (--depth == 0) return;
      }
    }
  }

  void unknown(const Token& kw) {
    warning("ase.unknown-keyword", kw, "unknown keyword " + kw_text(kw) + " skipped");
    Unknown u;
    u.keyword.assign(kw.text);
    u.loc = loc(kw);
    skip_args();
    if (lex_.peek().kind == TokenKind::kOpen) {
      lex_.next();
      u.is_block = true;
      doc_.unknown.push_back(std::move(u));
      skip_block(kw);
    } else {
      doc_.unknown.push_back(std::move(u));
    }
  }

  static bool is_top_level(Kw k) {
    switch (k) {
      case Kw::ASCIIEXPORT:
      case Kw::SCENE:
      case Kw::MATERIAL_LIST:
      case Kw::GEOMOBJECT:
      case Kw::HELPEROBJECT:
      case Kw::SHAPEOBJECT:
      case Kw::CAMERAOBJECT:
      case Kw::LIGHTOBJECT:
      case Kw::GROUP: return true;
      default: return false;
    }
  }

  void progress() {
    if (on_progress_ != nullptr && lex_.offset() >= next_progress_) {
      next_progress_ = lex_.offset() + kProgressStep;
      on_progress_(user_, progress_base_ + lex_.offset());
    }
  }

  // The body of a block whose '{' was consumed: calls `on(kw_token, kw)` for each
  // keyword (returning false for keywords it does not know), skips what is left
  // of each keyword's line, and returns the closing '}' (kEnd when the file ends).
  // A top-level keyword inside a block means a '}' is missing (Blender's v2.51
  // exporter leaves a MATERIAL open): every open block is closed there, with a
  // warning, and the keyword is read again at top level.
  template <class F>
  Token body(const Token& open, F&& on) {
    return body(open, [](LineCursor&) { return false; }, on);
  }

  // body() for a list of fixed-shape entries: before each entry, `fast(cursor)`
  // may read a whole entry line straight from the bytes (LineCursor) and store
  // it, or return false having stored nothing; then the entry goes through `on`
  // as usual. After a few misses in a row the list is in some other dialect, and
  // the fast path is not tried again in it.
  template <class Fast, class F>
  Token body(const Token& open, Fast&& fast, F&& on) {
    constexpr int kMaxMisses = 4;
    int misses = 0;
    for (;;) {
      if (unwinding_) return Token{};
      if (misses < kMaxMisses) {
        lex_.unpeek();
        LineCursor c(lex_);
        if (fast(c)) {
          lex_.commit(c);
          misses = 0;
          progress();
          continue;
        }
        ++misses;
      }
      const Token t = lex_.next();
      switch (t.kind) {
        case TokenKind::kKeyword: {
          const Kw k = t.keyword;
          if (is_top_level(k)) {
            warning("ase.missing-brace", t,
                    kw_text(t) + " inside " + kw_text(open) + ": missing '}' assumed before it");
            unwinding_ = true;
            resume_ = t;
            return Token{};
          }
          if (k == Kw::kUnknown || !on(t, k)) {
            unknown(t);
          } else if (!unwinding_) {
            skip_args();
          }
          progress();
          break;
        }
        case TokenKind::kClose:
          return t;
        case TokenKind::kEnd:
          unbalanced(open);
          return t;
        case TokenKind::kOpen:
          error("ase.syntax", t, "unexpected '{' (block without a keyword) skipped");
          skip_block(t);
          break;
        case TokenKind::kWord:
        case TokenKind::kString:
          if (t.newline_before) error("ase.syntax", t, "expected a keyword, found " + quoted(t.text));
          skip_args();
          break;
      }
    }
  }

  void count_check(const Token& close, std::size_t seen, bool declared_present, std::int64_t declared,
                   const char* list, const char* count_kw) {
    if (!declared_present || close.kind != TokenKind::kClose) return;
    if (static_cast<std::int64_t>(seen) == declared) return;
    error("ase.count-mismatch", close,
          std::string(list) + " has " + std::to_string(seen) + " entries but " + count_kw + " declares " +
              std::to_string(declared));
  }

  // ---- grammar -----------------------------------------------------------
  void parse_scene(const Token& kw);
  void parse_material_list(const Token& kw);
  void parse_material(const Token& kw, Material& m, int depth);
  void parse_map(const Token& kw, Map& m, int depth);
  void parse_object(const Token& kw, ObjectKind kind);
  bool parse_object_value(const Token& t, Kw k, Object& o);
  bool parse_object_block(const Token& t, Kw k, Object& o);
  bool parse_camera_light(const Token& t, Kw k, Object& o);
  void parse_node_tm(const Token& kw, NodeTm& tm);
  void parse_mesh(const Token& kw, Mesh& mesh);
  void parse_vertex_list(const Token& kw, Mesh& mesh);
  void parse_face_list(const Token& kw, Mesh& mesh);
  bool parse_face(const Token& kw, Face& f);
  static bool fast_face(LineCursor& c, Face& f);
  void parse_smoothing(const Token& kw, Face* f);
  void parse_tvert_list(const Token& kw, MapChannel& ch, bool has_declared);
  void parse_index_faces(const Token& kw, std::vector<IndexFace>& out, Kw entry, std::int64_t declared,
                         bool has_declared, const char* list, const char* count_kw);
  void parse_cvert_list(const Token& kw, Mesh& mesh, bool has_declared);
  void parse_normals(const Token& kw, Mesh& mesh);
  void parse_mapping_channel(const Token& kw, Mesh& mesh);
  void parse_mesh_animation(const Token& kw, Object& o);
  void parse_tm_animation(const Token& kw, TmAnimation& a);
  void parse_track(const Token& kw, Track& tr);
  void parse_camera_settings(const Token& kw, CameraSettings& s);
  void parse_light_settings(const Token& kw, LightSettings& s);
  void parse_shape_line(const Token& kw, ShapeLine& line);
  MapChannel& channel1(Mesh& mesh);

  Lexer lex_;
  Diagnostics& diags_;
  const ParseOptions& options_;
  void (*on_progress_)(void*, std::size_t);
  void* user_;
  std::size_t progress_base_;
  std::size_t next_progress_ = kProgressStep;
  bool eof_reported_ = false;
  bool unwinding_ = false;
  Token resume_;
  bool limit_reported_ = false;
  std::vector<std::string> groups_;
  Document doc_;
};

std::optional<MapKind> map_kind(Kw k) {
  switch (k) {
    case Kw::MAP_DIFFUSE: return MapKind::kDiffuse;
    case Kw::MAP_AMBIENT: return MapKind::kAmbient;
    case Kw::MAP_SPECULAR: return MapKind::kSpecular;
    case Kw::MAP_SHINE: return MapKind::kShine;
    case Kw::MAP_SHINESTRENGTH: return MapKind::kShineStrength;
    case Kw::MAP_SELFILLUM: return MapKind::kSelfIllum;
    case Kw::MAP_OPACITY: return MapKind::kOpacity;
    case Kw::MAP_FILTERCOLOR: return MapKind::kFilterColor;
    case Kw::MAP_BUMP: return MapKind::kBump;
    case Kw::MAP_REFLECT: return MapKind::kReflect;
    case Kw::MAP_REFRACT: return MapKind::kRefract;
    case Kw::MAP_GENERIC: return MapKind::kGeneric;
    default: return std::nullopt;
  }
}

// Top level: *3DSMAX_ASCIIEXPORT v | *COMMENT "s" | *SCENE {} | *MATERIAL_LIST {}
//            | *GEOMOBJECT|HELPEROBJECT|SHAPEOBJECT|CAMERAOBJECT|LIGHTOBJECT {}
//            | *GROUP "name" { top-level items } — groups use an explicit stack.
Document Parser::run() {
  std::vector<Token> group_open;
  for (;;) {
    Token t;
    if (unwinding_) {
      unwinding_ = false;
      t = resume_;
    } else {
      t = lex_.next();
    }
    if (t.kind == TokenKind::kEnd) break;
    switch (t.kind) {
      case TokenKind::kClose:
        if (!groups_.empty()) {
          groups_.pop_back();
          group_open.pop_back();
        } else {
          error("ase.unbalanced", t, "unmatched '}' at top level ignored");
        }
        continue;
      case TokenKind::kOpen:
        error("ase.syntax", t, "unexpected '{' (block without a keyword) skipped");
        skip_block(t);
        continue;
      case TokenKind::kWord:
      case TokenKind::kString:
        if (t.newline_before || t.offset == 0) error("ase.syntax", t, "expected a keyword, found " + quoted(t.text));
        skip_args();
        continue;
      default:
        break;
    }
    const Kw k = t.keyword;
    switch (k) {
      case Kw::ASCIIEXPORT:
        if (read_int(t, doc_.version)) doc_.has_version = true;
        break;
      case Kw::COMMENT: {
        std::string c;
        if (read_string(t, c)) doc_.comments.push_back(std::move(c));
        break;
      }
      case Kw::SCENE: parse_scene(t); break;
      case Kw::MATERIAL_LIST: parse_material_list(t); break;
      case Kw::GEOMOBJECT: parse_object(t, ObjectKind::kGeom); break;
      case Kw::HELPEROBJECT: parse_object(t, ObjectKind::kHelper); break;
      case Kw::SHAPEOBJECT: parse_object(t, ObjectKind::kShape); break;
      case Kw::CAMERAOBJECT: parse_object(t, ObjectKind::kCamera); break;
      case Kw::LIGHTOBJECT: parse_object(t, ObjectKind::kLight); break;
      case Kw::GROUP: {
        std::string name;
        if (has_arg()) read_string(t, name);
        if (open_block(t)) {
          groups_.push_back(std::move(name));
          group_open.push_back(t);
        }
        break;
      }
      default: unknown(t); break;
    }
    if (!unwinding_) skip_args();
    progress();
  }
  if (!group_open.empty()) unbalanced(group_open.back());
  return std::move(doc_);
}

// *SCENE { *SCENE_FILENAME "s" *SCENE_FIRSTFRAME n *SCENE_LASTFRAME n *SCENE_FRAMESPEED n
//          *SCENE_TICKSPERFRAME n *SCENE_BACKGROUND_STATIC r g b *SCENE_AMBIENT_STATIC r g b }
void Parser::parse_scene(const Token& kw) {
  if (!open_block(kw)) return;
  SceneInfo& s = doc_.scene;
  doc_.has_scene = true;
  s.loc = loc(kw);
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::SCENE_FILENAME: read_string(t, s.filename); break;
      case Kw::SCENE_FIRSTFRAME: s.has_first_frame = read_int(t, s.first_frame) || s.has_first_frame; break;
      case Kw::SCENE_LASTFRAME: s.has_last_frame = read_int(t, s.last_frame) || s.has_last_frame; break;
      case Kw::SCENE_FRAMESPEED: s.has_frame_speed = read_int(t, s.frame_speed) || s.has_frame_speed; break;
      case Kw::SCENE_TICKSPERFRAME:
        s.has_ticks_per_frame = read_int(t, s.ticks_per_frame) || s.has_ticks_per_frame;
        break;
      case Kw::SCENE_BACKGROUND_STATIC: read_vec3(t, s.background); break;
      case Kw::SCENE_AMBIENT_STATIC: read_vec3(t, s.ambient); break;
      default: return false;
    }
    return true;
  });
}

// *MATERIAL_LIST { *MATERIAL_COUNT n  *MATERIAL i { ... } ... }
void Parser::parse_material_list(const Token& kw) {
  if (!open_block(kw)) return;
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::MATERIAL_COUNT: {
        int n = 0;
        if (read_int(t, n)) {
          doc_.declared_materials = n;
          doc_.materials.reserve(cap(n, kMinBlockBytes));
        }
        break;
      }
      case Kw::MATERIAL: {
        Material m;
        m.loc = loc(t);
        if (has_arg()) read_int(t, m.index);
        if (!open_block(t)) break;
        parse_material(t, m, 0);
        doc_.materials.push_back(std::move(m));
        break;
      }
      default: return false;
    }
    return true;
  });
}

// *MATERIAL i { *MATERIAL_NAME "s" *MATERIAL_CLASS "s" *MATERIAL_AMBIENT r g b ... *MAP_* { }
//               *NUMSUBMTLS n *SUBMATERIAL i { same grammar } }   ('{' already consumed)
void Parser::parse_material(const Token& kw, Material& m, int depth) {
  body(kw, [&](const Token& t, Kw k) {
    if (auto mk = map_kind(k)) {
      Map map;
      map.kind = *mk;
      map.loc = loc(t);
      if (!open_block(t)) return true;
      parse_map(t, map, depth + 1);
      m.maps.push_back(std::move(map));
      return true;
    }
    switch (k) {
      case Kw::MATERIAL_NAME: read_string(t, m.name); break;
      case Kw::MATERIAL_CLASS: read_string(t, m.material_class); break;
      case Kw::MATERIAL_AMBIENT: read_vec3(t, m.ambient); break;
      case Kw::MATERIAL_DIFFUSE: read_vec3(t, m.diffuse); break;
      case Kw::MATERIAL_SPECULAR: read_vec3(t, m.specular); break;
      case Kw::MATERIAL_SHINE: read_float(t, m.shine); break;
      case Kw::MATERIAL_SHINESTRENGTH: read_float(t, m.shine_strength); break;
      case Kw::MATERIAL_TRANSPARENCY: read_float(t, m.transparency); break;
      case Kw::MATERIAL_WIRESIZE: read_float(t, m.wire_size); break;
      case Kw::MATERIAL_SHADING: read_string(t, m.shading); break;
      case Kw::MATERIAL_XP_FALLOFF: read_float(t, m.xp_falloff); break;
      case Kw::MATERIAL_SELFILLUM: read_float(t, m.self_illum); break;
      case Kw::MATERIAL_FALLOFF: read_string(t, m.falloff); break;
      case Kw::MATERIAL_XP_TYPE: read_string(t, m.xp_type); break;
      case Kw::MATERIAL_TWOSIDED: read_flag(m.two_sided); break;
      case Kw::MATERIAL_SOFTEN: read_flag(m.soften); break;
      case Kw::MATERIAL_WIRE: read_flag(m.wire); break;
      case Kw::MATERIAL_WIREUNITS: read_flag(m.wire_units); break;
      case Kw::MATERIAL_FACEMAP: read_flag(m.face_map); break;
      case Kw::NUMSUBMTLS:
        if (read_int(t, m.declared_submaterials)) {
          m.has_numsubmtls = true;
          m.submaterials.reserve(cap(m.declared_submaterials, kMinBlockBytes));
        }
        break;
      case Kw::SUBMATERIAL: {
        Material sub;
        sub.loc = loc(t);
        if (has_arg()) read_int(t, sub.index);
        if (!open_block(t)) break;
        if (depth >= kMaxRecursion) {
          error("ase.too-deep", t, "sub-materials nested deeper than " + std::to_string(kMaxRecursion) + " skipped");
          skip_block(t);
          break;
        }
        parse_material(t, sub, depth + 1);
        m.submaterials.push_back(std::move(sub));
        break;
      }
      default: return false;
    }
    return true;
  });
}

// *MAP_xxx { *MAP_NAME "s" *MAP_CLASS "s" *MAP_SUBNO n *MAP_AMOUNT f *BITMAP "path" *MAP_TYPE w
//            *UVW_U_OFFSET f ... *UVW_NOISE_PHASE f *BITMAP_FILTER w  *MAP_xxx { nested } }
void Parser::parse_map(const Token& kw, Map& m, int depth) {
  if (depth > kMaxRecursion) {
    error("ase.too-deep", kw, "maps nested deeper than " + std::to_string(kMaxRecursion) + " skipped");
    skip_block(kw);
    return;
  }
  body(kw, [&](const Token& t, Kw k) {
    if (auto mk = map_kind(k)) {
      Map child;
      child.kind = *mk;
      child.loc = loc(t);
      if (!open_block(t)) return true;
      parse_map(t, child, depth + 1);
      m.children.push_back(std::move(child));
      return true;
    }
    switch (k) {
      case Kw::MAP_NAME: read_string(t, m.name); break;
      case Kw::MAP_CLASS: read_string(t, m.map_class); break;
      case Kw::MAP_SUBNO: read_int(t, m.subno); break;
      case Kw::MAP_AMOUNT: read_float(t, m.amount); break;
      case Kw::BITMAP: m.has_bitmap = read_string(t, m.bitmap) || m.has_bitmap; break;
      case Kw::MAP_TYPE: read_string(t, m.map_type); break;
      case Kw::UVW_U_OFFSET: read_float(t, m.u_offset); break;
      case Kw::UVW_V_OFFSET: read_float(t, m.v_offset); break;
      case Kw::UVW_U_TILING: read_float(t, m.u_tiling); break;
      case Kw::UVW_V_TILING: read_float(t, m.v_tiling); break;
      case Kw::UVW_ANGLE: read_float(t, m.angle); break;
      case Kw::UVW_BLUR: read_float(t, m.blur); break;
      case Kw::UVW_BLUR_OFFSET: read_float(t, m.blur_offset); break;
      case Kw::UVW_NOUSE_AMT:
      case Kw::UVW_NOISE_AMT: read_float(t, m.noise_amount); break;
      case Kw::UVW_NOISE_SIZE: read_float(t, m.noise_size); break;
      case Kw::UVW_NOISE_LEVEL: read_int(t, m.noise_level); break;
      case Kw::UVW_NOISE_PHASE: read_float(t, m.noise_phase); break;
      case Kw::BITMAP_FILTER: read_string(t, m.bitmap_filter); break;
      default: return false;
    }
    return true;
  });
}

// *GEOMOBJECT|HELPEROBJECT|SHAPEOBJECT|CAMERAOBJECT|LIGHTOBJECT {
//   *NODE_NAME "s" *NODE_PARENT "s" *NODE_TM { } (×1..2) *MESH { } *MESH_ANIMATION { }
//   *TM_ANIMATION { } (×0..2) *MATERIAL_REF n *WIREFRAME_COLOR r g b *PROP_* n
//   *HELPER_CLASS "s" *BOUNDINGBOX_MIN/MAX x y z  *SHAPE_LINECOUNT n *SHAPE_LINE i { }
//   *CAMERA_TYPE w *CAMERA_SETTINGS { } *CAMERA_ANIMATION { *CAMERA_SETTINGS { } ... }
//   *LIGHT_TYPE w *LIGHT_SHADOWS w *LIGHT_USELIGHT n *LIGHT_SPOTSHAPE w *LIGHT_USEGLOBAL n
//   *LIGHT_ABSMAPBIAS n *LIGHT_OVERSHOOT n *LIGHT_SETTINGS { } *LIGHT_ANIMATION { } }
// Every object keyword is accepted in every object kind (writers differ).
void Parser::parse_object(const Token& kw, ObjectKind kind) {
  if (!open_block(kw)) return;
  Object o;
  o.kind = kind;
  o.groups = groups_;
  o.loc = loc(kw);
  body(kw, [&](const Token& t, Kw k) {
    return parse_object_value(t, k, o) || parse_object_block(t, k, o) || parse_camera_light(t, k, o);
  });
  doc_.objects.push_back(std::move(o));
}

// The one-line properties of an object: *NODE_NAME "name", *MATERIAL_REF n,
// *PROP_* n, *BOUNDINGBOX_MIN x y z, ... False for other keywords.
bool Parser::parse_object_value(const Token& t, Kw k, Object& o) {
  switch (k) {
    case Kw::NODE_NAME: read_string(t, o.name); break;
    case Kw::NODE_PARENT: o.has_parent = read_string(t, o.parent) || o.has_parent; break;
    case Kw::MATERIAL_REF: read_int(t, o.material_ref); break;
    case Kw::WIREFRAME_COLOR: {
      Vec3 c;
      if (read_vec3(t, c)) o.wireframe_color = c;
      break;
    }
    case Kw::PROP_MOTIONBLUR: read_int(t, o.prop_motionblur); break;
    case Kw::PROP_CASTSHADOW: read_int(t, o.prop_castshadow); break;
    case Kw::PROP_RECVSHADOW: read_int(t, o.prop_recvshadow); break;
    case Kw::HELPER_CLASS: read_string(t, o.helper_class); break;
    case Kw::BOUNDINGBOX_MIN: {
      Vec3 v;
      if (read_vec3(t, v)) o.bbox_min = v;
      break;
    }
    case Kw::BOUNDINGBOX_MAX: {
      Vec3 v;
      if (read_vec3(t, v)) o.bbox_max = v;
      break;
    }
    case Kw::SHAPE_LINECOUNT:
      if (read_int(t, o.declared_lines)) o.lines.reserve(cap(o.declared_lines, kMinBlockBytes));
      break;
    default: return false;
  }
  return true;
}

// The blocks of an object: *NODE_TM { }, *MESH { }, *MESH_ANIMATION { },
// *TM_ANIMATION { }, *SHAPE_LINE i { }. False for other keywords.
bool Parser::parse_object_block(const Token& t, Kw k, Object& o) {
  switch (k) {
    case Kw::NODE_TM: {
      NodeTm tm;
      tm.loc = loc(t);
      if (!open_block(t)) break;
      parse_node_tm(t, tm);
      o.tms.push_back(std::move(tm));
      break;
    }
    case Kw::MESH: {
      Mesh mesh;
      mesh.loc = loc(t);
      if (!open_block(t)) break;
      parse_mesh(t, mesh);
      if (o.mesh) warning("ase.duplicate", t, "second *MESH in one object replaces the first");
      o.mesh = std::move(mesh);
      break;
    }
    case Kw::MESH_ANIMATION: parse_mesh_animation(t, o); break;
    case Kw::TM_ANIMATION: {
      TmAnimation a;
      a.loc = loc(t);
      if (!open_block(t)) break;
      parse_tm_animation(t, a);
      o.tm_animations.push_back(std::move(a));
      break;
    }
    case Kw::SHAPE_LINE: {
      ShapeLine line;
      line.loc = loc(t);
      if (has_arg()) read_int(t, line.index);
      if (!open_block(t)) break;
      parse_shape_line(t, line);
      o.lines.push_back(std::move(line));
      break;
    }
    default: return false;
  }
  return true;
}

// Camera and light keywords: *CAMERA_TYPE, *CAMERA_SETTINGS { },
// *CAMERA_ANIMATION { *CAMERA_SETTINGS { } ... }, *LIGHT_TYPE, *LIGHT_*
// flags, *LIGHT_SETTINGS { }, *LIGHT_ANIMATION { ... }. False for other keywords.
bool Parser::parse_camera_light(const Token& t, Kw k, Object& o) {
  const auto camera = [&](const Token& at) {
    CameraSettings s;
    s.loc = loc(at);
    if (!open_block(at)) return;
    parse_camera_settings(at, s);
    o.camera.push_back(s);
  };
  const auto light = [&](const Token& at) {
    LightSettings s;
    s.loc = loc(at);
    if (!open_block(at)) return;
    parse_light_settings(at, s);
    o.light.push_back(s);
  };
  switch (k) {
    case Kw::CAMERA_TYPE: read_string(t, o.camera_type); break;
    case Kw::CAMERA_SETTINGS: camera(t); break;
    case Kw::CAMERA_ANIMATION:
      if (!open_block(t)) break;
      body(t, [&](const Token& t2, Kw k2) {
        if (k2 != Kw::CAMERA_SETTINGS) return false;
        camera(t2);
        return true;
      });
      break;
    case Kw::LIGHT_TYPE: read_string(t, o.light_type); break;
    case Kw::LIGHT_SHADOWS: read_string(t, o.light_shadows); break;
    case Kw::LIGHT_USELIGHT: read_bool(t, o.light_use); break;
    case Kw::LIGHT_SPOTSHAPE: read_string(t, o.light_spotshape); break;
    case Kw::LIGHT_USEGLOBAL: read_bool(t, o.light_use_global); break;
    case Kw::LIGHT_ABSMAPBIAS: read_bool(t, o.light_abs_map_bias); break;
    case Kw::LIGHT_OVERSHOOT: read_bool(t, o.light_overshoot); break;
    case Kw::LIGHT_SETTINGS: light(t); break;
    case Kw::LIGHT_ANIMATION:
      if (!open_block(t)) break;
      body(t, [&](const Token& t2, Kw k2) {
        if (k2 != Kw::LIGHT_SETTINGS) return false;
        light(t2);
        return true;
      });
      break;
    default: return false;
  }
  return true;
}

// *NODE_TM { *NODE_NAME "s" *INHERIT_POS a b c *INHERIT_ROT a b c *INHERIT_SCL a b c
//            *TM_ROW0..3 x y z *TM_POS x y z *TM_ROTAXIS x y z *TM_ROTANGLE a
//            *TM_SCALE x y z *TM_SCALEAXIS x y z *TM_SCALEAXISANG a }
void Parser::parse_node_tm(const Token& kw, NodeTm& tm) {
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::NODE_NAME: read_string(t, tm.node_name); break;
      case Kw::INHERIT_POS: read_int3(t, tm.inherit_pos); break;
      case Kw::INHERIT_ROT: read_int3(t, tm.inherit_rot); break;
      case Kw::INHERIT_SCL: read_int3(t, tm.inherit_scl); break;
      case Kw::TM_ROW0:
      case Kw::TM_ROW1:
      case Kw::TM_ROW2:
      case Kw::TM_ROW3: {
        const auto r = static_cast<std::size_t>(k) - static_cast<std::size_t>(Kw::TM_ROW0);
        if (read_vec3(t, tm.row[r])) tm.has_row[r] = true;
        break;
      }
      case Kw::TM_POS: read_vec3(t, tm.pos); break;
      case Kw::TM_ROTAXIS: read_vec3(t, tm.rot_axis); break;
      case Kw::TM_ROTANGLE: read_float(t, tm.rot_angle); break;
      case Kw::TM_SCALE: read_vec3(t, tm.scale); break;
      case Kw::TM_SCALEAXIS: read_vec3(t, tm.scale_axis); break;
      case Kw::TM_SCALEAXISANG: read_float(t, tm.scale_axis_angle); break;
      default: return false;
    }
    return true;
  });
}

MapChannel& Parser::channel1(Mesh& mesh) {
  for (auto& c : mesh.channels) {
    if (c.channel == 1) return c;
  }
  MapChannel c;
  c.channel = 1;
  mesh.channels.insert(mesh.channels.begin(), std::move(c));
  return mesh.channels.front();
}

// *MESH { *TIMEVALUE t *MESH_NUMVERTEX n *MESH_NUMFACES n *MESH_VERTEX_LIST { } *MESH_FACE_LIST { }
//         *MESH_NUMTVERTEX n *MESH_TVERTLIST { } *MESH_NUMTVFACES n *MESH_TFACELIST { }
//         *MESH_MAPPINGCHANNEL c { } *MESH_NUMCVERTEX n *MESH_CVERTLIST { }
//         *MESH_NUMCVFACES n *MESH_CFACELIST { } *MESH_NORMALS { } }   ('{' already consumed)
void Parser::parse_mesh(const Token& kw, Mesh& mesh) {
  bool has_vertex_list = false, has_face_list = false;
  bool has_ntverts = false, has_ntfaces = false, has_ncverts = false, has_ncfaces = false;
  int ntverts = 0, ntfaces = 0;
  const Token close = body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::TIMEVALUE: read_int(t, mesh.timevalue); break;
      case Kw::MESH_NUMVERTEX: mesh.has_num_vertices = read_int(t, mesh.declared_vertices) || mesh.has_num_vertices; break;
      case Kw::MESH_NUMFACES: mesh.has_num_faces = read_int(t, mesh.declared_faces) || mesh.has_num_faces; break;
      case Kw::MESH_VERTEX_LIST:
        if (!open_block(t)) break;
        has_vertex_list = true;
        parse_vertex_list(t, mesh);
        break;
      case Kw::MESH_FACE_LIST:
        if (!open_block(t)) break;
        has_face_list = true;
        parse_face_list(t, mesh);
        break;
      case Kw::MESH_NUMTVERTEX:
        if (read_int(t, ntverts)) {
          has_ntverts = true;
          if (ntverts > 0) channel1(mesh).declared_tverts = ntverts;
        }
        break;
      case Kw::MESH_NUMTVFACES:
        if (read_int(t, ntfaces)) {
          has_ntfaces = true;
          if (ntfaces > 0) channel1(mesh).declared_tfaces = ntfaces;
        }
        break;
      case Kw::MESH_TVERTLIST: {
        if (!open_block(t)) break;
        MapChannel& ch = channel1(mesh);
        ch.declared_tverts = ntverts;
        if (ch.loc.line == 0) ch.loc = loc(t);
        parse_tvert_list(t, ch, has_ntverts);
        break;
      }
      case Kw::MESH_TFACELIST: {
        if (!open_block(t)) break;
        MapChannel& ch = channel1(mesh);
        ch.declared_tfaces = ntfaces;
        if (ch.loc.line == 0) ch.loc = loc(t);
        parse_index_faces(t, ch.tfaces, Kw::MESH_TFACE, ntfaces, has_ntfaces, "MESH_TFACELIST",
                          "MESH_NUMTVFACES");
        break;
      }
      case Kw::MESH_MAPPINGCHANNEL: parse_mapping_channel(t, mesh); break;
      case Kw::MESH_NUMCVERTEX: has_ncverts = read_int(t, mesh.declared_cverts) || has_ncverts; break;
      case Kw::MESH_NUMCVFACES: has_ncfaces = read_int(t, mesh.declared_cfaces) || has_ncfaces; break;
      case Kw::MESH_CVERTLIST:
        if (!open_block(t)) break;
        parse_cvert_list(t, mesh, has_ncverts);
        break;
      case Kw::MESH_CFACELIST:
        if (!open_block(t)) break;
        parse_index_faces(t, mesh.cfaces, Kw::MESH_CFACE, mesh.declared_cfaces, has_ncfaces, "MESH_CFACELIST",
                          "MESH_NUMCVFACES");
        break;
      case Kw::MESH_NORMALS:
        if (!open_block(t)) break;
        mesh.has_normals = true;
        parse_normals(t, mesh);
        break;
      default: return false;
    }
    return true;
  });
  // A declared count with no list at all is reported at the mesh's closing brace.
  if (!has_vertex_list && mesh.has_num_vertices && mesh.declared_vertices > 0)
    count_check(close, 0, true, mesh.declared_vertices, "MESH (no MESH_VERTEX_LIST)", "MESH_NUMVERTEX");
  if (!has_face_list && mesh.has_num_faces && mesh.declared_faces > 0)
    count_check(close, 0, true, mesh.declared_faces, "MESH (no MESH_FACE_LIST)", "MESH_NUMFACES");
}

// *MESH_VERTEX_LIST { *MESH_VERTEX i x y z ... }
void Parser::parse_vertex_list(const Token& kw, Mesh& mesh) {
  const std::size_t n = cap(mesh.declared_vertices, kMinVertexBytes);
  mesh.vertices.reserve(mesh.vertices.size() + n);
  mesh.vertex_index.reserve(mesh.vertex_index.size() + n);
  std::size_t seen = 0;
  const auto fast = [&](LineCursor& c) {
    std::uint32_t idx = 0;
    Vec3 p;
    if (!c.keyword(keyword_name(Kw::MESH_VERTEX)) || !c.index(idx) || !c.vec3(p) || !c.line_end() ||
        !fits(mesh.vertices.size()))
      return false;
    ++seen;
    mesh.vertices.push_back(p);
    mesh.vertex_index.push_back(idx);
    return true;
  };
  const Token close = body(kw, fast, [&](const Token& t, Kw k) {
    if (k != Kw::MESH_VERTEX) return false;
    ++seen;
    std::uint32_t idx = 0;
    Vec3 p;
    if (read_index(t, idx) && read_vec3(t, p) && room(mesh.vertices.size(), t)) {
      mesh.vertices.push_back(p);
      mesh.vertex_index.push_back(idx);
    }
    return true;
  });
  count_check(close, seen, mesh.has_num_vertices, mesh.declared_vertices, "MESH_VERTEX_LIST", "MESH_NUMVERTEX");
}

// *MESH_FACE_LIST { *MESH_FACE i: A: a B: b C: c [AB: x BC: y CA: z] [*MESH_SMOOTHING g,g] [*MESH_MTLID m] }
void Parser::parse_face_list(const Token& kw, Mesh& mesh) {
  mesh.faces.reserve(mesh.faces.size() + cap(mesh.declared_faces, kMinFaceBytes));
  std::size_t seen = 0;
  bool last_ok = false;
  // The exporter writes a face and its smoothing groups and material id on one line.
  const auto fast = [&](LineCursor& c) {
    Face f;
    if (!c.keyword(keyword_name(Kw::MESH_FACE)) || !fast_face(c, f)) return false;
    if (c.inline_keyword(keyword_name(Kw::MESH_SMOOTHING)) && !c.smoothing_groups(f.smoothing)) return false;
    std::int64_t id = 0;
    if (c.inline_keyword(keyword_name(Kw::MESH_MTLID))) {
      if (!c.integer(id)) return false;
      f.mtlid = static_cast<std::int32_t>(id);
    }
    if (!c.line_end() || !fits(mesh.faces.size())) return false;
    f.loc = loc(c);
    ++seen;
    last_ok = true;
    mesh.faces.push_back(f);
    return true;
  };
  const Token close = body(kw, fast, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::MESH_FACE: {
        ++seen;
        Face f;
        last_ok = parse_face(t, f) && room(mesh.faces.size(), t);
        if (last_ok) mesh.faces.push_back(f);
        break;
      }
      case Kw::MESH_SMOOTHING:
        parse_smoothing(t, last_ok ? &mesh.faces.back() : nullptr);
        break;
      case Kw::MESH_MTLID: {
        int id = 0;
        if (read_int(t, id) && last_ok) mesh.faces.back().mtlid = id;
        break;
      }
      default: return false;
    }
    return true;
  });
  count_check(close, seen, mesh.has_num_faces, mesh.declared_faces, "MESH_FACE_LIST", "MESH_NUMFACES");
}

// The arguments of *MESH_FACE i: A: a B: b C: c [AB: x BC: y CA: z] in the
// exporter's shape (each label followed by a blank and its value, in any order);
// false for anything parse_face must judge.
bool Parser::fast_face(LineCursor& c, Face& f) {
  unsigned have = 0;
  if (!c.index(f.index)) return false;
  while (!c.args_end()) {
    const int slot = c.face_label();
    std::uint32_t x = 0;
    if (slot < 0 || !c.plain_index(x)) return false;
    if (slot < 3) {
      f.v[slot] = x;
      have |= 1u << slot;
    } else {
      f.has_edges = true;
      if (x != 0) f.edge_visible = static_cast<std::uint8_t>(f.edge_visible | (1u << (slot - 3)));
    }
  }
  return have == 7u;
}

// *MESH_FACE i: A: a B: b C: c [AB: x BC: y CA: z]   (labels may be glued to values: "A:0";
// an edge label with no value, "AB:" directly followed by the next label, leaves that edge bit clear)
bool Parser::parse_face(const Token& kw, Face& f) {
  f.loc = loc(kw);
  if (!read_index(kw, f.index)) return false;
  if (has_arg() && lex_.peek().text == ":") lex_.next();
  unsigned have = 0;
  while (has_arg()) {
    const Token lt = lex_.next();
    std::string_view label = lt.text;
    // Labels are short ("A:", "AB:"): the common case ends in ':'.
    const std::size_t colon =
        !label.empty() && label.back() == ':' ? label.size() - 1 : label.find(':');
    if (colon == std::string_view::npos) {
      error("ase.syntax", lt, "*MESH_FACE: expected a label such as 'A:', found " + quoted(lt.text));
      return false;
    }
    std::string_view value = label.substr(colon + 1);
    label = label.substr(0, colon);
    Token vt = lt;
    if (value.empty() && has_arg() && !looks_like_label(lex_.peek().text)) {
      vt = lex_.next();
      value = vt.text;
    }
    int slot = -1;  // 0..2 corners, 3..5 edges
    if (label == "A") slot = 0;
    else if (label == "B") slot = 1;
    else if (label == "C") slot = 2;
    else if (label == "AB") slot = 3;
    else if (label == "BC") slot = 4;
    else if (label == "CA") slot = 5;
    if (slot < 0) {
      error("ase.syntax", lt, "*MESH_FACE: unknown label " + quoted(lt.text));
      return false;
    }
    if (slot >= 3) f.has_edges = true;
    if (value.empty()) {
      if (slot < 3) {
        error("ase.syntax", lt, "*MESH_FACE: corner " + std::string(label) + " has no vertex index");
        return false;
      }
      continue;
    }
    std::int64_t x = 0;
    if (!parse_i64(value, x) || x < 0 || x > std::numeric_limits<std::uint32_t>::max()) {
      error("ase.syntax", vt, quoted(value) + " is not a valid index");
      return false;
    }
    if (slot < 3) {
      f.v[slot] = static_cast<std::uint32_t>(x);
      have |= 1u << slot;
    } else if (x != 0) {
      f.edge_visible = static_cast<std::uint8_t>(f.edge_visible | (1u << (slot - 3)));
    }
  }
  if (have != 7u) {
    error("ase.syntax", kw, "*MESH_FACE " + std::to_string(f.index) + ": needs corners A, B and C; face dropped");
    return false;
  }
  return true;
}

// *MESH_SMOOTHING [g[,g...]]   (empty, one group, or a comma list, maybe with a trailing comma)
void Parser::parse_smoothing(const Token& kw, Face* f) {
  if (f == nullptr && has_arg()) {
    error("ase.syntax", kw, "*MESH_SMOOTHING without a preceding *MESH_FACE ignored");
    skip_args();
    return;
  }
  while (has_arg()) {
    const Token t = lex_.next();
    std::string_view s = t.text;
    while (!s.empty()) {
      const std::size_t comma = s.find(',');
      const std::string_view piece = s.substr(0, comma);
      s = comma == std::string_view::npos ? std::string_view{} : s.substr(comma + 1);
      if (piece.empty()) continue;
      std::int64_t g = 0;
      if (!parse_i64(piece, g)) {
        error("ase.syntax", t, quoted(piece) + " is not a smoothing group");
        continue;
      }
      if (g >= 1 && g <= 32) {
        f->smoothing |= 1u << (g - 1);
      } else if (g != 0) {
        warning("ase.smoothing-group", t, "smoothing group " + std::to_string(g) + " outside 1..32 ignored");
      }
    }
  }
}

// *MESH_TVERTLIST { *MESH_TVERT i u v w ... }
void Parser::parse_tvert_list(const Token& kw, MapChannel& ch, bool has_declared) {
  ch.tverts.reserve(ch.tverts.size() + cap(ch.declared_tverts, kMinVertexBytes - 2));
  std::size_t seen = 0;
  const auto fast = [&](LineCursor& c) {
    std::uint32_t idx = 0;
    Vec3 p{0.f};
    if (!c.keyword(keyword_name(Kw::MESH_TVERT)) || !c.index(idx) || !c.number(p.x) || !c.number(p.y) ||
        !(c.line_end() || (c.number(p.z) && c.line_end())) || !fits(ch.tverts.size()))
      return false;
    ++seen;
    ch.tverts.push_back(p);
    return true;
  };
  const Token close = body(kw, fast, [&](const Token& t, Kw k) {
    if (k != Kw::MESH_TVERT) return false;
    ++seen;
    std::uint32_t idx = 0;
    Vec3 p{0.f};
    if (!read_index(t, idx) || !read_float(t, p.x) || !read_float(t, p.y)) return true;
    // w is optional in some writers.
    if (has_arg() && !read_float(t, p.z)) return true;
    if (room(ch.tverts.size(), t)) ch.tverts.push_back(p);
    return true;
  });
  count_check(close, seen, has_declared, ch.declared_tverts, "MESH_TVERTLIST",
              "MESH_NUMTVERTEX");
}

// *MESH_TFACELIST { *MESH_TFACE i a b c }  /  *MESH_CFACELIST { *MESH_CFACE i a b c }
void Parser::parse_index_faces(const Token& kw, std::vector<IndexFace>& out, Kw entry, std::int64_t declared,
                               bool has_declared, const char* list, const char* count_kw) {
  out.reserve(out.size() + cap(declared, kMinIndexFaceBytes));
  std::size_t seen = 0;
  const auto fast = [&](LineCursor& c) {
    IndexFace f;
    if (!c.keyword(keyword_name(entry)) || !c.index(f.index) || !c.index(f.v[0]) || !c.index(f.v[1]) ||
        !c.index(f.v[2]) || !c.line_end() || !fits(out.size()))
      return false;
    f.loc = loc(c);
    ++seen;
    out.push_back(f);
    return true;
  };
  const Token close = body(kw, fast, [&](const Token& t, Kw k) {
    if (k != entry) return false;
    ++seen;
    IndexFace f;
    f.loc = loc(t);
    if (read_index(t, f.index) && read_index(t, f.v[0]) && read_index(t, f.v[1]) && read_index(t, f.v[2]) &&
        room(out.size(), t)) {
      out.push_back(f);
    }
    return true;
  });
  count_check(close, seen, has_declared, declared, list, count_kw);
}

// *MESH_CVERTLIST { *MESH_VERTCOL i r g b ... }
void Parser::parse_cvert_list(const Token& kw, Mesh& mesh, bool has_declared) {
  mesh.cverts.reserve(mesh.cverts.size() + cap(mesh.declared_cverts, kMinVertexBytes));
  std::size_t seen = 0;
  const auto fast = [&](LineCursor& r) {
    std::uint32_t idx = 0;
    Vec3 c;
    if (!r.keyword(keyword_name(Kw::MESH_VERTCOL)) || !r.index(idx) || !r.vec3(c) || !r.line_end() ||
        !fits(mesh.cverts.size()))
      return false;
    ++seen;
    mesh.cverts.push_back(c);
    return true;
  };
  const Token close = body(kw, fast, [&](const Token& t, Kw k) {
    if (k != Kw::MESH_VERTCOL) return false;
    ++seen;
    std::uint32_t idx = 0;
    Vec3 c;
    if (read_index(t, idx) && read_vec3(t, c) && room(mesh.cverts.size(), t)) mesh.cverts.push_back(c);
    return true;
  });
  count_check(close, seen, has_declared, mesh.declared_cverts, "MESH_CVERTLIST", "MESH_NUMCVERTEX");
}

// *MESH_NORMALS { *MESH_FACENORMAL f x y z  *MESH_VERTEXNORMAL v x y z (×3) ... }
void Parser::parse_normals(const Token& kw, Mesh& mesh) {
  mesh.normals.reserve(mesh.normals.size() + cap(mesh.declared_faces, kMinNormalBytes * 4));
  bool last_ok = false;
  const auto fast = [&](LineCursor& c) {
    std::uint32_t i = 0;
    Vec3 n;
    if (c.keyword(keyword_name(Kw::MESH_FACENORMAL))) {
      if (!c.index(i) || !c.vec3(n) || !c.line_end() || !fits(mesh.normals.size())) return false;
      FaceNormals fn;
      fn.face = i;
      fn.normal = n;
      fn.loc = loc(c);
      mesh.normals.push_back(fn);
      last_ok = true;
      return true;
    }
    // A corner of the face just read; anything unusual is the token path's to report.
    if (!c.keyword(keyword_name(Kw::MESH_VERTEXNORMAL)) || !c.index(i) || !c.vec3(n) || !c.line_end() ||
        !last_ok || mesh.normals.back().corner_count >= 3)
      return false;
    FaceNormals& fn = mesh.normals.back();
    fn.corner_vertex[fn.corner_count] = i;
    fn.corner[fn.corner_count] = n;
    ++fn.corner_count;
    return true;
  };
  body(kw, fast, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::MESH_FACENORMAL: {
        FaceNormals n;
        n.loc = loc(t);
        last_ok = read_index(t, n.face) && read_vec3(t, n.normal) && room(mesh.normals.size(), t);
        if (last_ok) mesh.normals.push_back(n);
        break;
      }
      case Kw::MESH_VERTEXNORMAL: {
        std::uint32_t v = 0;
        Vec3 n;
        if (!read_index(t, v) || !read_vec3(t, n)) break;
        if (!last_ok) {
          if (mesh.normals.empty()) error("ase.syntax", t, "*MESH_VERTEXNORMAL before any *MESH_FACENORMAL dropped");
          break;
        }
        FaceNormals& fn = mesh.normals.back();
        if (fn.corner_count >= 3) {
          warning("ase.extra-normal", t, "more than three *MESH_VERTEXNORMAL after a *MESH_FACENORMAL; ignored");
          break;
        }
        fn.corner_vertex[fn.corner_count] = v;
        fn.corner[fn.corner_count] = n;
        ++fn.corner_count;
        break;
      }
      default: return false;
    }
    return true;
  });
}

// *MESH_MAPPINGCHANNEL c { *MESH_NUMTVERTEX n *MESH_TVERTLIST { } *MESH_NUMTVFACES n *MESH_TFACELIST { } }
void Parser::parse_mapping_channel(const Token& kw, Mesh& mesh) {
  MapChannel ch;
  ch.loc = loc(kw);
  if (has_arg()) read_int(kw, ch.channel);
  if (!open_block(kw)) return;
  bool has_nt = false, has_nv = false;
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::MESH_NUMTVERTEX: has_nv = read_int(t, ch.declared_tverts) || has_nv; break;
      case Kw::MESH_NUMTVFACES: has_nt = read_int(t, ch.declared_tfaces) || has_nt; break;
      case Kw::MESH_TVERTLIST:
        if (open_block(t)) parse_tvert_list(t, ch, has_nv);
        break;
      case Kw::MESH_TFACELIST:
        if (open_block(t))
          parse_index_faces(t, ch.tfaces, Kw::MESH_TFACE, ch.declared_tfaces, has_nt, "MESH_TFACELIST",
                            "MESH_NUMTVFACES");
        break;
      default: return false;
    }
    return true;
  });
  mesh.channels.push_back(std::move(ch));
}

// *MESH_ANIMATION { *MESH { ... } ... }
void Parser::parse_mesh_animation(const Token& kw, Object& o) {
  if (!open_block(kw)) return;
  body(kw, [&](const Token& t, Kw k) {
    if (k != Kw::MESH) return false;
    Mesh mesh;
    mesh.loc = loc(t);
    if (open_block(t)) {
      parse_mesh(t, mesh);
      o.mesh_animation.push_back(std::move(mesh));
    }
    return true;
  });
}

std::uint8_t default_stride(Channel c, Controller ctl) {
  static constexpr std::uint8_t kStride[3][4] = {
      {3, 3, 8, 10},   // position: sampled, linear, TCB, Bezier
      {4, 4, 9, 4},    // rotation (Max writes no Bezier rotation keys; reported as 4)
      {7, 7, 12, 14},  // scale
  };
  return kStride[static_cast<int>(c)][static_cast<int>(ctl)];
}

// *TM_ANIMATION { *NODE_NAME "s" *CONTROL_{POS,ROT,SCALE}_{TRACK,LINEAR,TCB,BEZIER} { keys } ... }
void Parser::parse_tm_animation(const Token& kw, TmAnimation& a) {
  body(kw, [&](const Token& t, Kw k) {
    if (k == Kw::NODE_NAME) {
      read_string(t, a.node_name);
      return true;
    }
    if (k < Kw::CONTROL_POS_TRACK || k > Kw::CONTROL_SCALE_BEZIER) return false;
    const auto i = static_cast<int>(k) - static_cast<int>(Kw::CONTROL_POS_TRACK);
    Track tr;
    tr.channel = static_cast<Channel>(i % 3);
    tr.controller = static_cast<Controller>(i / 3);
    tr.stride = default_stride(tr.channel, tr.controller);
    tr.block.assign(t.text);
    tr.loc = loc(t);
    if (!open_block(t)) return true;
    parse_track(t, tr);
    a.tracks.push_back(std::move(tr));
    return true;
  });
}

// Numbers after the tick for each key keyword.
int key_stride(Kw k) {
  switch (k) {
    case Kw::CONTROL_POS_SAMPLE:
    case Kw::CONTROL_POS_KEY: return 3;
    case Kw::CONTROL_ROT_SAMPLE:
    case Kw::CONTROL_ROT_KEY:
    case Kw::CONTROL_BEZIER_ROT_KEY: return 4;
    case Kw::CONTROL_SCALE_SAMPLE:
    case Kw::CONTROL_SCALE_KEY: return 7;
    case Kw::CONTROL_TCB_POS_KEY: return 8;
    case Kw::CONTROL_TCB_ROT_KEY: return 9;
    case Kw::CONTROL_TCB_SCALE_KEY: return 12;
    case Kw::CONTROL_BEZIER_POS_KEY: return 10;
    case Kw::CONTROL_BEZIER_SCALE_KEY: return 14;
    default: return 0;
  }
}

// *CONTROL_xxx { *CONTROL_..._SAMPLE|KEY t v1 ... vStride ... }
void Parser::parse_track(const Token& kw, Track& tr) {
  Kw key = Kw::kUnknown;  // the key keyword this block uses, once seen
  const auto fast = [&](LineCursor& c) {
    std::int64_t tick = 0;
    float v[16];
    if (key == Kw::kUnknown || !c.keyword(keyword_name(key)) || !c.integer(tick)) return false;
    for (int i = 0; i < tr.stride; ++i) {
      if (!c.number(v[i])) return false;
    }
    if (!c.line_end() || !fits(tr.ticks.size())) return false;
    tr.ticks.push_back(static_cast<std::int32_t>(tick));  // nine digits at most: in range
    for (int i = 0; i < tr.stride; ++i) tr.values.push_back(v[i]);
    tr.key_locs.push_back(loc(c));
    return true;
  };
  body(kw, fast, [&](const Token& t, Kw k) {
    const int stride = key_stride(k);
    if (stride == 0) return false;
    if (stride != tr.stride) {
      error("ase.syntax", t, kw_text(t) + " does not belong in *" + tr.block + "; key dropped");
      return true;
    }
    key = k;
    std::int64_t tick = 0;
    if (!read_i64(t, tick)) return true;
    if (tick < std::numeric_limits<std::int32_t>::min() || tick > std::numeric_limits<std::int32_t>::max()) {
      error("ase.syntax", t, kw_text(t) + ": tick out of range; key dropped");
      return true;
    }
    float v[16];
    int got = 0;
    while (got < stride && has_arg()) {
      if (!number_token(lex_.next(), v[got])) return true;
      ++got;
    }
    if (got < stride) {
      error("ase.syntax", t,
            kw_text(t) + " has " + std::to_string(got) + " numbers after the tick, expected " +
                std::to_string(stride) + "; key dropped");
      return true;
    }
    if (!room(tr.ticks.size(), t)) return true;
    tr.ticks.push_back(static_cast<std::int32_t>(tick));
    tr.values.insert(tr.values.end(), v, v + stride);
    tr.key_locs.push_back(loc(t));
    return true;
  });
}

// *CAMERA_SETTINGS { *TIMEVALUE t *CAMERA_NEAR f *CAMERA_FAR f *CAMERA_FOV f *CAMERA_TDIST f }
void Parser::parse_camera_settings(const Token& kw, CameraSettings& s) {
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::TIMEVALUE: read_int(t, s.timevalue); break;
      case Kw::CAMERA_NEAR: read_float(t, s.near_clip); break;
      case Kw::CAMERA_FAR: read_float(t, s.far_clip); break;
      case Kw::CAMERA_FOV: read_float(t, s.fov); break;
      case Kw::CAMERA_TDIST: read_float(t, s.target_distance); break;
      default: return false;
    }
    return true;
  });
}

// *LIGHT_SETTINGS { *TIMEVALUE t *LIGHT_COLOR r g b *LIGHT_INTENS f *LIGHT_ASPECT f *LIGHT_HOTSPOT f
//                   *LIGHT_FALLOFF f *LIGHT_TDIST f *LIGHT_MAPBIAS f *LIGHT_MAPRANGE f
//                   *LIGHT_MAPSIZE n *LIGHT_RAYBIAS f }
void Parser::parse_light_settings(const Token& kw, LightSettings& s) {
  body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::TIMEVALUE: read_int(t, s.timevalue); break;
      case Kw::LIGHT_COLOR: read_vec3(t, s.color); break;
      case Kw::LIGHT_INTENS: read_float(t, s.intensity); break;
      case Kw::LIGHT_ASPECT: read_float(t, s.aspect); break;
      case Kw::LIGHT_HOTSPOT: read_float(t, s.hotspot); break;
      case Kw::LIGHT_FALLOFF: read_float(t, s.falloff); break;
      case Kw::LIGHT_TDIST: read_float(t, s.target_distance); break;
      case Kw::LIGHT_MAPBIAS: read_float(t, s.map_bias); break;
      case Kw::LIGHT_MAPRANGE: read_float(t, s.map_range); break;
      case Kw::LIGHT_MAPSIZE: read_int(t, s.map_size); break;
      case Kw::LIGHT_RAYBIAS: read_float(t, s.ray_bias); break;
      default: return false;
    }
    return true;
  });
}

// *SHAPE_LINE i { *SHAPE_VERTEXCOUNT n *SHAPE_VERTEX_KNOT j x y z *SHAPE_VERTEX_INTERP j x y z ... *SHAPE_CLOSED }
void Parser::parse_shape_line(const Token& kw, ShapeLine& line) {
  bool has_count = false;
  std::size_t seen = 0;
  const Token close = body(kw, [&](const Token& t, Kw k) {
    switch (k) {
      case Kw::SHAPE_VERTEXCOUNT:
        if (read_int(t, line.declared_vertices)) {
          has_count = true;
          const std::size_t n = cap(line.declared_vertices, kMinVertexBytes);
          line.points.reserve(n);
          line.is_knot.reserve(n);
        }
        break;
      case Kw::SHAPE_VERTEX_KNOT:
      case Kw::SHAPE_VERTEX_INTERP: {
        ++seen;
        std::uint32_t idx = 0;
        Vec3 p;
        if (read_index(t, idx) && read_vec3(t, p) && room(line.points.size(), t)) {
          line.points.push_back(p);
          line.is_knot.push_back(k == Kw::SHAPE_VERTEX_KNOT);
        }
        break;
      }
      case Kw::SHAPE_CLOSED: line.closed = true; break;
      default: return false;
    }
    return true;
  });
  count_check(close, seen, has_count, line.declared_vertices, "SHAPE_LINE", "SHAPE_VERTEXCOUNT");
}

bool only_blank(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f' || c == '\0';
  });
}

}  // namespace

Document parse(std::string_view bytes, Diagnostics& diags, const ParseOptions& options,
               void (*on_progress)(void* user, std::size_t offset), void* user) {
  const DecodedText decoded = decode_text(bytes);
  const bool transcoded = decoded.encoding == TextEncoding::kUtf16LE || decoded.encoding == TextEncoding::kUtf16BE;
  // After transcoding, the original bytes are no longer read at all.
  if (transcoded && on_progress != nullptr) on_progress(user, bytes.size());
  if (decoded.odd_trailing_byte) diags.warning("ase.encoding", SourceLoc{}, "UTF-16 input has an odd trailing byte");
  if (decoded.invalid_surrogates)
    diags.warning("ase.encoding", SourceLoc{}, "UTF-16 input has unpaired surrogates (replaced by U+FFFD)");
  if (only_blank(decoded.text)) {
    diags.warning("ase.empty", SourceLoc{1, 1}, "the file is empty");
    return Document{};
  }
  const std::size_t base = transcoded ? bytes.size() : bytes.size() - decoded.text.size();
  Parser p(decoded, diags, options, transcoded ? nullptr : on_progress, user, transcoded ? 0 : base);
  Document doc = p.run();
  doc.text_encoding = decoded.encoding;
  if (on_progress != nullptr && !transcoded) on_progress(user, bytes.size());
  return doc;
}

bool looks_like_ase(std::string_view bytes) {
  constexpr std::size_t kWindow = 4096;
  std::string head;
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 2 && ((b(0) == 0xFF && b(1) == 0xFE) || (b(0) == 0xFE && b(1) == 0xFF))) {
    const std::size_t lo = b(0) == 0xFF ? 0 : 1;  // the byte holding ASCII in each unit
    for (std::size_t i = 2; i + 1 < bytes.size() && head.size() < kWindow; i += 2) {
      const unsigned char hi = b(i + 1 - lo);
      head.push_back(hi == 0 ? static_cast<char>(b(i + lo)) : '?');
    }
  } else {
    std::string_view v = bytes;
    if (v.size() >= 3 && b(0) == 0xEF && b(1) == 0xBB && b(2) == 0xBF) v.remove_prefix(3);
    head.assign(v.substr(0, kWindow));
  }
  std::string_view h = head;
  const std::size_t first = h.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || h[first] != '*') return false;
  h.remove_prefix(first);
  if (h.starts_with("*3DSMAX_ASCIIEXPORT")) return true;
  for (std::string_view k : {"*GEOMOBJECT", "*SCENE", "*MATERIAL_LIST", "*HELPEROBJECT", "*COMMENT"}) {
    if (h.find(k) != std::string_view::npos) return true;
  }
  return false;
}

}  // namespace asekit::ase
