// glTF 2.0 (.gltf / .glb) → Scene (asekit/import/import_gltf.h). The JSON is
// read with nlohmann-json after a depth check (its parser recurses); every
// number taken from it is checked before it sizes or indexes anything.
#include "asekit/import/import_gltf.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <type_traits>
#include <unordered_map>

#include "asekit/core/axes.h"
#include "asekit/core/file.h"
#include "asekit/core/text.h"
#include "asekit/import/resolve.h"

namespace asekit {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr std::uint32_t kGlbMagic = 0x46546C67u;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534Au;
constexpr std::uint32_t kChunkBin = 0x004E4942u;
// nlohmann's parser recurses once per nesting level: deeper documents are
// refused before parsing (no real glTF nests deeper than ~10).
constexpr std::size_t kMaxJsonDepth = 512;
// Decoded data (accessors, vertices, snapshots, resampled keys, image copies)
// may not exceed this many bytes per input byte plus a floor, so a small file
// cannot make the importer allocate gigabytes through repeated references.
constexpr std::size_t kBudgetPerByte = 32;
constexpr std::size_t kBudgetFloor = std::size_t{64} << 20;
// Counts beyond this are refused outright (before any arithmetic).
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 31;
// CUBICSPLINE segments are resampled at this many linear sub-steps.
constexpr int kCubicSteps = 8;
constexpr std::size_t kMaxMorphTargets = 1024;
constexpr int kMaxTexcoords = 8;
constexpr float kTinyLength2 = 1e-30f;

enum class Kind : std::uint8_t { kNone, kCamera, kLight, kSkinnedMesh, kRestJoint, kSkeletonRoot, kStretch, kUnstretch };

std::string show(const std::string& s) { return "'" + printable(s) + "'"; }

std::uint32_t u32_at(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // glTF is little-endian, as are asekit's targets
  return v;
}

const Json* member(const Json& o, const char* key) {
  if (!o.is_object()) return nullptr;
  const auto it = o.find(key);
  return it == o.end() ? nullptr : &*it;
}

const Json& empty_array() {
  static const Json kEmpty = Json::array();
  return kEmpty;
}

bool as_uint(const Json* v, std::uint64_t& out) {
  if (!v) return false;
  if (v->is_number_unsigned()) {
    out = v->get<std::uint64_t>();
    return true;
  }
  if (v->is_number_integer() && v->get<std::int64_t>() >= 0) {
    out = static_cast<std::uint64_t>(v->get<std::int64_t>());
    return true;
  }
  return false;
}

double as_num(const Json* v, double fallback) {
  if (!v || !v->is_number()) return fallback;
  const double d = v->get<double>();
  return std::isfinite(d) ? d : fallback;
}

bool num_array(const Json* v, std::size_t n, float* out) {
  if (!v || !v->is_array() || v->size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(*v)[i].is_number()) return false;
    const double d = (*v)[i].get<double>();
    if (!std::isfinite(d)) return false;
    out[i] = static_cast<float>(d);
  }
  return true;
}

std::string str(const Json* v) { return v && v->is_string() ? v->get<std::string>() : std::string(); }

// extras.asekit of an object, or null.
const Json* asekit_extras(const Json& o) {
  const Json* e = member(o, "extras");
  return e ? member(*e, "asekit") : nullptr;
}

// Deepest nesting of arrays / objects, scanning strings correctly; stops as
// soon as `limit` is passed and returns the byte where it was.
bool nesting_ok(std::string_view s, std::size_t limit, std::size_t& where) {
  std::size_t depth = 0;
  bool in_string = false, escape = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > limit) {
        where = i;
        return false;
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return true;
}

SourceLoc line_column(std::string_view text, std::size_t pos) {
  SourceLoc loc{1, 1};
  pos = std::min(pos, text.size());
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') ++loc.line, loc.column = 1;
    else ++loc.column;
  }
  return loc;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool percent_decode(std::string_view in, std::string& out) {
  out.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out.push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = hex_value(in[i + 1]), lo = hex_value(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  return true;
}

// Strict RFC 4648 base64: the alphabet only, '=' padding only at the end, no
// whitespace; unpadded input is accepted when its length is possible.
bool base64_decode(std::string_view in, std::string& out) {
  out.clear();
  std::size_t pad = 0;
  while (!in.empty() && in.back() == '=' && pad < 2) in.remove_suffix(1), ++pad;
  if (in.size() % 4 == 1 || (pad && (in.size() + pad) % 4 != 0)) return false;
  out.reserve(in.size() / 4 * 3 + 3);
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : in) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else return false;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFFu));
    }
  }
  return true;
}

// A relative reference that stays inside the model's folder (no scheme,
// drive, root or ".." component), else a reason.
std::string unsafe_reason(const std::string& path) {
  if (path.empty()) return "empty path";
  if (path.find('\0') != std::string::npos) return "NUL byte in path";
  if (path[0] == '/' || path[0] == '\\') return "absolute path";
  const std::size_t colon = path.find(':');
  const std::size_t sep = path.find_first_of("/\\");
  if (colon != std::string::npos && (sep == std::string::npos || colon < sep))
    return colon == 1 ? "drive letter" : "URI scheme";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find_first_of("/\\", start), path.size());
    if (path.compare(start, end - start, "..") == 0) return "'..' component";
    start = end + 1;
  }
  return {};
}

bool has_scheme(const std::string& uri, const char* scheme) {
  const std::size_t n = std::strlen(scheme);
  if (uri.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(uri[i])) != scheme[i]) return false;
  return true;
}

Vec3 safe_normalize(const Vec3& v, const Vec3& fallback) {
  const float l2 = glm::dot(v, v);
  if (!(l2 > kTinyLength2) || !std::isfinite(l2)) return fallback;
  return v / std::sqrt(l2);
}

bool finite(const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

int type_components(const std::string& t, int& columns) {
  columns = 1;
  if (t == "SCALAR") return 1;
  if (t == "VEC2") return 2;
  if (t == "VEC3") return 3;
  if (t == "VEC4") return 4;
  if (t == "MAT2") return columns = 2, 4;
  if (t == "MAT3") return columns = 3, 9;
  if (t == "MAT4") return columns = 4, 16;
  return 0;
}

int component_size(std::uint64_t t) {
  switch (t) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: return 0;
  }
}

