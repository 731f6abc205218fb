// glTF 2.0 bytes → gltf::Document (asekit/gltf/reader.h). The JSON is read
// with nlohmann-json after a depth check (its parser recurses); every number
// taken from it is checked before it sizes or indexes anything.
#include "asekit/gltf/reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <type_traits>

#include "asekit/core/path.h"
#include "asekit/core/text.h"

namespace asekit::gltf {
namespace {

namespace fs = std::filesystem;

std::string show(const std::string& s) { return "'" + printable(s) + "'"; }

std::uint32_t u32_at(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // glTF is little-endian, as are asekit's targets
  return v;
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

// One component of type T at p (unaligned), as a double; `normalized` maps an
// integer onto [0, 1] (unsigned: v / max) or [-1, 1] (signed: max(v / max, -1)).
template <typename T>
double load(const char* p, bool normalized) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if constexpr (std::is_integral_v<T>) {
    constexpr double kMax = std::numeric_limits<T>::max();
    if (normalized) return std::is_signed_v<T> ? std::max(v / kMax, -1.0) : v / kMax;
  }
  return v;
}

double read_component(const char* p, std::uint64_t type, bool normalized) {
  switch (type) {
    case kByte: return load<std::int8_t>(p, normalized);
    case kUByte: return load<std::uint8_t>(p, normalized);
    case kShort: return load<std::int16_t>(p, normalized);
    case kUShort: return load<std::uint16_t>(p, normalized);
    case kUInt: return load<std::uint32_t>(p, false);
    default: return load<float>(p, false);
  }
}

}  // namespace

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

bool has_scheme(std::string_view uri, std::string_view scheme) {
  if (uri.size() < scheme.size()) return false;
  for (std::size_t i = 0; i < scheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(uri[i])) != scheme[i]) return false;
  return true;
}

bool decode_data_uri(std::string_view uri, std::string& bytes, std::string& mime, std::string& why) {
  const std::size_t comma = uri.find(',');
  const std::string_view head = comma == std::string_view::npos ? uri : uri.substr(0, comma);
  constexpr std::string_view kBase64 = ";base64";
  if (comma == std::string_view::npos || head.size() < kBase64.size() ||
      head.substr(head.size() - kBase64.size()) != kBase64) {
    why = "data: URI without ';base64,'";
    return false;
  }
  if (!base64_decode(uri.substr(comma + 1), bytes)) {
    why = "invalid base64 in data: URI";
    return false;
  }
  mime.assign(head.substr(5, head.size() - 5 - kBase64.size()));
  return true;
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

bool Reader::parse_json(std::string_view text, std::int64_t base) {
  std::size_t where = 0;
  if (!nesting_ok(text, kMaxJsonDepth, where)) {
    const std::string msg = "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels; not read";
    if (doc_.glb) diags_.report_at_byte(Severity::kError, "gltf.json-depth", base + static_cast<std::int64_t>(where), msg);
    else diags_.error("gltf.json-depth", line_column(text, where), msg);
    return false;
  }
  try {
    doc_.json = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    const std::size_t pos = e.byte > 0 ? e.byte - 1 : 0;
    if (doc_.glb) diags_.report_at_byte(Severity::kError, "gltf.json", base + static_cast<std::int64_t>(pos), what);
    else diags_.error("gltf.json", line_column(text, pos), what);
    return false;
  } catch (const Json::exception& e) {
    // A number too large for a double (out_of_range 406): no position from
    // nlohmann, but it names the token, which is looked up in the text.
    const std::string what = e.what();
    std::size_t pos = quoted_token_offset(what, text);
    if (pos == std::string_view::npos) pos = 0;
    if (doc_.glb) diags_.report_at_byte(Severity::kError, "gltf.json", base + static_cast<std::int64_t>(pos), what);
    else diags_.error("gltf.json", line_column(text, pos), what);
    return false;
  }
  if (!doc_.json.is_object()) {
    diags_.error("gltf.json", SourceLoc{1, 1}, "the glTF JSON is not an object");
    return false;
  }
  return true;
}

bool Reader::read_json(std::string_view bytes) {
  doc_.input_bytes = bytes.size();
  if (bytes.size() >= 4 && u32_at(bytes, 0) == kGlbMagic) return read_glb(bytes);
  std::string_view text = bytes;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  return parse_json(text, 0);
}

bool Reader::read_glb(std::string_view bytes) {
  doc_.glb = true;
  if (bytes.size() < kGlbHeaderBytes + kChunkHeaderBytes) {
    diags_.report_at_byte(Severity::kError, "gltf.glb", 0,
                          "GLB of " + std::to_string(bytes.size()) + " bytes: shorter than its headers");
    return false;
  }
  const std::uint32_t version = u32_at(bytes, 4), length = u32_at(bytes, 8);
  if (version != kGlbVersion)
    diags_.report_at_byte(Severity::kError, "gltf.glb", 4, "GLB version " + std::to_string(version) + ", expected 2");
  std::string_view file = bytes;
  if (length > bytes.size())
    diags_.report_at_byte(Severity::kError, "gltf.glb", 8,
                          "GLB length " + std::to_string(length) + " is past the " + std::to_string(bytes.size()) +
                              " bytes present (truncated file)");
  else if (length < kGlbHeaderBytes + kChunkHeaderBytes)
    diags_.report_at_byte(Severity::kError, "gltf.glb", 8,
                          "GLB length " + std::to_string(length) + " is shorter than its headers; ignored");
  else if (length < bytes.size())
    file = file.substr(0, length);
  std::size_t at = kGlbHeaderBytes;
  std::string_view json;
  bool first = true;
  while (at + kChunkHeaderBytes <= file.size()) {
    const std::uint32_t len = u32_at(file, at), type = u32_at(file, at + 4);
    const std::size_t body = at + kChunkHeaderBytes;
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
    } else if (type == kChunkBin && !doc_.has_bin) {
      doc_.bin_chunk = file.substr(body, len);
      doc_.has_bin = true;
    }
    first = false;
    at = body + len;
    at += padding(at);  // chunks are 4-byte aligned; tolerate missing padding at the end
  }
  if (first) {
    diags_.report_at_byte(Severity::kError, "gltf.glb-chunk", 12, "GLB has no JSON chunk");
    return false;
  }
  return parse_json(json, static_cast<std::int64_t>(kGlbHeaderBytes + kChunkHeaderBytes));
}