double read_component(const char* p, std::uint64_t type, bool normalized) {
  switch (type) {
    case 5120: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case 5121: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case 5122: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case 5123: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case 5125: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// glTF TRS of a node (glTF's own axes), kept for animation rest values.
struct NodeTrs {
  Vec3 t{0.f};
  Quat r{1.f, 0.f, 0.f, 0.f};
  Vec3 s{1.f};
  bool from_matrix = false;
};

struct ImageData {
  bool done = false;
  std::string path, resolved, embedded, mime;
};

// A camera / light property animated through KHR_animation_pointer.
enum class SettingField : std::uint8_t { kYfov, kColor, kIntensity, kInner, kOuter, kNone };
struct Setting {
  bool light = false;
  std::size_t index = 0;  // glTF camera / light index
  SettingField field = SettingField::kNone;
};
struct Curve {
  std::vector<float> times, values;  // timeline seconds; comps values per time
  int comps = 1;
};
// Per (is light, glTF index): one curve per SettingField.
using Curves = std::map<std::pair<bool, std::size_t>, std::array<Curve, 5>>;

// Linear interpolation of a curve at t (held outside its keys).
float curve_at(const Curve& c, float t, int comp) {
  const auto& ts = c.times;
  const auto v = [&](std::size_t k) { return c.values[k * static_cast<std::size_t>(c.comps) + static_cast<std::size_t>(comp)]; };
  if (t <= ts.front()) return v(0);
  if (t >= ts.back()) return v(ts.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const float span = ts[k] - ts[k - 1];
  const float u = span > 0.f ? (t - ts[k - 1]) / span : 1.f;
  return v(k - 1) + (v(k) - v(k - 1)) * u;
}

// Per Scene mesh: morph target deltas (Scene axes) per render vertex, for snapshots.
struct Morph {
  std::vector<std::vector<Vec3>> dpos, dnor;
};

class Importer {
 public:
  Importer(std::string_view bytes, const ImportOptions& opt, Diagnostics& diags)
      : bytes_(bytes), opt_(opt), diags_(diags) {}
  Scene run();

 private:
  // ---- diagnostics
  void error(std::string_view code, const std::string& path, const std::string& msg) {
    diags_.error(code, SourceLoc{}, path + ": " + msg);
  }
  void warning(std::string_view code, const std::string& path, const std::string& msg) {
    diags_.warning(code, SourceLoc{}, path + ": " + msg);
  }
  void warn_once(std::string_view code, const std::string& key, const std::string& msg) {
    if (warned_.insert(std::string(code) + key).second) diags_.warning(code, SourceLoc{}, msg);
  }
  bool charge(std::uint64_t bytes, const std::string& path) {
    if (bytes > budget_ - used_) {
      if (!budget_reported_)
        error("gltf.budget", path,
              "decoded data would exceed " + std::to_string(budget_ >> 20) +
                  " MiB (a limit proportional to the file's size); the rest is dropped");
      budget_reported_ = true;
      return false;
    }
    used_ += static_cast<std::size_t>(bytes);
    return true;
  }

  // ---- conversions (glTF is kGL)
  Vec3 cp(const Vec3& p) const { return axes_ == Axes::kGL ? p : convert_point(axes_, to_max_point(Axes::kGL, p)); }
  Mat4 cm(const Mat4& m) const {
    return axes_ == Axes::kGL ? m : convert_matrix(axes_, to_max_matrix(Axes::kGL, m));
  }
  Vec2 cuv(const Vec2& uv) const { return axes_ == Axes::kGL ? uv : convert_uv(axes_, to_max_uv(Axes::kGL, uv)); }
  static Vec3 max_point(const Vec3& p) { return to_max_point(Axes::kGL, p); }
  // rotation_from_matrix(to_max_matrix(kGL, mat4_cast(q))) without the
  // matrices: the basis change P is a proper rotation, so P·R(q)·Pᵀ is R of
  // (w, P·v), and rotation_from_matrix reads the conjugate (animation.h).
  static Quat max_rotation(const Quat& q) {
    static const glm::mat3 kP = glm::transpose(glm::mat3(axes_basis(Axes::kGL)));
    const Vec3 v = kP * Vec3(q.x, q.y, q.z);
    return glm::normalize(Quat(q.w, -v.x, -v.y, -v.z));
  }
  static Vec3 max_scale(const Vec3& s) {
    // Scale factors follow the axis permutation without its signs.
    const Vec3 p = to_max_point(Axes::kGL, Vec3(1.f, 2.f, 3.f));
    Vec3 out;
    for (int i = 0; i < 3; ++i) out[i] = s[static_cast<int>(std::lround(std::abs(p[i]))) - 1];
    return out;
  }

  // ---- stages
  bool load_container();
  bool parse_json(std::string_view text, std::int64_t base_offset);
  const Json& array(const char* key);
  void load_buffers();
  bool view_bytes(std::uint64_t view, const std::string& path, std::string_view& out, std::uint64_t& stride);
  template <class T>
  bool read_accessor(const Json* index_json, const std::string& path, std::vector<T>& out, int& comps,
                     std::size_t& count, bool want_uint = false);
  void import_materials();
  std::vector<bool> wire_material_;  // per glTF material: asekit's wire-colour stand-in (role "wire_color")
  const ImageData& image(std::uint64_t index);
  bool texture_map(const Json* info, const char* kind, const std::string& path, TextureMap& out);
  void read_nodes();
  void build_hierarchy();
  void attach_content();
  std::pair<std::int32_t, std::int32_t> build_mesh(std::uint64_t gm, std::int64_t gskin, bool flip);
  void import_cameras_lights();
  void import_animations();
  void settings_tracks(const Curves& curves, Clip& clip);
  Setting parse_pointer(const std::string& pointer) const;
  void import_time();
  void finish_nodes();

  std::string_view bytes_;
  const ImportOptions& opt_;
  Diagnostics& diags_;
  Axes axes_ = Axes::kGL;
  Scene scene_;
  Json doc_;
  std::string_view bin_chunk_;
  bool has_bin_ = false;
  bool glb_ = false;
  std::string model_dir_;
  std::deque<std::string> owned_;
  std::deque<FileBytes> files_;
  std::vector<std::string_view> buffers_;
  std::vector<bool> buffer_ok_;
  std::size_t budget_ = kBudgetFloor, used_ = 0;
  bool budget_reported_ = false;
  std::set<std::string> warned_;
  std::vector<ImageData> images_;
  // Nodes.
  std::size_t gcount_ = 0;
  std::vector<std::int32_t> gparent_;   // glTF parent per glTF node
  std::vector<Kind> role_;
  std::vector<std::int32_t> scene_of_;  // glTF node → Scene node (kNone: folded)
  std::vector<std::int64_t> source_node_;
  // asekit's stretch chains (node → ".stretch" → ".unstretch", docs/gltf.md):
  // per glTF node, the chain's top node (kNone: not in a chain).
  std::vector<std::int32_t> chain_top_;
  std::vector<std::int32_t> chain_stretch_;  // per glTF top node: its ".stretch" node (kNone: none)
  std::vector<NodeTrs> trs_;
  std::vector<Mat4> glocal_, gworld_;   // glTF axes
  std::vector<std::int32_t> mesh_of_node_;  // Scene mesh shown by each glTF node (morph weights)
  std::vector<std::int64_t> gmesh_of_node_;
  std::map<std::tuple<std::uint64_t, std::int64_t, bool>, std::pair<std::int32_t, std::int32_t>> built_;
  std::vector<Morph> morph_;            // per Scene mesh
  std::vector<bool> explicit_kind_;
  std::vector<std::uint64_t> morph_count_;  // per Scene mesh
  // Per glTF camera / light: the Scene nodes carrying it (settings tracks).
  std::vector<std::vector<std::int32_t>> camera_nodes_, light_nodes_;
  std::vector<double> camera_aspect_;  // glTF aspectRatio, 0 when absent
  std::vector<std::int32_t> shape_material_;  // per Scene shape: the material of its first line primitive
};

// ---- container and JSON ------------------------------------------------------

bool Importer::parse_json(std::string_view text, std::int64_t base) {
  std::size_t where = 0;
  if (!nesting_ok(text, kMaxJsonDepth, where)) {
    const std::string msg = "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels; not read";
    if (glb_) diags_.report_at_byte(Severity::kError, "gltf.json-depth", base + static_cast<std::int64_t>(where), msg);
    else diags_.error("gltf.json-depth", line_column(text, where), msg);
    return false;
  }
  try {
    doc_ = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    const std::size_t pos = e.byte > 0 ? e.byte - 1 : 0;
    if (glb_) diags_.report_at_byte(Severity::kError, "gltf.json", base + static_cast<std::int64_t>(pos), what);
    else diags_.error("gltf.json", line_column(text, pos), what);
    return false;
  }
  if (!doc_.is_object()) {
    diags_.error("gltf.json", SourceLoc{1, 1}, "the glTF JSON is not an object");
    return false;
  }
  return true;
}

bool Importer::load_container() {
  if (bytes_.size() >= 4 && u32_at(bytes_, 0) == kGlbMagic) {
    glb_ = true;
    if (bytes_.size() < 20) {
      diags_.report_at_byte(Severity::kError, "gltf.glb", 0,
                            "GLB of " + std::to_string(bytes_.size()) + " bytes: shorter than its headers");
      return false;
    }
    const std::uint32_t version = u32_at(bytes_, 4), length = u32_at(bytes_, 8);
    if (version != 2)
      diags_.report_at_byte(Severity::kError, "gltf.glb", 4, "GLB version " + std::to_string(version) + ", expected 2");
    std::string_view file = bytes_;
    if (length > bytes_.size())
      diags_.report_at_byte(Severity::kError, "gltf.glb", 8,
                            "GLB length " + std::to_string(length) + " is past the " + std::to_string(bytes_.size()) +
                                " bytes present (truncated file)");
    else if (length < 20)
      diags_.report_at_byte(Severity::kError, "gltf.glb", 8,
                            "GLB length " + std::to_string(length) + " is shorter than its headers; ignored");
    else if (length < bytes_.size())
      file = file.substr(0, length);
    std::size_t at = 12;
    std::string_view json;
    bool first = true;
    while (at + 8 <= file.size()) {
      const std::uint32_t len = u32_at(file, at), type = u32_at(file, at + 4);
      const std::size_t body = at + 8;
      if (len > file.size() - body) {
        diags_.report_at_byte(Severity::kError, "gltf.glb-chunk", static_cast<std::int64_t>(at),
                              "chunk length " + std::to_string(len) + " is past the end of the file (" +
                                  std::to_string(file.size() - body) + " bytes left)");
        if (first) return false;
        break;
      }
      if (first) {
        if (type != kChunkJson) {
          diags_.report_at_byte(Severity::kError, "gltf.glb-chunk", static_cast<std::int64_t>(at + 4),
                                "the first GLB chunk is not JSON");
          return false;
        }
        json = file.substr(body, len);
      } else if (type == kChunkBin && !has_bin_) {
        bin_chunk_ = file.substr(body, len);
        has_bin_ = true;
      }
      first = false;
      at = body + len;
      at += (4 - at % 4) % 4;  // chunks are 4-byte aligned; tolerate missing padding at the end
    }
    if (first) {
      diags_.report_at_byte(Severity::kError, "gltf.glb-chunk", 12, "GLB has no JSON chunk");
      return false;
    }
    return parse_json(json, 20);
  }
  std::string_view text = bytes_;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return parse_json(text, 0);
}

const Json& Importer::array(const char* key) {
  const Json* v = member(doc_, key);
  if (!v) return empty_array();
  if (!v->is_array()) {
    error("gltf.type", std::string("/") + key, "not an array; ignored");
    return empty_array();
  }
  return *v;
}

// ---- buffers and accessors ---------------------------------------------------

void Importer::load_buffers() {
  const Json& bufs = array("buffers");
  buffers_.assign(bufs.size(), {});
  buffer_ok_.assign(bufs.size(), false);
  std::size_t total = bytes_.size();
  for (std::size_t i = 0; i < bufs.size(); ++i) {
    const std::string path = "/buffers/" + std::to_string(i);
    std::uint64_t length = 0;
    if (!as_uint(member(bufs[i], "byteLength"), length)) {
      error("gltf.buffer", path, "byteLength missing or not a non-negative integer; buffer unusable");
      continue;
    }
    const Json* uri_json = member(bufs[i], "uri");
    std::string_view data;
    bool have = false;
    if (!uri_json) {
      if (i == 0 && has_bin_) data = bin_chunk_, have = true;
      else error("gltf.buffer", path, glb_ ? "no uri and no GLB BIN chunk for it" : "no uri");
    } else if (!uri_json->is_string()) {
      error("gltf.buffer", path + "/uri", "not a string");
    } else {
      const std::string uri = uri_json->get<std::string>();
      if (has_scheme(uri, "data:")) {
        const std::size_t comma = uri.find(',');
        const std::string head = uri.substr(0, comma);
        owned_.emplace_back();
        if (comma == std::string::npos || head.size() < 7 || head.compare(head.size() - 7, 7, ";base64") != 0) {
          error("gltf.data-uri", path + "/uri", "data: URI without ';base64,'; buffer unusable");
        } else if (!base64_decode(std::string_view(uri).substr(comma + 1), owned_.back())) {
          error("gltf.base64", path + "/uri", "invalid base64 in data: URI; buffer unusable");
        } else {
          data = owned_.back(), have = true;
        }
      } else {
        std::string decoded;
        std::string why;
        if (!percent_decode(uri, decoded)) why = "bad percent-encoding";
        else why = unsafe_reason(decoded);
        if (!why.empty()) {
          warning("gltf.uri-refused", path + "/uri", "URI " + show(uri) + " refused (" + why +
                                                         "): only relative paths inside the model's folder are read");
        } else if (model_dir_.empty()) {
          warning("gltf.external", path + "/uri",
                  "external buffer " + show(uri) + " not read: the model's path is not known");
        } else {
          const fs::path p = fs::path(model_dir_) / fs::path(decoded);
          std::error_code ec;
          if (!fs::exists(p, ec)) {
            error("gltf.buffer-missing", path + "/uri", "buffer file " + show(p.string()) + " not found");
          } else if (!inside_folders(p.string(), {model_dir_})) {
            warning("gltf.uri-refused", path + "/uri",
                    "URI " + show(uri) + " leads outside the model's folder or is not a regular file; refused");
          } else {
            std::string err;
            files_.emplace_back();
            if (!files_.back().open(p.string(), &err)) {
              error("gltf.buffer-missing", path + "/uri", "cannot read " + show(p.string()) + ": " + err);
            } else {
              data = files_.back().view(), have = true;
              scene_.source_files.push_back(p.string());
            }
          }
        }
      }
    }
    if (!have) continue;
    if (data.size() < length) {
      error("gltf.buffer-length", path,
            "byteLength " + std::to_string(length) + " but only " + std::to_string(data.size()) +
                " bytes present; views past them are dropped");
    } else {
      data = data.substr(0, static_cast<std::size_t>(length));
    }
    buffers_[i] = data;
    buffer_ok_[i] = true;
    total += data.size();
  }
  budget_ = kBudgetFloor + std::min(total, std::numeric_limits<std::size_t>::max() / (2 * kBudgetPerByte)) * kBudgetPerByte;
}

bool Importer::view_bytes(std::uint64_t vi, const std::string& path, std::string_view& out, std::uint64_t& stride) {
  const Json& views = array("bufferViews");
  const std::string vp = "/bufferViews/" + std::to_string(vi);
  if (vi >= views.size()) {
    error("gltf.index", path, "bufferView " + std::to_string(vi) + " does not exist");
    return false;
  }
  const Json& v = views[static_cast<std::size_t>(vi)];
  std::uint64_t buffer = 0, offset = 0, length = 0;
  if (!as_uint(member(v, "buffer"), buffer) || buffer >= buffers_.size()) {
    error("gltf.index", vp + "/buffer", "missing or not a buffer index");
    return false;
  }
  if (member(v, "byteOffset") && !as_uint(member(v, "byteOffset"), offset)) {
    error("gltf.type", vp + "/byteOffset", "not a non-negative integer");
    return false;
  }
  if (!as_uint(member(v, "byteLength"), length)) {
    error("gltf.type", vp + "/byteLength", "missing or not a non-negative integer");
    return false;
  }
  if (!buffer_ok_[static_cast<std::size_t>(buffer)]) {
    error("gltf.buffer", vp, "its buffer " + std::to_string(buffer) + " is unusable");
    return false;
  }
  const std::string_view b = buffers_[static_cast<std::size_t>(buffer)];
  if (offset > b.size() || length > b.size() - offset) {
    error("gltf.view-range", vp,
          "bytes [" + std::to_string(offset) + ", " + std::to_string(offset) + " + " + std::to_string(length) +
              ") are past the " + std::to_string(b.size()) + " bytes of buffer " + std::to_string(buffer));
    return false;
  }
  stride = 0;
  if (const Json* s = member(v, "byteStride")) {
    if (!as_uint(s, stride) || stride < 4 || stride > 252 || stride % 4 != 0) {
      error("gltf.stride", vp + "/byteStride", "must be a multiple of 4 in [4, 252]");
      return false;
    }
  }
  out = b.substr(static_cast<std::size_t>(offset), static_cast<std::size_t>(length));
  return true;
}

// Decodes accessor *index_json into `out` (count × comps values, normalised
// integers as the spec says). `want_uint`: only unsigned integer types (indices, joints).
template <class T>
bool Importer::read_accessor(const Json* index_json, const std::string& path, std::vector<T>& out, int& comps,
                             std::size_t& count, bool want_uint) {
  out.clear();
  const Json& accessors = array("accessors");
  std::uint64_t ai = 0;
  if (!as_uint(index_json, ai) || ai >= accessors.size()) {
    error("gltf.index", path, "not an accessor index");
    return false;
  }
  const Json& a = accessors[static_cast<std::size_t>(ai)];
  const std::string ap = "/accessors/" + std::to_string(ai);
  std::uint64_t ctype = 0, n = 0, offset = 0;
  int columns = 1;
  comps = type_components(str(member(a, "type")), columns);
  if (!as_uint(member(a, "componentType"), ctype) || component_size(ctype) == 0) {
    error("gltf.accessor", ap + "/componentType", "missing or not 5120..5126");
    return false;
  }
  if (comps == 0) {
    error("gltf.accessor", ap + "/type", "missing or not SCALAR, VECn or MATn");
    return false;
  }
  if (want_uint && ctype != 5121 && ctype != 5123 && ctype != 5125) {
    error("gltf.accessor", ap + "/componentType", "must be an unsigned integer type here (used by " + path + ")");
    return false;
  }
  if (!as_uint(member(a, "count"), n) || n == 0 || n > kMaxCount) {
    error("gltf.accessor", ap + "/count", "missing, 0 or too large");
    return false;
  }
  if (member(a, "byteOffset") && !as_uint(member(a, "byteOffset"), offset)) {
    error("gltf.accessor", ap + "/byteOffset", "not a non-negative integer");
    return false;
  }
  const bool normalized = member(a, "normalized") && member(a, "normalized")->is_boolean() &&
                          member(a, "normalized")->get<bool>() && ctype != 5125 && ctype != 5126;
  const std::uint64_t csize = static_cast<std::uint64_t>(component_size(ctype));
  const std::uint64_t rows = static_cast<std::uint64_t>(comps / columns);
  // Matrix columns start on 4-byte boundaries.
  const std::uint64_t col_bytes = columns > 1 ? (rows * csize + 3) / 4 * 4 : rows * csize;
  const std::uint64_t elem = col_bytes * static_cast<std::uint64_t>(columns);
  const std::uint64_t total = n * static_cast<std::uint64_t>(comps);
  auto decode_element = [&](const char* p, std::size_t dst) {
    for (std::uint64_t c = 0; c < static_cast<std::uint64_t>(columns); ++c)
      for (std::uint64_t r = 0; r < rows; ++r)
        out[dst + static_cast<std::size_t>(c * rows + r)] =
            static_cast<T>(read_component(p + c * col_bytes + r * csize, ctype, normalized));
  };
  const Json* dense = member(a, "bufferView");
  std::string_view view;
  std::uint64_t stride = 0;
  if (dense) {
    std::uint64_t vi = 0;
    if (!as_uint(dense, vi) || !view_bytes(vi, ap + "/bufferView", view, stride)) return false;
    if (stride == 0) stride = elem;
    if (stride < elem) {
      error("gltf.stride", ap, "byteStride " + std::to_string(stride) + " is less than the element size " +
                                   std::to_string(elem));
      return false;
    }
    if (offset > view.size() || (n - 1) * stride + elem > view.size() - offset) {
      error("gltf.accessor-range", ap,
            std::to_string(n) + " elements of " + std::to_string(elem) + " bytes (stride " + std::to_string(stride) +
                ") from offset " + std::to_string(offset) + " do not fit the bufferView's " +
                std::to_string(view.size()) + " bytes");
      return false;
    }
  }
  if (!charge(total * sizeof(T), ap)) return false;
  out.assign(static_cast<std::size_t>(total), T{});
  if (dense) {
    // Tightly packed floats (almost every glTF): the bytes are the values
    // (glTF is little-endian, as asekit's targets are).
    bool copied = false;
    if constexpr (std::is_same_v<T, float>) {
      if (ctype == 5126 && stride == elem && col_bytes == rows * 4) {
        std::memcpy(out.data(), view.data() + offset, static_cast<std::size_t>(total) * sizeof(float));
        copied = true;
      }
    }
    for (std::uint64_t i = 0; i < n && !copied; ++i)
      decode_element(view.data() + offset + i * stride, static_cast<std::size_t>(i * static_cast<std::uint64_t>(comps)));
  }
  if (const Json* sp = member(a, "sparse")) {
    const std::string spp = ap + "/sparse";
    std::uint64_t sn = 0, ivi = 0, vvi = 0, ioff = 0, voff = 0, itype = 0, sstride = 0;
    const Json* ij = member(*sp, "indices");
    const Json* vj = member(*sp, "values");
    std::string_view iview, vview;
    bool ok = as_uint(member(*sp, "count"), sn) && sn >= 1 && sn <= n && ij && vj;
    if (!ok) error("gltf.sparse", spp, "count missing or not in [1, accessor count], or indices / values missing");
    ok = ok && as_uint(member(*ij, "bufferView"), ivi) && view_bytes(ivi, spp + "/indices/bufferView", iview, sstride) &&
         as_uint(member(*vj, "bufferView"), vvi) && view_bytes(vvi, spp + "/values/bufferView", vview, sstride);
    if (ok && member(*ij, "byteOffset") && !as_uint(member(*ij, "byteOffset"), ioff)) ok = false;
    if (ok && member(*vj, "byteOffset") && !as_uint(member(*vj, "byteOffset"), voff)) ok = false;
    if (ok && (!as_uint(member(*ij, "componentType"), itype) || (itype != 5121 && itype != 5123 && itype != 5125))) {
      error("gltf.sparse", spp + "/indices/componentType", "not an unsigned integer type");
      ok = false;
    }
    const std::uint64_t isize = ok ? static_cast<std::uint64_t>(component_size(itype)) : 0;
    if (ok && (ioff > iview.size() || sn * isize > iview.size() - ioff || voff > vview.size() ||
               sn * elem > vview.size() - voff)) {
      error("gltf.sparse", spp, std::to_string(sn) + " sparse entries do not fit their bufferViews");
      ok = false;
    }
    std::uint64_t prev = 0;
    for (std::uint64_t k = 0; ok && k < sn; ++k) {
      const auto idx = static_cast<std::uint64_t>(read_component(iview.data() + ioff + k * isize, itype, false));
      if (idx >= n || (k > 0 && idx <= prev)) {
        error("gltf.sparse", spp + "/indices",
              "index " + std::to_string(idx) + " at " + std::to_string(k) + " is out of range or not increasing");
        ok = false;
        break;
      }
      prev = idx;
      decode_element(vview.data() + voff + k * elem, static_cast<std::size_t>(idx * static_cast<std::uint64_t>(comps)));
    }
    if (!ok) {
      out.clear();
      return false;
    }
  }
  count = static_cast<std::size_t>(n);
  return true;
}

// ---- materials and images ------------------------------------------------------

const ImageData& Importer::image(std::uint64_t index) {
  ImageData& img = images_[static_cast<std::size_t>(index)];
  if (img.done) return img;
  img.done = true;
  const Json& im = array("images")[static_cast<std::size_t>(index)];
  const std::string path = "/images/" + std::to_string(index);
  img.mime = str(member(im, "mimeType"));
  if (const Json* vj = member(im, "bufferView")) {
    std::uint64_t vi = 0, stride = 0;
    std::string_view view;
    img.path = "embedded:" + std::to_string(index);
    if (as_uint(vj, vi) && view_bytes(vi, path + "/bufferView", view, stride) && charge(view.size(), path))
      img.embedded.assign(view);
    return img;
  }
  const std::string uri = str(member(im, "uri"));
  if (uri.empty()) {
    error("gltf.image", path, "neither uri nor bufferView");
    return img;
  }
  if (has_scheme(uri, "data:")) {
    img.path = "embedded:" + std::to_string(index);
    const std::size_t comma = uri.find(',');
    const std::string head = comma == std::string::npos ? uri : uri.substr(0, comma);
    std::string decoded;
    if (comma == std::string::npos || head.size() < 7 || head.compare(head.size() - 7, 7, ";base64") != 0) {
      error("gltf.data-uri", path + "/uri", "data: URI without ';base64,'; image dropped");
    } else if (!base64_decode(std::string_view(uri).substr(comma + 1), decoded)) {
      error("gltf.base64", path + "/uri", "invalid base64 in data: URI; image dropped");
    } else if (charge(decoded.size(), path)) {
      img.embedded = std::move(decoded);
      const std::string mime = head.substr(5, head.size() - 12);
      if (!mime.empty()) img.mime = mime;
    }
    return img;
  }
  img.path = uri;
  std::string decoded, why;
  if (!percent_decode(uri, decoded)) why = "bad percent-encoding";
  else why = unsafe_reason(decoded);
  if (!why.empty()) {
    warning("gltf.uri-refused", path + "/uri",
            "URI " + show(uri) + " refused (" + why + "): only relative paths inside the model's folder are read");
    return img;
  }
  // The Scene keeps the name the URI stands for (UTF-8, docs/encodings.md).
  if (is_valid_utf8(decoded)) img.path = decoded;
  if (!opt_.resolve_textures) return img;
  // As for buffers: without the model's path only the search folders are tried.
  std::string refused;
  img.resolved = resolve_texture(decoded, model_dir_, opt_.search_paths, &refused);
  if (!img.resolved.empty()) return img;
  if (!refused.empty())
    warning("scene.texture-outside", path + "/uri",
            "image " + show(uri) + " leads outside the allowed folders (" + show(refused) + "); refused");
  else if (model_dir_.empty())
    warning("gltf.external", path + "/uri", "external image " + show(uri) + " not read: the model's path is not known");
  else
    warning("scene.texture-not-found", path + "/uri", "image " + show(uri) + " not found");
  return img;
}

bool Importer::texture_map(const Json* info, const char* kind, const std::string& path, TextureMap& out) {
  if (!info) return false;
  const Json& textures = array("textures");
  std::uint64_t ti = 0, source = 0;
  if (!as_uint(member(*info, "index"), ti) || ti >= textures.size()) {
    error("gltf.index", path + "/index", "not a texture index; map dropped");
    return false;
  }
  const Json& tex = textures[static_cast<std::size_t>(ti)];
  if (!as_uint(member(tex, "source"), source) || source >= images_.size()) {
    warning("gltf.texture", "/textures/" + std::to_string(ti),
            "no core image source (extension-only textures are not read); map dropped");
    return false;
  }
  const ImageData& img = image(source);
  out.kind = kind;
  out.path = img.path;
  out.resolved = img.resolved;
  out.matched = img.resolved.empty() ? TextureMatch::kNotFound : TextureMatch::kDecodedName;
  if (!img.embedded.empty() && charge(img.embedded.size(), path)) out.embedded = img.embedded;
  out.mime = img.mime;
  std::uint64_t texcoord = 0;
  if (as_uint(member(*info, "texCoord"), texcoord) && texcoord != 0)
    warn_once("gltf.texcoord", path, path + ": texCoord " + std::to_string(texcoord) + " not supported; channel 0 used");
  if (const Json* ext = member(*info, "extensions")) {
    if (const Json* tt = member(*ext, "KHR_texture_transform")) {
      float v[2];
      if (num_array(member(*tt, "offset"), 2, v)) out.offset = Vec2(v[0], v[1]);
      if (num_array(member(*tt, "scale"), 2, v)) out.tiling = Vec2(v[0], v[1]);
      out.angle = static_cast<float>(as_num(member(*tt, "rotation"), 0.0));
    }
  }
  return true;
}

void Importer::import_materials() {
  images_.assign(array("images").size(), {});
  const Json& mats = array("materials");
  wire_material_.assign(mats.size(), false);
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const Json& m = mats[i];
    const std::string path = "/materials/" + std::to_string(i);
    Material out;
    out.name = str(member(m, "name"));
    if (out.name.empty()) out.name = "material" + std::to_string(i);
    out.material_class = "glTF";
    if (const Json* ax = asekit_extras(m); ax && str(member(*ax, "role")) == "wire_color") wire_material_[i] = true;
    float v[4];
    const Json* pbr = member(m, "pbrMetallicRoughness");
    if (pbr && num_array(member(*pbr, "baseColorFactor"), 4, v)) {
      out.diffuse = Vec3(v[0], v[1], v[2]);
      out.opacity = v[3];
    } else {
      out.diffuse = Vec3(1.f);
    }
    out.ambient = out.diffuse;
    const double roughness = pbr ? as_num(member(*pbr, "roughnessFactor"), 1.0) : 1.0;
    out.shine = static_cast<float>(std::clamp(1.0 - roughness, 0.0, 1.0));
    if (num_array(member(m, "emissiveFactor"), 3, v)) out.emissive = Vec3(v[0], v[1], v[2]);
    if (const Json* ds = member(m, "doubleSided"); ds && ds->is_boolean()) out.two_sided = ds->get<bool>();
    if (const Json* ext = member(m, "extensions")) {
      if (const Json* sp = member(*ext, "KHR_materials_specular")) {
        out.shine_strength = static_cast<float>(as_num(member(*sp, "specularFactor"), 1.0));
        out.specular = Vec3(1.f);
        if (num_array(member(*sp, "specularColorFactor"), 3, v)) out.specular = Vec3(v[0], v[1], v[2]);
      }
    }
    // asekit's own exports keep the Max / D3D material itself in extras: the
    // PBR approximation above is then replaced by the exact values.
    if (const Json* ax = asekit_extras(m); ax && member(*ax, "diffuse")) {
      if (const std::string c = str(member(*ax, "class")); !c.empty()) out.material_class = c;
      if (num_array(member(*ax, "ambient"), 3, v)) out.ambient = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "diffuse"), 3, v)) out.diffuse = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "specular"), 3, v)) out.specular = Vec3(v[0], v[1], v[2]);
      if (num_array(member(*ax, "emissive"), 3, v)) out.emissive = Vec3(v[0], v[1], v[2]);
      out.shine = static_cast<float>(as_num(member(*ax, "shine"), out.shine));
      out.shine_strength = static_cast<float>(as_num(member(*ax, "shine_strength"), out.shine_strength));
      out.self_illum = static_cast<float>(as_num(member(*ax, "self_illum"), out.self_illum));
      out.opacity = static_cast<float>(as_num(member(*ax, "opacity"), out.opacity));
    }
    TextureMap t;
    if (pbr && texture_map(member(*pbr, "baseColorTexture"), "diffuse", path + "/pbrMetallicRoughness/baseColorTexture", t))
      out.maps.push_back(std::move(t));
    if (texture_map(member(m, "normalTexture"), "bump", path + "/normalTexture", t = TextureMap{}))
      out.maps.push_back(std::move(t));
    if (texture_map(member(m, "emissiveTexture"), "self_illum", path + "/emissiveTexture", t = TextureMap{}))
      out.maps.push_back(std::move(t));
    if (member(m, "occlusionTexture") || (pbr && member(*pbr, "metallicRoughnessTexture")))
      warn_once("gltf.map-unsupported", path,
                path + ": occlusion / metallic-roughness textures have no asekit equivalent; not read");
    scene_.materials.push_back(std::move(out));
  }
  scene_.top_level_materials = scene_.materials.size();
}

// ---- nodes ---------------------------------------------------------------------

void Importer::read_nodes() {
  const Json& nodes = array("nodes");
  gcount_ = nodes.size();
  gparent_.assign(gcount_, kNone);
  role_.assign(gcount_, Kind::kNone);
  source_node_.assign(gcount_, -1);
  trs_.assign(gcount_, {});
  glocal_.assign(gcount_, Mat4(1.f));
  gworld_.assign(gcount_, Mat4(1.f));
  for (std::size_t i = 0; i < gcount_; ++i) {
    const Json& n = nodes[i];
    const std::string path = "/nodes/" + std::to_string(i);
    NodeTrs& t = trs_[i];
    float v[16];
    if (const Json* mj = member(n, "matrix")) {
      if (num_array(mj, 16, v)) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m[c][r] = v[c * 4 + r];
        glocal_[i] = m;
        t.from_matrix = true;
        if (member(n, "translation") || member(n, "rotation") || member(n, "scale"))
          warning("gltf.node-transform", path, "both matrix and TRS; the matrix is used");
      } else {
        error("gltf.node-transform", path + "/matrix", "not 16 finite numbers; identity used");
      }
    } else {
      if (const Json* tj = member(n, "translation")) {
        if (num_array(tj, 3, v)) t.t = Vec3(v[0], v[1], v[2]);
        else error("gltf.node-transform", path + "/translation", "not 3 finite numbers; ignored");
      }
      if (const Json* rj = member(n, "rotation")) {
        const Quat q = num_array(rj, 4, v) ? Quat(v[3], v[0], v[1], v[2]) : Quat(0.f, 0.f, 0.f, 0.f);
        if (glm::length(q) > 1e-6f) t.r = glm::normalize(q);
        else error("gltf.node-transform", path + "/rotation", "not a non-zero quaternion; identity used");
      }
      if (const Json* sj = member(n, "scale")) {
        if (num_array(sj, 3, v)) t.s = Vec3(v[0], v[1], v[2]);
        else error("gltf.node-transform", path + "/scale", "not 3 finite numbers; ignored");
      }
      glocal_[i] = glm::translate(Mat4(1.f), t.t) * glm::mat4_cast(t.r) * glm::scale(Mat4(1.f), t.s);
    }
    if (!finite(glocal_[i])) {
      error("gltf.node-transform", path, "non-finite transform; identity used");
      glocal_[i] = Mat4(1.f);
      t = NodeTrs{};
    }
    if (const Json* ax = asekit_extras(n)) {
      const std::string role = str(member(*ax, "role"));
      if (role == "camera") role_[i] = Kind::kCamera;
      else if (role == "light") role_[i] = Kind::kLight;
      else if (role == "skinned_mesh") role_[i] = Kind::kSkinnedMesh;
      else if (role == "rest_joint") role_[i] = Kind::kRestJoint;
      else if (role == "skeleton_root") role_[i] = Kind::kSkeletonRoot;
      else if (role == "stretch") role_[i] = Kind::kStretch;
      else if (role == "unstretch") role_[i] = Kind::kUnstretch;
      std::uint64_t src = 0;
      if (as_uint(member(*ax, "source_node"), src) && src < gcount_) source_node_[i] = static_cast<std::int64_t>(src);
    }
  }
}