const Json& Reader::array(const char* key) {
  const Json* v = member(doc_.json, key);
  if (!v) return empty_array();
  if (!v->is_array()) {
    error("gltf.type", std::string("/") + key, "not an array; ignored");
    return empty_array();
  }
  return *v;
}

bool Reader::charge(std::uint64_t bytes, const std::string& path) {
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

// ---- buffers -----------------------------------------------------------------

void Reader::read_buffers(const ReadOptions& options) {
  const Json& bufs = array("buffers");
  doc_.buffers.assign(bufs.size(), {});
  doc_.buffer_ok.assign(bufs.size(), false);
  std::size_t total = doc_.input_bytes;
  for (std::size_t i = 0; i < bufs.size(); ++i) {
    const std::string path = "/buffers/" + std::to_string(i);
    std::uint64_t length = 0;
    if (!as_uint(member(bufs[i], "byteLength"), length)) {
      error("gltf.buffer", path, "byteLength missing or not a non-negative integer; buffer unusable");
      continue;
    }
    std::string_view data;
    if (!buffer_bytes(i, bufs[i], options, data)) continue;
    if (data.size() < length) {
      error("gltf.buffer-length", path,
            "byteLength " + std::to_string(length) + " but only " + std::to_string(data.size()) +
                " bytes present; views past them are dropped");
    } else {
      data = data.substr(0, static_cast<std::size_t>(length));
    }
    doc_.buffers[i] = data;
    doc_.buffer_ok[i] = true;
    total += data.size();
  }
  budget_ = kBudgetFloor + std::min(total, std::numeric_limits<std::size_t>::max() / (2 * kBudgetPerByte)) * kBudgetPerByte;
}

// The bytes buffer `index` names: the BIN chunk, a data: URI or a file.
bool Reader::buffer_bytes(std::size_t index, const Json& buffer, const ReadOptions& options, std::string_view& data) {
  const std::string path = "/buffers/" + std::to_string(index);
  const Json* uri_json = member(buffer, "uri");
  if (!uri_json) {
    if (index == 0 && doc_.has_bin) {
      data = doc_.bin_chunk;
      return true;
    }
    error("gltf.buffer", path, doc_.glb ? "no uri and no GLB BIN chunk for it" : "no uri");
    return false;
  }
  if (!uri_json->is_string()) {
    error("gltf.buffer", path + "/uri", "not a string");
    return false;
  }
  const std::string uri = uri_json->get<std::string>();
  if (!has_scheme(uri, "data:")) return external_buffer(path, uri, options, data);
  doc_.owned.emplace_back();
  std::string mime, why;
  if (!decode_data_uri(uri, doc_.owned.back(), mime, why)) {
    error(why.rfind("invalid", 0) == 0 ? "gltf.base64" : "gltf.data-uri", path + "/uri", why + "; buffer unusable");
    return false;
  }
  data = doc_.owned.back();
  return true;
}

bool Reader::external_buffer(const std::string& path, const std::string& uri, const ReadOptions& options,
                             std::string_view& data) {
  std::string decoded;
  const std::string why = percent_decode(uri, decoded) ? unsafe_reason(decoded) : "bad percent-encoding";
  if (!why.empty()) {
    warning("gltf.uri-refused", path + "/uri",
            "URI " + show(uri) + " refused (" + why + "): only relative paths inside the model's folder are read");
    return false;
  }
  if (options.model_dir.empty()) {
    warning("gltf.external", path + "/uri", "external buffer " + show(uri) + " not read: the model's path is not known");
    return false;
  }
  const fs::path p = fs::path(options.model_dir) / fs::path(decoded);
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    error("gltf.buffer-missing", path + "/uri", "buffer file " + show(p.string()) + " not found");
    return false;
  }
  if (!inside_folders(p.string(), {options.model_dir})) {
    warning("gltf.uri-refused", path + "/uri",
            "URI " + show(uri) + " leads outside the model's folder or is not a regular file; refused");
    return false;
  }
  std::string err;
  doc_.files.emplace_back();
  if (!doc_.files.back().open(p.string(), &err)) {
    error("gltf.buffer-missing", path + "/uri", "cannot read " + show(p.string()) + ": " + err);
    return false;
  }
  data = doc_.files.back().view();
  doc_.external_files.push_back(p.string());
  return true;
}