void Importer::build_hierarchy() {
  const Json& nodes = array("nodes");
  // Union–find over trees whose representative knows the tree's root: linking
  // c (a root) under p closes a cycle exactly when p's root is c.
  std::vector<std::int32_t> dsu(gcount_), top(gcount_);
  for (std::size_t i = 0; i < gcount_; ++i) dsu[i] = top[i] = static_cast<std::int32_t>(i);
  auto find = [&](std::int32_t x) {
    std::int32_t r = x;
    while (dsu[static_cast<std::size_t>(r)] != r) r = dsu[static_cast<std::size_t>(r)];
    while (dsu[static_cast<std::size_t>(x)] != r) {
      const std::int32_t next = dsu[static_cast<std::size_t>(x)];
      dsu[static_cast<std::size_t>(x)] = r;
      x = next;
    }
    return r;
  };
  for (std::size_t p = 0; p < gcount_; ++p) {
    const Json* ch = member(nodes[p], "children");
    if (!ch) continue;
    const std::string path = "/nodes/" + std::to_string(p) + "/children";
    if (!ch->is_array()) {
      error("gltf.type", path, "not an array; ignored");
      continue;
    }
    for (std::size_t k = 0; k < ch->size(); ++k) {
      std::uint64_t c = 0;
      if (!as_uint(&(*ch)[k], c) || c >= gcount_) {
        error("gltf.index", path + "/" + std::to_string(k), "not a node index; link dropped");
        continue;
      }
      const auto ci = static_cast<std::size_t>(c);
      if (gparent_[ci] != kNone) {
        error("gltf.two-parents", path + "/" + std::to_string(k),
              "node " + std::to_string(c) + " already has parent " + std::to_string(gparent_[ci]) + "; link dropped");
        continue;
      }
      const std::int32_t rp = find(static_cast<std::int32_t>(p));
      if (ci == p || top[static_cast<std::size_t>(rp)] == static_cast<std::int32_t>(ci)) {
        error("gltf.cycle", path + "/" + std::to_string(k),
              "linking node " + std::to_string(c) + " under node " + std::to_string(p) + " closes a cycle; link dropped");
        continue;
      }
      gparent_[ci] = static_cast<std::int32_t>(p);
      dsu[static_cast<std::size_t>(find(static_cast<std::int32_t>(ci)))] = rp;
    }
  }
  // World matrices in an iterative parents-first walk.
  std::vector<std::vector<std::int32_t>> kids(gcount_);
  std::vector<std::int32_t> stack;
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (gparent_[i] == kNone) stack.push_back(static_cast<std::int32_t>(i));
    else kids[static_cast<std::size_t>(gparent_[i])].push_back(static_cast<std::int32_t>(i));
  }
  while (!stack.empty()) {
    const auto i = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    gworld_[i] = gparent_[i] == kNone ? glocal_[i] : gworld_[static_cast<std::size_t>(gparent_[i])] * glocal_[i];
    for (const std::int32_t c : kids[i]) stack.push_back(c);
  }
  // asekit's own helper nodes are folded away when they look as asekit writes them.
  scene_of_.assign(gcount_, kNone);
  for (std::size_t i = 0; i < gcount_; ++i) {
    const Json& n = nodes[i];
    const bool leaf = kids[i].empty();
    bool fold = false;
    switch (role_[i]) {
      case Kind::kCamera:
      case Kind::kLight:
        fold = leaf && gparent_[i] != kNone && !member(n, "mesh");
        break;
      case Kind::kSkinnedMesh:
        fold = leaf && gparent_[i] == kNone && member(n, "mesh") && source_node_[i] >= 0 &&
               role_[static_cast<std::size_t>(source_node_[i])] == Kind::kNone &&
               !member(nodes[static_cast<std::size_t>(source_node_[i])], "mesh");
        break;
      case Kind::kRestJoint:
        fold = leaf && !member(n, "mesh") && !member(n, "camera");
        break;
      case Kind::kSkeletonRoot:  // an identity root above a skeleton: its children become roots
        fold = gparent_[i] == kNone && !member(n, "mesh") && !member(n, "camera") && !member(n, "skin") &&
               glocal_[i] == Mat4(1.f);
        break;
      case Kind::kStretch:  // only rotation and scale, one child: the ".unstretch"
        fold = gparent_[i] != kNone && kids[i].size() == 1 && !member(n, "mesh") && !member(n, "translation") &&
               !member(n, "matrix") && role_[static_cast<std::size_t>(kids[i][0])] == Kind::kUnstretch;
        break;
      case Kind::kUnstretch:
        fold = gparent_[i] != kNone && role_[static_cast<std::size_t>(gparent_[i])] == Kind::kStretch &&
               !member(n, "translation") && !member(n, "scale") && !member(n, "matrix");
        break;
      case Kind::kNone: break;
    }
    if (!fold) role_[i] = Kind::kNone;
  }
  // A chain folds only whole: both parts, under a node of its own.
  chain_top_.assign(gcount_, kNone);
  chain_stretch_.assign(gcount_, kNone);
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kStretch) continue;
    const auto tip = static_cast<std::size_t>(kids[i][0]);
    const auto head = static_cast<std::size_t>(gparent_[i]);
    if (role_[tip] != Kind::kUnstretch || role_[head] != Kind::kNone) {
      role_[i] = Kind::kNone;
      if (role_[tip] == Kind::kUnstretch) role_[tip] = Kind::kNone;
      continue;
    }
    chain_top_[i] = chain_top_[tip] = static_cast<std::int32_t>(head);
    chain_stretch_[head] = static_cast<std::int32_t>(i);
  }
  for (std::size_t i = 0; i < gcount_; ++i)
    if (role_[i] == Kind::kUnstretch && chain_top_[i] == kNone) role_[i] = Kind::kNone;
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kNone) continue;
    scene_of_[i] = static_cast<std::int32_t>(scene_.nodes.size());
    Node node;
    node.name = str(member(nodes[i], "name"));
    if (node.name.empty()) node.name = "node" + std::to_string(i);
    node.local = cm(glocal_[i]);
    scene_.nodes.push_back(std::move(node));
  }
  // A folded chain is its top node: local = top · stretch · unstretch, and
  // what hangs below the chain hangs below the top.
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (role_[i] != Kind::kStretch) continue;
    const auto head = static_cast<std::size_t>(chain_top_[i]);
    const auto tip = static_cast<std::size_t>(kids[i][0]);
    scene_of_[i] = scene_of_[tip] = scene_of_[head];
    scene_.nodes[static_cast<std::size_t>(scene_of_[head])].local = cm(glocal_[head] * glocal_[i] * glocal_[tip]);
  }
  explicit_kind_.assign(scene_.nodes.size(), false);
  for (std::size_t i = 0; i < gcount_; ++i) {
    if (scene_of_[i] == kNone || chain_top_[i] != kNone) continue;
    Node& node = scene_.nodes[static_cast<std::size_t>(scene_of_[i])];
    if (gparent_[i] != kNone) node.parent = scene_of_[static_cast<std::size_t>(gparent_[i])];
    if (const Json* ax = asekit_extras(nodes[i])) {
      static constexpr NodeKind kKinds[] = {NodeKind::kMesh,  NodeKind::kHelper, NodeKind::kShape, NodeKind::kCamera,
                                            NodeKind::kLight, NodeKind::kTarget, NodeKind::kFrame, NodeKind::kBone};
      const std::string kind = str(member(*ax, "kind"));
      for (const NodeKind k : kKinds)
        if (kind == to_string(k)) node.kind = k, explicit_kind_[static_cast<std::size_t>(scene_of_[i])] = true;
      float wc[3];
      if (num_array(member(*ax, "wireframe_color"), 3, wc)) node.wireframe_color = Vec3(wc[0], wc[1], wc[2]);
      // asekit's helper objects: class and local box (docs/gltf.md "Conventions").
      if (const Json* hj = member(*ax, "helper"); hj && hj->is_object()) {
        Helper h;
        h.helper_class = str(member(*hj, "class"));
        float lo[3], hi[3];
        if (num_array(member(*hj, "min"), 3, lo) && num_array(member(*hj, "max"), 3, hi)) {
          h.bounds.add(cp(Vec3(lo[0], lo[1], lo[2])));
          h.bounds.add(cp(Vec3(hi[0], hi[1], hi[2])));
        }
        node.helper = static_cast<std::int32_t>(scene_.helpers.size());
        scene_.helpers.push_back(std::move(h));
      }
    }
  }
}

// ---- meshes --------------------------------------------------------------------

// One Scene mesh (and shape, for line primitives) per (glTF mesh, skin, rewound).
std::pair<std::int32_t, std::int32_t> Importer::build_mesh(std::uint64_t gm, std::int64_t gskin, bool flip) {
  const auto key = std::make_tuple(gm, gskin, flip);
  if (auto it = built_.find(key); it != built_.end()) return it->second;
  auto& result = built_[key];
  result = {kNone, kNone};
  const Json& gmesh = array("meshes")[static_cast<std::size_t>(gm)];
  const std::string mpath = "/meshes/" + std::to_string(gm);
  const Json* prims = member(gmesh, "primitives");
  // asekit's exports move a skinned mesh by its skin's extras.asekit.rebind
  // (and its inverse into the inverse bind matrices) for other readers' sake:
  // undone here, so the rest mesh and the offsets come back as they were.
  Mat4 rebind(1.f);
  if (gskin >= 0)
    if (const Json* ax = asekit_extras(array("skins")[static_cast<std::size_t>(gskin)]))
      if (const Json* rb = member(*ax, "rebind"); rb && rb->is_array() && rb->size() == 16) {
        Mat4 m(1.f);
        bool ok = true;
        for (int c = 0; c < 16; ++c) {
          ok = ok && (*rb)[static_cast<std::size_t>(c)].is_number();
          if (ok) m[c / 4][c % 4] = (*rb)[static_cast<std::size_t>(c)].get<float>();
        }
        if (ok && finite(m) && std::abs(glm::determinant(glm::mat3(m))) > 1e-12f) rebind = m;
      }
  const Mat4 unbind = glm::inverse(rebind);
  const glm::mat3 unbind_n = glm::transpose(glm::mat3(rebind));
  if (!prims || !prims->is_array()) {
    error("gltf.mesh", mpath + "/primitives", "missing or not an array");
    return result;
  }
  // Skin joints (for influence checks).
  std::size_t joint_count = 0;
  if (gskin >= 0) {
    const Json* j = member(array("skins")[static_cast<std::size_t>(gskin)], "joints");
    joint_count = j && j->is_array() ? j->size() : 0;
  }
  // Pre-scan: UV channels, colours, morph target count.
  int uv_channels = 0;
  bool any_color = false;
  std::size_t targets = std::numeric_limits<std::size_t>::max();
  for (const Json& p : *prims) {
    const Json* attrs = member(p, "attributes");
    if (!attrs || !attrs->is_object()) continue;
    for (int c = 0; c < kMaxTexcoords; ++c)
      if (member(*attrs, ("TEXCOORD_" + std::to_string(c)).c_str())) uv_channels = std::max(uv_channels, c + 1);
    any_color = any_color || member(*attrs, "COLOR_0");
    std::uint64_t mode = 4;
    if (member(p, "mode") && as_uint(member(p, "mode"), mode) && mode < 4) continue;  // points / lines: no morphs
    const Json* t = member(p, "targets");
    targets = std::min(targets, t && t->is_array() ? t->size() : std::size_t{0});
  }
  if (targets == std::numeric_limits<std::size_t>::max()) targets = 0;
  if (targets > kMaxMorphTargets) {
    warning("gltf.morph", mpath, std::to_string(targets) + " morph targets; more than " +
                                     std::to_string(kMaxMorphTargets) + " are not read");
    targets = 0;
  }
  std::vector<float> default_weights(targets, 0.f);
  if (const Json* w = member(gmesh, "weights"); w && targets > 0 && !num_array(w, targets, default_weights.data()))
    default_weights.assign(targets, 0.f);

  Mesh mesh;
  mesh.uvs.assign(static_cast<std::size_t>(uv_channels), {});
  Morph morph;
  morph.dpos.assign(targets, {});
  morph.dnor.assign(targets, {});
  std::vector<std::array<std::uint16_t, 4>> joint_idx;
  std::vector<Vec4> joint_w;
  bool need_rest_joint = false;
  std::uint32_t max_inf = 0, src_max_inf = 0;
  Shape shape;
  std::int32_t line_material = kNone;
  std::map<std::string, std::uint32_t> group_base;  // attribute set → first render vertex
  const bool flip_all = flip != (axes_flip_winding(axes_) != axes_flip_winding(Axes::kGL));
  const std::int32_t material_count = static_cast<std::int32_t>(scene_.materials.size());

  for (std::size_t pi = 0; pi < prims->size(); ++pi) {
    const Json& p = (*prims)[pi];
    const std::string ppath = mpath + "/primitives/" + std::to_string(pi);
    std::uint64_t mode = 4;
    if (member(p, "mode") && (!as_uint(member(p, "mode"), mode) || mode > 6)) {
      error("gltf.mode", ppath + "/mode", "not 0..6; primitive dropped");
      continue;
    }
    if (mode == 0) {
      warning("gltf.points", ppath, "POINTS primitive dropped (asekit has no point clouds)");
      continue;
    }
    const Json* attrs = member(p, "attributes");
    if (!attrs || !attrs->is_object() || !member(*attrs, "POSITION")) {
      error("gltf.mesh", ppath + "/attributes", "no POSITION; primitive dropped");
      continue;
    }
    std::vector<float> pos;
    int comps = 0;
    std::size_t n = 0;
    if (!read_accessor(member(*attrs, "POSITION"), ppath + "/attributes/POSITION", pos, comps, n)) continue;
    if (comps != 3) {
      error("gltf.accessor", ppath + "/attributes/POSITION", "not VEC3; primitive dropped");
      continue;
    }
    if (rebind != Mat4(1.f))
      for (std::size_t v = 0; v + 2 < pos.size(); v += 3) {
        const Vec3 q = transform_point(unbind, Vec3(pos[v], pos[v + 1], pos[v + 2]));
        pos[v] = q.x, pos[v + 1] = q.y, pos[v + 2] = q.z;
      }
    if (n > std::numeric_limits<std::uint32_t>::max() / 2) continue;
    std::vector<std::uint32_t> idx;
    if (const Json* ij = member(p, "indices")) {
      std::size_t ni = 0;
      int ic = 0;
      if (!read_accessor(ij, ppath + "/indices", idx, ic, ni, true)) continue;
      if (ic != 1) {
        error("gltf.accessor", ppath + "/indices", "not SCALAR; primitive dropped");
        continue;
      }
      const auto bad = std::find_if(idx.begin(), idx.end(), [&](std::uint32_t v) { return v >= n; });
      if (bad != idx.end()) {
        error("gltf.index-range", ppath + "/indices",
              "index " + std::to_string(*bad) + " at " + std::to_string(bad - idx.begin()) + " is past the " +
                  std::to_string(n) + " vertices; primitive dropped");
        continue;
      }
    } else {
      if (!charge(n * 4, ppath)) continue;
      idx.resize(n);
      for (std::size_t k = 0; k < n; ++k) idx[k] = static_cast<std::uint32_t>(k);
    }
    auto position = [&](std::uint32_t v) { return Vec3(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]); };
    if (mode == 1 || mode == 2 || mode == 3) {
      // Lines → a Shape of the node: LINES segments sharing ends are chained.
      if (!charge(idx.size() * sizeof(Vec3), ppath)) continue;
      std::uint64_t lm = 0;
      if (line_material == kNone && as_uint(member(p, "material"), lm) && lm < static_cast<std::uint64_t>(material_count))
        line_material = static_cast<std::int32_t>(lm);
      if (mode == 1) {
        for (std::size_t k = 0; k + 1 < idx.size(); k += 2) {
          if (k == 0 || idx[k] != idx[k - 1]) shape.lines.emplace_back().points.push_back(cp(position(idx[k])));
          shape.lines.back().points.push_back(cp(position(idx[k + 1])));
        }
      } else if (!idx.empty()) {
        Shape::Line line;
        for (const std::uint32_t v : idx) line.points.push_back(cp(position(v)));
        line.closed = mode == 2;
        shape.lines.push_back(std::move(line));
      }
      continue;
    }
    // Triangles in accessor vertex indices, counter-clockwise as glTF says.
    std::vector<std::uint32_t> tris;
    if (!charge(idx.size() * 3 * 4, ppath)) continue;
    if (mode == 4) {
      if (idx.size() % 3 != 0)
        warning("gltf.mesh", ppath + "/indices", std::to_string(idx.size()) + " indices is not a multiple of 3; the rest dropped");
      tris.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() - idx.size() % 3));
    } else {
      for (std::size_t k = 0; k + 2 < idx.size(); ++k) {
        std::uint32_t a, b, c;
        if (mode == 5) {
          a = idx[k], b = idx[k + 1 + k % 2], c = idx[k + 2 - k % 2];
        } else {
          a = idx[0], b = idx[k + 1], c = idx[k + 2];
        }
        if (a == b || b == c || a == c) continue;  // stitching triangles of strips
        tris.insert(tris.end(), {a, b, c});
      }
    }
    // Render vertices: a primitive with normals shares its vertex set with
    // earlier primitives that use the same attributes (asekit's exports);
    // without normals every corner gets its own vertex and the face's normal,
    // as glTF's flat-normal rule requires.
    const bool has_normals = member(*attrs, "NORMAL") != nullptr;
    std::vector<float> nor;
    if (has_normals) {
      std::size_t nn = 0;
      int nc = 0;
      if (!read_accessor(member(*attrs, "NORMAL"), ppath + "/attributes/NORMAL", nor, nc, nn) || nc != 3 || nn != n) {
        error("gltf.accessor", ppath + "/attributes/NORMAL", "unusable (not VEC3 or count differs); primitive dropped");
        continue;
      }
      if (rebind != Mat4(1.f))
        for (std::size_t v = 0; v + 2 < nor.size(); v += 3) {
          const Vec3 q = glm::normalize(unbind_n * Vec3(nor[v], nor[v + 1], nor[v + 2]));
          if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) nor[v] = q.x, nor[v + 1] = q.y, nor[v + 2] = q.z;
        }
    }
    const std::string group = attrs->dump(-1, ' ', false, Json::error_handler_t::replace) + "|" +
                              (member(p, "targets") ? member(p, "targets")->dump(-1, ' ', false, Json::error_handler_t::replace) : "");
    std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
    std::vector<std::uint32_t> src;  // new render vertices: accessor vertex of each
    bool shared = false;
    if (has_normals) {
      if (auto it = group_base.find(group); it != group_base.end()) {
        base = it->second;
        shared = true;
      } else {
        src.resize(n);
        for (std::size_t k = 0; k < n; ++k) src[k] = static_cast<std::uint32_t>(k);
        group_base.emplace(group, base);
      }
    } else {
      src = tris;
    }
    if (!shared) {
      if (!charge(src.size() * (sizeof(Vec3) * 2 + 4 + static_cast<std::size_t>(uv_channels) * 8 + 16 +
                                targets * 24 + (gskin >= 0 ? 24 : 0)),
                  ppath))
        continue;
      // Optional attributes; a bad one is dropped with an error, the primitive kept.
      auto optional = [&](const char* name, int want_comps, std::vector<float>& out, int* got = nullptr) {
        out.clear();
        const Json* a = member(*attrs, name);
        if (!a) return false;
        std::size_t cnt = 0;
        int c = 0;
        const std::string apath = ppath + "/attributes/" + name;
        if (!read_accessor(a, apath, out, c, cnt)) return false;
        if (cnt != n || (want_comps > 0 && c != want_comps) || (want_comps == 0 && c != 3 && c != 4)) {
          error("gltf.accessor", apath, "count or type does not match POSITION; attribute dropped");
          out.clear();
          return false;
        }
        if (got) *got = c;
        return true;
      };
      std::vector<std::vector<float>> uv(static_cast<std::size_t>(uv_channels));
      for (int c = 0; c < uv_channels; ++c) optional(("TEXCOORD_" + std::to_string(c)).c_str(), 2, uv[static_cast<std::size_t>(c)]);
      std::vector<float> col;
      int col_comps = 4;
      optional("COLOR_0", 0, col, &col_comps);
      for (std::size_t r = 0; r < src.size(); ++r) {
        const std::uint32_t v = src[r];
        mesh.positions.push_back(cp(position(v)));
        Vec3 normal;
        if (has_normals) {
          normal = Vec3(nor[v * 3], nor[v * 3 + 1], nor[v * 3 + 2]);
        } else {
          const std::size_t t0 = r - r % 3;
          normal = glm::cross(position(src[t0 + 1]) - position(src[t0]), position(src[t0 + 2]) - position(src[t0]));
        }
        mesh.normals.push_back(safe_normalize(cp(normal), cp(Vec3(0.f, 1.f, 0.f))));
        mesh.source_vertex.push_back(v);
        for (int c = 0; c < uv_channels; ++c) {
          const auto& u = uv[static_cast<std::size_t>(c)];
          mesh.uvs[static_cast<std::size_t>(c)].push_back(u.empty() ? Vec2(0.f) : cuv(Vec2(u[v * 2], u[v * 2 + 1])));
        }
        if (any_color) {
          Vec4 cv(1.f);
          if (!col.empty())
            for (int k = 0; k < col_comps; ++k) cv[k] = col[v * static_cast<std::size_t>(col_comps) + static_cast<std::size_t>(k)];
          mesh.colors.push_back(cv);
        }
      }
      mesh.source_vertices += static_cast<std::uint32_t>(has_normals ? n : src.size());
      // Morph target deltas.
      const Json* tj = member(p, "targets");
      for (std::size_t k = 0; k < targets; ++k) {
        const Json& target = (*tj)[k];
        const std::string tpath = ppath + "/targets/" + std::to_string(k);
        std::vector<float> d;
        for (int which = 0; which < 2; ++which) {
          const char* name = which == 0 ? "POSITION" : "NORMAL";
          auto& dst = which == 0 ? morph.dpos[k] : morph.dnor[k];
          dst.resize(base, Vec3(0.f));
          std::size_t cnt = 0;
          int c = 0;
          const Json* a = member(target, name);
          const bool ok = a && read_accessor(a, tpath + "/" + name, d, c, cnt) && c == 3 && cnt == n;
          if (a && !ok) error("gltf.accessor", tpath + "/" + name, "unusable morph target attribute; zero used");
          for (const std::uint32_t v : src) dst.push_back(ok ? cp(Vec3(d[v * 3], d[v * 3 + 1], d[v * 3 + 2])) : Vec3(0.f));
        }
      }
      // Skin influences: every JOINTS_k / WEIGHTS_k set, merged per joint, the 4 largest kept.
      if (gskin >= 0) {
        std::vector<std::vector<std::uint32_t>> js;
        std::vector<std::vector<float>> ws;
        for (int s = 0; s < 4; ++s) {
          const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
          const Json* ja = member(*attrs, jn.c_str());
          const Json* wa = member(*attrs, wn.c_str());
          if (!ja || !wa) break;
          std::vector<std::uint32_t> j;
          std::vector<float> w;
          std::size_t cj = 0, cw = 0;
          int kj = 0, kw = 0;
          if (!read_accessor(ja, ppath + "/attributes/" + jn, j, kj, cj, true) ||
              !read_accessor(wa, ppath + "/attributes/" + wn, w, kw, cw) || kj != 4 || kw != 4 || cj != n || cw != n) {
            error("gltf.skin", ppath + "/attributes/" + jn, "joints / weights unusable; influences dropped");
            break;
          }
          js.push_back(std::move(j));
          ws.push_back(std::move(w));
        }
        bool reported = false;
        std::vector<std::pair<float, std::uint32_t>> cur;
        for (const std::uint32_t v : src) {
          cur.clear();
          for (std::size_t s = 0; s < js.size(); ++s)
            for (std::size_t k = 0; k < 4; ++k) {
              const std::uint32_t j = js[s][v * 4 + k];
              const float w = ws[s][v * 4 + k];
              if (!(w > 0.f) || !std::isfinite(w)) continue;
              if (j >= joint_count || j > 65535) {
                if (!reported)
                  error("gltf.skin", ppath + "/attributes/JOINTS_" + std::to_string(s),
                        "joint " + std::to_string(j) + " past the skin's " + std::to_string(joint_count) +
                            " joints; such influences dropped");
                reported = true;
                continue;
              }
              auto same = std::find_if(cur.begin(), cur.end(), [&](const auto& e) { return e.second == j; });
              if (same != cur.end()) same->first += w;
              else cur.emplace_back(w, j);
            }
          src_max_inf = std::max(src_max_inf, static_cast<std::uint32_t>(cur.size()));
          std::sort(cur.begin(), cur.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
          if (cur.size() > 4) cur.resize(4);
          float sum = 0.f;
          for (const auto& e : cur) sum += e.first;
          std::array<std::uint16_t, 4> ji{0, 0, 0, 0};
          Vec4 wi(0.f);
          if (cur.empty() || !(sum > 0.f) || !std::isfinite(sum)) {
            need_rest_joint = true;
            ji[0] = 0xFFFF;  // patched to the rest joint below
            wi[0] = 1.f;
          } else {
            max_inf = std::max(max_inf, static_cast<std::uint32_t>(cur.size()));
            for (std::size_t k = 0; k < cur.size(); ++k) {
              ji[k] = static_cast<std::uint16_t>(cur[k].second);
              wi[static_cast<int>(k)] = cur[k].first / sum;
            }
          }
          joint_idx.push_back(ji);
          joint_w.push_back(wi);
        }
      }
    }
    // Triangles into render vertices.
    Submesh sm;
    sm.first_index = static_cast<std::uint32_t>(mesh.indices.size());
    std::uint64_t mat = 0;
    if (const Json* mj = member(p, "material")) {
      if (!as_uint(mj, mat) || mat >= static_cast<std::uint64_t>(material_count))
        error("gltf.index", ppath + "/material", "not a material index; no material");
      else if (!wire_material_[mat])  // asekit's stand-in for "no material, drawn in the wire colour" stays none
        sm.material = static_cast<std::int32_t>(mat);
    }
    for (std::size_t k = 0; k + 2 < tris.size(); k += 3) {
      std::uint32_t a, b, c;
      if (has_normals) a = base + tris[k], b = base + tris[k + 1], c = base + tris[k + 2];
      else a = base + static_cast<std::uint32_t>(k), b = a + 1, c = a + 2;
      mesh.indices.push_back(a);
      mesh.indices.push_back(flip_all ? c : b);
      mesh.indices.push_back(flip_all ? b : c);
    }
    sm.index_count = static_cast<std::uint32_t>(mesh.indices.size()) - sm.first_index;
    mesh.source_faces += sm.index_count / 3;
    if (sm.index_count > 0) mesh.submeshes.push_back(sm);
  }
  if (!shape.lines.empty()) {
    result.second = static_cast<std::int32_t>(scene_.shapes.size());
    scene_.shapes.push_back(std::move(shape));
    shape_material_.push_back(line_material);
  }
  if (mesh.indices.empty()) return result;
  for (const Vec3& p : mesh.positions) mesh.bounds.add(p);
  // Default morph weights shape the rest mesh.
  for (std::size_t k = 0; k < targets; ++k) {
    if (default_weights[k] == 0.f) continue;
    for (std::size_t v = 0; v < mesh.positions.size() && v < morph.dpos[k].size(); ++v)
      mesh.positions[v] += default_weights[k] * morph.dpos[k][v];
  }
  const auto mi = static_cast<std::int32_t>(scene_.meshes.size());
  if (gskin >= 0) {
    const std::string spath = "/skins/" + std::to_string(gskin);
    const Json& gs = array("skins")[static_cast<std::size_t>(gskin)];
    Skin skin;
    skin.mesh = mi;
    const Json* joints = member(gs, "joints");
    std::vector<float> ibm;
    int ic = 0;
    std::size_t icount = 0;
    if (const Json* ij = member(gs, "inverseBindMatrices")) {
      if (!read_accessor(ij, spath + "/inverseBindMatrices", ibm, ic, icount) || ic != 16 || icount < joint_count) {
        error("gltf.skin", spath + "/inverseBindMatrices", "unusable or fewer than the joints; identity used");
        ibm.clear();
      }
    }
    std::int32_t rest = kNone;
    for (std::size_t k = 0; k < joint_count; ++k) {
      std::uint64_t j = 0;
      std::int32_t node = kNone;
      if (!as_uint(&(*joints)[k], j) || j >= gcount_) {
        error("gltf.index", spath + "/joints/" + std::to_string(k), "not a node index; rest joint used");
      } else {
        node = scene_of_[static_cast<std::size_t>(j)];
      }
      Mat4 m(1.f);
      if (node != kNone && !ibm.empty()) {
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m[c][r] = ibm[k * 16 + static_cast<std::size_t>(c * 4 + r)];
        m = m * rebind;
        if (!finite(m)) m = Mat4(1.f);
      }
      if (node == kNone && rest == kNone) rest = static_cast<std::int32_t>(k);
      skin.joints.push_back(node);
      skin.offsets.push_back(node == kNone ? Mat4(1.f) : cm(m));
    }
    if (need_rest_joint && rest == kNone) {
      rest = static_cast<std::int32_t>(skin.joints.size());
      skin.joints.push_back(kNone);
      skin.offsets.push_back(Mat4(1.f));
    }
    for (auto& ji : joint_idx)
      if (ji[0] == 0xFFFF) ji[0] = static_cast<std::uint16_t>(rest);
    if (skin.joints.size() <= 65536 && joint_idx.size() == mesh.positions.size()) {
      skin.joint_indices = std::move(joint_idx);
      skin.joint_weights = std::move(joint_w);
      skin.max_influences = max_inf;
      skin.source_max_influences = src_max_inf;
      mesh.skin = static_cast<std::int32_t>(scene_.skins.size());
      scene_.skins.push_back(std::move(skin));
    } else {
      error("gltf.skin", spath, "skin not usable with mesh " + std::to_string(gm) + "; mesh kept unskinned");
    }
  }
  scene_.meshes.push_back(std::move(mesh));
  morph_.push_back(std::move(morph));
  morph_count_.push_back(targets);
  result.first = mi;
  return result;
}