// ---- buffer views and accessors ------------------------------------------------

bool Reader::view_bytes(std::uint64_t vi, const std::string& path, std::string_view& out, std::uint64_t& stride) {
  const Json& views = array("bufferViews");
  const std::string vp = "/bufferViews/" + std::to_string(vi);
  if (vi >= views.size()) {
    error("gltf.index", path, "bufferView " + std::to_string(vi) + " does not exist");
    return false;
  }
  const Json& v = views[static_cast<std::size_t>(vi)];
  std::uint64_t buffer = 0, offset = 0, length = 0;
  if (!as_uint(member(v, "buffer"), buffer) || buffer >= doc_.buffers.size()) {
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
  if (!doc_.buffer_ok[static_cast<std::size_t>(buffer)]) {
    error("gltf.buffer", vp, "its buffer " + std::to_string(buffer) + " is unusable");
    return false;
  }
  const std::string_view b = doc_.buffers[static_cast<std::size_t>(buffer)];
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

template <class T>
bool Reader::read_accessor(const Json* index_json, const std::string& path, std::vector<T>& out, int& comps,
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
  if (want_uint && ctype != kUByte && ctype != kUShort && ctype != kUInt) {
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
                          member(a, "normalized")->get<bool>() && ctype != kUInt && ctype != kFloat;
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
      if (ctype == kFloat && stride == elem && col_bytes == rows * 4) {
        std::memcpy(out.data(), view.data() + offset, static_cast<std::size_t>(total) * sizeof(float));
        copied = true;
      }
    }
    for (std::uint64_t i = 0; i < n && !copied; ++i)
      decode_element(view.data() + offset + i * stride, static_cast<std::size_t>(i * static_cast<std::uint64_t>(comps)));
  }
  if (const Json* sp = member(a, "sparse")) {
    const auto decode_at = [&](const char* p, std::uint64_t index) {
      decode_element(p, static_cast<std::size_t>(index * static_cast<std::uint64_t>(comps)));
    };
    if (!sparse(*sp, ap + "/sparse", n, elem, decode_at)) {
      out.clear();
      return false;
    }
  }
  count = static_cast<std::size_t>(n);
  return true;
}


template bool Reader::read_accessor<float>(const Json*, const std::string&, std::vector<float>&, int&, std::size_t&, bool);
template bool Reader::read_accessor<std::uint32_t>(const Json*, const std::string&, std::vector<std::uint32_t>&, int&,
                                                  std::size_t&, bool);

// accessor.sparse: `count` increasing indices into the accessor, each
// replacing one element with the next of `values`.
bool Reader::sparse(const Json& sp, const std::string& spp, std::uint64_t n, std::uint64_t elem,
                    const std::function<void(const char*, std::uint64_t)>& decode) {
  std::uint64_t sn = 0, ivi = 0, vvi = 0, ioff = 0, voff = 0, itype = 0, sstride = 0;
  const Json* ij = member(sp, "indices");
  const Json* vj = member(sp, "values");
  std::string_view iview, vview;
  bool ok = as_uint(member(sp, "count"), sn) && sn >= 1 && sn <= n && ij && vj;
  if (!ok) error("gltf.sparse", spp, "count missing or not in [1, accessor count], or indices / values missing");
  ok = ok && as_uint(member(*ij, "bufferView"), ivi) && view_bytes(ivi, spp + "/indices/bufferView", iview, sstride) &&
       as_uint(member(*vj, "bufferView"), vvi) && view_bytes(vvi, spp + "/values/bufferView", vview, sstride);
  if (ok && member(*ij, "byteOffset") && !as_uint(member(*ij, "byteOffset"), ioff)) ok = false;
  if (ok && member(*vj, "byteOffset") && !as_uint(member(*vj, "byteOffset"), voff)) ok = false;
  if (ok && (!as_uint(member(*ij, "componentType"), itype) || (itype != kUByte && itype != kUShort && itype != kUInt))) {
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
      return false;
    }
    prev = idx;
    decode(vview.data() + voff + k * elem, idx);
  }
  return ok;
}