void Importer::attach_content() {
  const Json& nodes = array("nodes");
  const std::size_t mesh_count = array("meshes").size(), skin_count = array("skins").size();
  // Skin joints are bones unless extras say otherwise.
  for (const Json& skin : array("skins")) {
    const Json* joints = member(skin, "joints");
    if (!joints || !joints->is_array()) continue;
    for (const Json& j : *joints) {
      std::uint64_t g = 0;
      if (!as_uint(&j, g) || g >= gcount_ || scene_of_[static_cast<std::size_t>(g)] == kNone) continue;
      const auto si = static_cast<std::size_t>(scene_of_[static_cast<std::size_t>(g)]);
      if (!explicit_kind_[si]) scene_.nodes[si].kind = NodeKind::kBone;
    }
  }
  mesh_of_node_.assign(gcount_, kNone);
  gmesh_of_node_.assign(gcount_, -1);
  for (std::size_t g = 0; g < gcount_; ++g) {
    const Json* mj = member(nodes[g], "mesh");
    if (!mj) continue;
    const std::string path = "/nodes/" + std::to_string(g);
    std::uint64_t gm = 0, gs = 0;
    if (!as_uint(mj, gm) || gm >= mesh_count) {
      error("gltf.index", path + "/mesh", "not a mesh index; ignored");
      continue;
    }
    std::int64_t skin = -1;
    if (const Json* sj = member(nodes[g], "skin")) {
      if (as_uint(sj, gs) && gs < skin_count) skin = static_cast<std::int64_t>(gs);
      else error("gltf.index", path + "/skin", "not a skin index; mesh kept unskinned");
    }
    std::int32_t target = scene_of_[g];
    if (role_[g] == Kind::kSkinnedMesh) target = scene_of_[static_cast<std::size_t>(source_node_[g])];
    if (target == kNone) continue;
    const bool flip = skin < 0 && det3(gworld_[g]) < 0.f;
    const auto [mesh, shape] = build_mesh(gm, skin, flip);
    Node& node = scene_.nodes[static_cast<std::size_t>(target)];
    const bool explicit_kind = explicit_kind_[static_cast<std::size_t>(target)];
    if (mesh != kNone) {
      node.mesh = mesh;
      if (!explicit_kind) node.kind = NodeKind::kMesh;
    }
    if (shape != kNone) {
      node.shape = shape;
      // asekit draws shapes in the node's wireframe colour (its exports: an unlit line material).
      if (const std::int32_t lm = shape_material_[static_cast<std::size_t>(shape)]; lm != kNone && !node.wireframe_color)
        node.wireframe_color = scene_.materials[static_cast<std::size_t>(lm)].diffuse;
      if (!explicit_kind && mesh == kNone) node.kind = NodeKind::kShape;
    }
    mesh_of_node_[g] = mesh;
    gmesh_of_node_[g] = static_cast<std::int64_t>(gm);
  }
}

// ---- cameras and lights ----------------------------------------------------------

void Importer::import_cameras_lights() {
  const Json& nodes = array("nodes");
  const Json& cams = array("cameras");
  const Json* lights = nullptr;
  if (const Json* ext = member(doc_, "extensions"))
    if (const Json* lp = member(*ext, "KHR_lights_punctual")) lights = member(*lp, "lights");
  if (lights && !lights->is_array()) lights = nullptr;
  // glTF cameras / lights look down their node's −Z; asekit's (converted Max)
  // nodes look down −Y with −Z up: a node of glTF's own gets a child turned by
  // +90° about X (asekit's exports already carry that child, folded back here).
  const Mat4 view_fix = cm(glm::mat4_cast(glm::angleAxis(glm::half_pi<float>(), Vec3(1.f, 0.f, 0.f))));
  camera_nodes_.assign(cams.size(), {});
  camera_aspect_.assign(cams.size(), 0.0);
  light_nodes_.assign(lights ? lights->size() : 0, {});
  for (std::size_t g = 0; g < gcount_; ++g) {
    const Json& n = nodes[g];
    const std::string path = "/nodes/" + std::to_string(g);
    std::int32_t camera = kNone, light = kNone;
    std::uint64_t ci = 0, li = 0;
    if (const Json* cj = member(n, "camera")) {
      if (!as_uint(cj, ci) || ci >= cams.size()) {
        error("gltf.index", path + "/camera", "not a camera index; ignored");
      } else {
        const Json& c = cams[static_cast<std::size_t>(ci)];
        Camera cam;
        const std::string type = str(member(c, "type"));
        if (const Json* pj = member(c, "perspective"); pj && type != "orthographic") {
          const double yfov = as_num(member(*pj, "yfov"), 0.7854);
          cam.fov_y = static_cast<float>(yfov > 1e-4 && yfov < 3.14 ? yfov : 0.7854);
          const double aspect = as_num(member(*pj, "aspectRatio"), 0.0);
          camera_aspect_[static_cast<std::size_t>(ci)] = aspect > 0.0 ? aspect : 0.0;
          cam.fov_x = aspect > 0.0 ? static_cast<float>(2.0 * std::atan(std::tan(cam.fov_y * 0.5) * aspect)) : cam.fov_y;
          const double znear = as_num(member(*pj, "znear"), 0.1);
          cam.near_clip = static_cast<float>(znear > 0.0 && znear < 1e30 ? znear : 0.1);
          // No zfar is an infinite projection: a far plane well beyond the near one.
          const double zfar = as_num(member(*pj, "zfar"), std::max(1000.0, cam.near_clip * 1e6));
          cam.far_clip = static_cast<float>(zfar > cam.near_clip && zfar < 1e30 ? zfar : std::max(1000.0, cam.near_clip * 1e6));
        } else if (const Json* oj = member(c, "orthographic")) {
          warning("gltf.orthographic", "/cameras/" + std::to_string(ci),
                  "orthographic camera read as a perspective one (asekit cameras are perspective)");
          cam.near_clip = static_cast<float>(as_num(member(*oj, "znear"), 0.1));
          cam.far_clip = static_cast<float>(as_num(member(*oj, "zfar"), 1000.0));
        } else {
          error("gltf.camera", "/cameras/" + std::to_string(ci), "neither perspective nor orthographic; defaults used");
        }
        camera = static_cast<std::int32_t>(scene_.cameras.size());
        scene_.cameras.push_back(cam);
      }
    }
    if (const Json* ext = member(n, "extensions"))
      if (const Json* lp = member(*ext, "KHR_lights_punctual")) {
        if (!lights || !as_uint(member(*lp, "light"), li) || li >= lights->size()) {
          error("gltf.index", path + "/extensions/KHR_lights_punctual/light", "not a light index; ignored");
        } else {
          const Json& l = (*lights)[static_cast<std::size_t>(li)];
          Light out;
          const std::string type = str(member(l, "type"));
          if (type == "directional") out.type = LightType::kDirectional;
          else if (type == "spot") out.type = LightType::kSpot;
          else if (type != "point")
            warning("gltf.light", "/extensions/KHR_lights_punctual/lights/" + std::to_string(li), "unknown type; point used");
          float v[3];
          if (num_array(member(l, "color"), 3, v)) out.color = Vec3(v[0], v[1], v[2]);
          out.intensity = static_cast<float>(as_num(member(l, "intensity"), 1.0));
          if (const Json* sp = member(l, "spot")) {
            out.hotspot = static_cast<float>(2.0 * as_num(member(*sp, "innerConeAngle"), 0.0));
            out.falloff = static_cast<float>(2.0 * as_num(member(*sp, "outerConeAngle"), glm::quarter_pi<double>()));
          } else if (out.type == LightType::kSpot) {
            out.hotspot = 0.f;
            out.falloff = glm::half_pi<float>();
          }
          if (const Json* ex = member(l, "extras"))
            if (const Json* en = member(*ex, "enabled"); en && en->is_boolean()) out.enabled = en->get<bool>();
          light = static_cast<std::int32_t>(scene_.lights.size());
          scene_.lights.push_back(out);
        }
      }
    if (camera == kNone && light == kNone) continue;
    std::int32_t target;
    if (role_[g] == Kind::kCamera || role_[g] == Kind::kLight) {
      target = scene_of_[static_cast<std::size_t>(gparent_[g])];
    } else if (scene_of_[g] == kNone) {
      continue;
    } else {
      Node child;
      child.name = scene_.nodes[static_cast<std::size_t>(scene_of_[g])].name + ".view";
      child.parent = scene_of_[g];
      child.local = view_fix;
      target = static_cast<std::int32_t>(scene_.nodes.size());
      scene_.nodes.push_back(std::move(child));
      explicit_kind_.push_back(false);
    }
    Node& node = scene_.nodes[static_cast<std::size_t>(target)];
    if (camera != kNone) node.camera = camera, camera_nodes_[static_cast<std::size_t>(ci)].push_back(target);
    if (light != kNone) node.light = light, light_nodes_[static_cast<std::size_t>(li)].push_back(target);
    if (!explicit_kind_[static_cast<std::size_t>(target)]) node.kind = camera != kNone ? NodeKind::kCamera : NodeKind::kLight;
  }
}

// ---- animation -------------------------------------------------------------------