// ---- images --------------------------------------------------------------------

ImageSource Reader::image_source(std::uint64_t index) {
  ImageSource img;
  const Json& im = array("images")[static_cast<std::size_t>(index)];
  const std::string path = "/images/" + std::to_string(index);
  img.mime = str(member(im, "mimeType"));
  if (const Json* vj = member(im, "bufferView")) {
    std::uint64_t vi = 0, stride = 0;
    std::string_view view;
    img.embedded = true;
    if (as_uint(vj, vi) && view_bytes(vi, path + "/bufferView", view, stride) && charge(view.size(), path))
      img.bytes.assign(view);
    return img;
  }
  img.uri = str(member(im, "uri"));
  if (img.uri.empty()) {
    error("gltf.image", path, "neither uri nor bufferView");
    return img;
  }
  if (has_scheme(img.uri, "data:")) {
    img.embedded = true;
    std::string decoded, mime, why;
    if (!decode_data_uri(img.uri, decoded, mime, why)) {
      error(why.rfind("invalid", 0) == 0 ? "gltf.base64" : "gltf.data-uri", path + "/uri", why + "; image dropped");
    } else if (charge(decoded.size(), path)) {
      img.bytes = std::move(decoded);
      if (!mime.empty()) img.mime = mime;
    }
    return img;
  }
  std::string decoded;
  const std::string why = percent_decode(img.uri, decoded) ? unsafe_reason(decoded) : "bad percent-encoding";
  if (!why.empty()) {
    warning("gltf.uri-refused", path + "/uri",
            "URI " + show(img.uri) + " refused (" + why + "): only relative paths inside the model's folder are read");
    return img;
  }
  img.path = std::move(decoded);
  return img;
}

}  // namespace asekit::gltf