void Importer::import_animations() {
  const Json& anims = array("animations");
  for (std::size_t ai = 0; ai < anims.size(); ++ai) {
    const Json& an = anims[ai];
    const std::string apath = "/animations/" + std::to_string(ai);
    Clip clip;
    // A name written as "" is kept (asekit's exports of unnamed ASE clips).
    clip.name = member(an, "name") ? str(member(an, "name")) : "animation" + std::to_string(ai);
    if (const Json* ex = member(an, "extras"); ex && ex->is_object()) {
      Json other = *ex;
      other.erase("asekit");
      if (!other.empty()) clip.extras_json = other.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
    double start = 0.0, end = -1.0;
    if (const Json* ax = asekit_extras(an)) {
      // A timeline beyond ~30 years is not a real clip: ignored.
      start = as_num(member(*ax, "start_s"), 0.0);
      end = as_num(member(*ax, "end_s"), -1.0);
      if (!(std::abs(start) < 1e9)) start = 0.0;
      if (!(std::abs(end) < 1e9)) end = -1.0;
    }
    double last = 0.0;
    const Json* samplers = member(an, "samplers");
    const Json* channels = member(an, "channels");
    if (!samplers || !samplers->is_array() || !channels || !channels->is_array()) {
      error("gltf.animation", apath, "channels / samplers missing; animation dropped");
      continue;
    }
    std::unordered_map<std::int32_t, std::size_t> track_of;
    Curves curves;
    for (std::size_t ci = 0; ci < channels->size(); ++ci) {
      const Json& ch = (*channels)[ci];
      const std::string cpath = apath + "/channels/" + std::to_string(ci);
      std::uint64_t si = 0, gnode = 0;
      const Json* target = member(ch, "target");
      if (!as_uint(member(ch, "sampler"), si) || si >= samplers->size()) {
        error("gltf.index", cpath + "/sampler", "not a sampler index; channel dropped");
        continue;
      }
      const std::string tpath = target ? str(member(*target, "path")) : std::string();
      // KHR_animation_pointer: camera / light settings (what asekit's exporter writes).
      Setting setting;
      if (tpath == "pointer") {
        const Json* ext = member(*target, "extensions");
        const Json* kp = ext ? member(*ext, "KHR_animation_pointer") : nullptr;
        const std::string pointer = kp ? str(member(*kp, "pointer")) : std::string();
        setting = parse_pointer(pointer);
        if (setting.field == SettingField::kNone) {
          warning("gltf.animation", cpath + "/target", "pointer " + show(pointer) + " not supported; channel dropped");
          continue;
        }
      } else if (!target || !as_uint(member(*target, "node"), gnode) || gnode >= gcount_) {
        warning("gltf.animation", cpath + "/target", "no target node; channel dropped");
        continue;
      }
      const bool is_pointer = tpath == "pointer";
      const int comps_want = tpath == "translation" || tpath == "scale" ? 3
                             : tpath == "rotation"                      ? 4
                             : tpath == "weights"                       ? 1
                             : is_pointer                               ? (setting.field == SettingField::kColor ? 3 : 1)
                                                                        : 0;
      if (comps_want == 0) {
        warning("gltf.animation", cpath + "/target/path", "path " + show(tpath) + " not supported; channel dropped");
        continue;
      }
      const std::int32_t node = is_pointer ? kNone : scene_of_[static_cast<std::size_t>(gnode)];
      if (node == kNone && tpath != "weights" && !is_pointer) {
        warning("gltf.animation", cpath, "targets a folded asekit helper node; channel dropped");
        continue;
      }
      const Json& s = (*samplers)[static_cast<std::size_t>(si)];
      const std::string spath = apath + "/samplers/" + std::to_string(si);
      const std::string interp = member(s, "interpolation") ? str(member(s, "interpolation")) : "LINEAR";
      if (interp != "LINEAR" && interp != "STEP" && interp != "CUBICSPLINE") {
        error("gltf.animation", spath + "/interpolation", "not LINEAR, STEP or CUBICSPLINE; channel dropped");
        continue;
      }
      const bool cubic = interp == "CUBICSPLINE";
      std::vector<float> times, values;
      int tc = 0, vc = 0;
      std::size_t nt = 0, nv = 0;
      if (!read_accessor(member(s, "input"), spath + "/input", times, tc, nt) ||
          !read_accessor(member(s, "output"), spath + "/output", values, vc, nv))
        continue;
      bool increasing = tc == 1;
      for (std::size_t k = 0; increasing && k < nt; ++k)
        increasing = std::abs(times[k]) < 1e9f && (k == 0 || times[k] >= times[k - 1]);
      if (!increasing) {
        error("gltf.animation", spath + "/input", "times not scalar, finite and increasing; channel dropped");
        continue;
      }
      std::size_t per_key = 1;  // values per key time
      if (tpath == "weights") {
        per_key = gmesh_of_node_.empty() || gmesh_of_node_[static_cast<std::size_t>(gnode)] < 0 ||
                          mesh_of_node_[static_cast<std::size_t>(gnode)] == kNone
                      ? 0
                      : morph_count_[static_cast<std::size_t>(mesh_of_node_[static_cast<std::size_t>(gnode)])];
        if (per_key == 0) {
          warning("gltf.morph", cpath, "weights channel on a node without (readable) morph targets; dropped");
          continue;
        }
      }
      const std::size_t need = nt * per_key * (cubic ? 3 : 1);
      if (vc != comps_want || nv != need) {
        error("gltf.animation", spath + "/output",
              std::to_string(nv) + " outputs of " + std::to_string(vc) + " components for " + std::to_string(nt) +
                  " keys; expected " + std::to_string(need) + " of " + std::to_string(comps_want) + "; channel dropped");
        continue;
      }
      last = std::max(last, static_cast<double>(times[nt - 1]));
      const std::size_t stride = per_key * static_cast<std::size_t>(comps_want);
      // The value of component block `e` (per_key × comps) of key k, or its
      // tangents for CUBICSPLINE: [in-tangent, value, out-tangent] per key.
      auto at = [&](std::size_t k, int part, std::size_t e) {
        return values[(k * (cubic ? 3u : 1u) + (cubic ? static_cast<std::size_t>(part) : 0u)) * stride + e];
      };
      // Sample times (and for CUBICSPLINE the resampled values) per element.
      std::vector<float> st;
      std::vector<float> sv;  // st.size() × stride
      if (!cubic) {
        st = times;
        sv.resize(nt * stride);
        for (std::size_t k = 0; k < nt; ++k)
          for (std::size_t e = 0; e < stride; ++e) sv[k * stride + e] = at(k, 1, e);
      } else {
        if (!charge(nt * kCubicSteps * (stride + 1) * 4, spath)) continue;
        for (std::size_t k = 0; k + 1 < nt; ++k) {
          const float dt = times[k + 1] - times[k];
          for (int q = 0; q < kCubicSteps; ++q) {
            const float u = static_cast<float>(q) / kCubicSteps, u2 = u * u, u3 = u2 * u;
            st.push_back(times[k] + u * dt);
            for (std::size_t e = 0; e < stride; ++e)
              sv.push_back((2 * u3 - 3 * u2 + 1) * at(k, 1, e) + (u3 - 2 * u2 + u) * dt * at(k, 2, e) +
                           (-2 * u3 + 3 * u2) * at(k + 1, 1, e) + (u3 - u2) * dt * at(k + 1, 0, e));
          }
        }
        st.push_back(times[nt - 1]);
        for (std::size_t e = 0; e < stride; ++e) sv.push_back(at(nt - 1, 1, e));
      }
      const Interp mode = interp == "STEP" ? Interp::kStep : Interp::kLinear;
      if (is_pointer) {
        if (mode == Interp::kStep) warning("gltf.animation", cpath, "STEP settings are interpolated linearly");
        Curve& c = curves[{setting.light, setting.index}][static_cast<std::size_t>(setting.field)];
        c.times.clear();
        for (const float t : st) c.times.push_back(static_cast<float>(t + start));
        c.values = std::move(sv);
        c.comps = comps_want;
        continue;
      }
      if (tpath == "weights") {
        const auto mi = static_cast<std::size_t>(mesh_of_node_[static_cast<std::size_t>(gnode)]);
        Mesh& mesh = scene_.meshes[mi];
        if (!mesh.snapshots.empty()) {
          warning("gltf.morph", cpath, "the mesh already has snapshots from another weights channel; dropped");
          continue;
        }
        if (cubic) warning("gltf.morph", cpath, "CUBICSPLINE weights: snapshots at the resampled times");
        if (mode == Interp::kStep) warning("gltf.morph", cpath, "STEP weights: snapshots are blended linearly");
        const std::size_t nvtx = mesh.positions.size();
        if (!charge(st.size() * nvtx * sizeof(Vec3) * 2, cpath)) continue;
        const Morph& m = morph_[mi];
        for (std::size_t k = 0; k < st.size(); ++k) {
          Mesh::Snapshot snap;
          snap.time_s = st[k] + start;
          snap.positions = mesh.positions;
          snap.normals = mesh.normals;
          std::vector<Vec3> dn(nvtx, Vec3(0.f));
          bool any_normal = false;
          for (std::size_t t = 0; t < per_key; ++t) {
            const float w = sv[k * stride + t];
            if (w == 0.f || !std::isfinite(w)) continue;
            for (std::size_t v = 0; v < nvtx && v < m.dpos[t].size(); ++v) snap.positions[v] += w * m.dpos[t][v];
            for (std::size_t v = 0; v < nvtx && v < m.dnor[t].size(); ++v) {
              dn[v] += w * m.dnor[t][v];
              any_normal = true;
            }
          }
          if (any_normal)
            for (std::size_t v = 0; v < nvtx; ++v) snap.normals[v] = safe_normalize(mesh.normals[v] + dn[v], mesh.normals[v]);
          mesh.snapshots.push_back(std::move(snap));
        }
        continue;
      }
      // A stretch chain's parts animate one node: ".stretch" carries the
      // scale and its axis, ".unstretch" only that axis's inverse.
      const Kind part = role_[static_cast<std::size_t>(gnode)];
      if (part == Kind::kUnstretch) continue;
      const std::size_t gtop =
          part == Kind::kStretch ? static_cast<std::size_t>(chain_top_[static_cast<std::size_t>(gnode)]) : static_cast<std::size_t>(gnode);
      auto [it, inserted] = track_of.try_emplace(node, clip.tracks.size());
      if (inserted) {
        NodeTracks t;
        t.node = node;
        const NodeTrs& trs = trs_[gtop];
        if (trs.from_matrix) {
          const TransformParts p = decompose(to_max_matrix(Axes::kGL, glocal_[gtop]));
          t.rest_position = p.position, t.rest_rotation = p.rotation, t.rest_scale = p.scale;
          warning("gltf.animation", cpath, "animated node has a matrix (glTF requires TRS); rest values decomposed");
        } else {
          t.rest_position = max_point(trs.t);
          t.rest_rotation = max_rotation(trs.r);
          t.rest_scale = max_scale(trs.s);
        }
        if (const std::int32_t mid = chain_stretch_[gtop]; mid != kNone) {
          const NodeTrs& m = trs_[static_cast<std::size_t>(mid)];
          t.rest_scale = max_scale(m.s);
          t.rest_scale_axis = max_rotation(m.r);
        }
        clip.tracks.push_back(std::move(t));
      }
      NodeTracks& t = clip.tracks[it->second];
      const std::size_t ns = st.size();
      if (tpath == "rotation") {
        QuatTrack q;
        q.interp = mode;
        q.times_s.reserve(ns);
        Quat prev(1.f, 0.f, 0.f, 0.f);
        for (std::size_t k = 0; k < ns; ++k) {
          const float* v = &sv[k * 4];
          Quat g(v[3], v[0], v[1], v[2]);
          g = glm::length(g) > 1e-12f ? glm::normalize(g) : Quat(1.f, 0.f, 0.f, 0.f);
          Quat r = max_rotation(g);
          if (k > 0 && glm::dot(r, prev) < 0.f) r = -r;
          prev = r;
          q.times_s.push_back(static_cast<float>(st[k] + start));
          q.values.push_back(r);
        }
        (part == Kind::kStretch ? t.scale_axis : t.rotation) = std::move(q);
      } else if (part == Kind::kStretch && tpath == "translation") {
        continue;
      } else {
        Vec3Track tr;
        tr.interp = mode;
        for (std::size_t k = 0; k < ns; ++k) {
          const Vec3 v(sv[k * 3], sv[k * 3 + 1], sv[k * 3 + 2]);
          tr.times_s.push_back(static_cast<float>(st[k] + start));
          tr.values.push_back(tpath == "translation" ? max_point(v) : max_scale(v));
        }
        (tpath == "translation" ? t.position : t.scale) = std::move(tr);
      }
    }
    settings_tracks(curves, clip);
    clip.start_s = start;
    clip.end_s = end >= start ? end : start + last;
    scene_.animation.clips.push_back(std::move(clip));
  }
}

Setting Importer::parse_pointer(const std::string& p) const {
  Setting s;
  const auto index_then = [&](std::string_view prefix, std::size_t count, std::string& rest) {
    if (p.compare(0, prefix.size(), prefix) != 0) return false;
    std::size_t i = prefix.size(), n = 0;
    const std::size_t digits = i;
    while (i < p.size() && p[i] >= '0' && p[i] <= '9' && i - digits < 9) n = n * 10 + static_cast<std::size_t>(p[i++] - '0');
    if (i == digits || n >= count) return false;
    s.index = n;
    rest = p.substr(i);
    return true;
  };
  std::string rest;
  if (index_then("/cameras/", camera_nodes_.size(), rest)) {
    if (rest == "/perspective/yfov") s.field = SettingField::kYfov;
  } else if (index_then("/extensions/KHR_lights_punctual/lights/", light_nodes_.size(), rest)) {
    s.light = true;
    if (rest == "/color") s.field = SettingField::kColor;
    else if (rest == "/intensity") s.field = SettingField::kIntensity;
    else if (rest == "/spot/innerConeAngle") s.field = SettingField::kInner;
    else if (rest == "/spot/outerConeAngle") s.field = SettingField::kOuter;
  }
  return s;
}

// One SettingsTrack per node carrying an animated camera / light: a key at
// every time any of its curves has, the other settings at their static values.
void Importer::settings_tracks(const Curves& curves, Clip& clip) {
  for (const auto& entry : curves) {
    // Named references, not a structured binding: lambdas below capture them.
    const auto& key = entry.first;
    const auto& fields = entry.second;
    std::vector<float> times;
    for (const Curve& c : fields) times.insert(times.end(), c.times.begin(), c.times.end());
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    if (times.empty() || !charge(times.size() * sizeof(SettingsKey), "/animations")) continue;
    const auto& nodes = key.first ? light_nodes_[key.second] : camera_nodes_[key.second];
    for (const std::int32_t n : nodes) {
      const Node& node = scene_.nodes[static_cast<std::size_t>(n)];
      SettingsTrack track;
      track.node = n;
      for (const float t : times) {
        SettingsKey k;
        k.time_s = t;
        const auto has = [&](SettingField f) { return !fields[static_cast<std::size_t>(f)].times.empty(); };
        const auto get = [&](SettingField f, int c) { return curve_at(fields[static_cast<std::size_t>(f)], t, c); };
        if (!key.first && node.camera != kNone) {
          const Camera& cam = scene_.cameras[static_cast<std::size_t>(node.camera)];
          k.fov = cam.fov_x;
          if (has(SettingField::kYfov)) {
            // asekit's setting is the horizontal field of view.
            const double aspect = camera_aspect_[key.second];
            const float yfov = get(SettingField::kYfov, 0);
            k.fov = aspect > 0.0 ? static_cast<float>(2.0 * std::atan(std::tan(yfov * 0.5) * aspect)) : yfov;
          }
          k.near_clip = cam.near_clip;
          k.far_clip = cam.far_clip;
        } else if (key.first && node.light != kNone) {
          const Light& l = scene_.lights[static_cast<std::size_t>(node.light)];
          k.color = has(SettingField::kColor) ? Vec3(get(SettingField::kColor, 0), get(SettingField::kColor, 1),
                                                     get(SettingField::kColor, 2))
                                              : l.color;
          k.intensity = has(SettingField::kIntensity) ? get(SettingField::kIntensity, 0) : l.intensity;
          k.hotspot = has(SettingField::kInner) ? 2.f * get(SettingField::kInner, 0) : l.hotspot;
          k.falloff = has(SettingField::kOuter) ? 2.f * get(SettingField::kOuter, 0) : l.falloff;
        }
        track.keys.push_back(k);
      }
      clip.settings.push_back(std::move(track));
    }
  }
}

void Importer::import_time() {
  TimeInfo& t = scene_.time;
  double end_s = 0.0;
  for (const Clip& c : scene_.animation.clips) end_s = std::max(end_s, c.end_s);
  for (const Mesh& m : scene_.meshes)
    for (const Mesh::Snapshot& s : m.snapshots) end_s = std::max(end_s, s.time_s);
  t.last_frame = static_cast<int>(std::clamp(std::ceil(end_s * t.frames_per_second - 1e-6), 0.0, 2e9));
  const Json* asset = member(doc_, "asset");
  const Json* ax = asset ? asekit_extras(*asset) : nullptr;
  if (!ax) return;
  const double fps = as_num(member(*ax, "frames_per_second"), 0.0);
  const double tpf = as_num(member(*ax, "ticks_per_frame"), 0.0);
  const double first = as_num(member(*ax, "first_frame"), 0.0), lastf = as_num(member(*ax, "last_frame"), -1.0);
  if (fps > 0.0 && fps < 1e6) t.frames_per_second = fps;
  if (tpf >= 1.0 && tpf < 1e6) t.ticks_per_frame = static_cast<int>(tpf);
  if (std::abs(first) < 2e9) t.first_frame = static_cast<int>(first);
  if (lastf >= first && lastf < 2e9) t.last_frame = static_cast<int>(lastf);
  else t.last_frame = static_cast<int>(std::clamp(std::ceil(end_s * t.frames_per_second - 1e-6), 0.0, 2e9));
}

void Importer::finish_nodes() {
  const std::size_t n = scene_.nodes.size();
  std::vector<std::vector<std::int32_t>> kids(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = scene_.nodes[i].parent;
    if (p == kNone) scene_.roots.push_back(static_cast<std::int32_t>(i));
    else kids[static_cast<std::size_t>(p)].push_back(static_cast<std::int32_t>(i));
  }
  // Breadth-first from the roots: parents before children, no recursion.
  scene_.order = scene_.roots;
  for (std::size_t k = 0; k < scene_.order.size(); ++k)
    for (const std::int32_t c : kids[static_cast<std::size_t>(scene_.order[k])]) scene_.order.push_back(c);
  for (const std::int32_t oi : scene_.order) {
    Node& node = scene_.nodes[static_cast<std::size_t>(oi)];
    node.world = node.parent == kNone ? node.local : scene_.nodes[static_cast<std::size_t>(node.parent)].world * node.local;
    node.mirrored = det3(node.world) < 0.f;
    if (node.mesh != kNone) {
      node.source_vertices = scene_.meshes[static_cast<std::size_t>(node.mesh)].source_vertices;
      node.source_faces = scene_.meshes[static_cast<std::size_t>(node.mesh)].source_faces;
    }
  }
}

Scene Importer::run() {
  axes_ = opt_.axes;
  scene_.format = SourceFormat::kGltf;
  scene_.axes = axes_;
  if (!opt_.model_path.empty()) {
    scene_.source_path = opt_.model_path;
    model_dir_ = fs::path(opt_.model_path).parent_path().string();
    if (model_dir_.empty()) model_dir_ = ".";
  }
  if (!load_container()) return std::move(scene_);
  const Json* asset = member(doc_, "asset");
  const std::string version = asset ? str(member(*asset, "version")) : std::string();
  if (version.empty()) error("gltf.asset", "/asset/version", "missing; read as glTF 2.0");
  else if (version.rfind("2.", 0) != 0) error("gltf.asset", "/asset/version", "version " + show(version) + " is not 2.x; read as 2.0");
  static const std::set<std::string> kKnown = {"KHR_lights_punctual", "KHR_materials_specular", "KHR_texture_transform",
                                               "KHR_mesh_quantization"};
  if (const Json* req = member(doc_, "extensionsRequired"); req && req->is_array())
    for (const Json& e : *req)
      if (e.is_string() && !kKnown.count(e.get<std::string>()))
        warning("gltf.extension", "/extensionsRequired", "required extension " + show(e.get<std::string>()) +
                                                             " is not supported; what it changes is read wrongly or dropped");
  load_buffers();
  import_materials();
  read_nodes();
  build_hierarchy();
  attach_content();
  import_cameras_lights();
  import_animations();
  for (std::size_t m = 0; m < scene_.meshes.size(); ++m)
    if (morph_count_[m] > 0 && scene_.meshes[m].snapshots.empty())
      diags_.warning("gltf.morph", SourceLoc{},
                     "mesh " + std::to_string(m) + ": morph targets without a weights channel; the rest shape (default "
                                                   "weights applied) is kept");
  import_time();
  finish_nodes();
  for (std::size_t i = 0; i < files_.size(); ++i)
    if (files_[i].truncated())
      error("gltf.buffer-truncated", "/buffers", "an external buffer shrank while it was read; its data is not the file's");
  return std::move(scene_);
}

}  // namespace

bool looks_like_gltf(std::string_view bytes) {
  if (bytes.size() >= 4 && u32_at(bytes, 0) == kGlbMagic) return true;
  std::size_t i = bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  if (i >= bytes.size() || bytes[i] != '{') return false;
  return bytes.find("\"asset\"", i) != std::string_view::npos;
}

Scene import_gltf(std::string_view bytes, const ImportOptions& options, Diagnostics& diags) {
  try {
    return Importer(bytes, options, diags).run();
  } catch (const std::exception& e) {
    // Allocation failures, or a nlohmann type error this file failed to guard.
    diags.error("gltf.internal", SourceLoc{}, std::string("glTF import stopped: ") + e.what());
    Scene s;
    s.format = SourceFormat::kGltf;
    s.axes = options.axes;
    return s;
  }
}

}  // namespace asekit
