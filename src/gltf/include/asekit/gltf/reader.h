// asekit/gltf/reader.h — glTF 2.0 bytes (.gltf or .glb) → gltf::Document, and
// checked typed access to its buffer views, accessors and images.
//
//   gltf::Reader r(diags);
//   if (r.read_json(bytes)) { r.read_buffers({model_dir}); ... r.read_accessor(...); }
//
// What is checked (bad input is normal: nothing here throws, asserts or
// allocates what a count claims before checking it against the bytes present):
//   - GLB container: header, version 2, length, chunk lengths and order (the
//     first chunk must be JSON, the first BIN chunk is buffer 0's bytes);
//     errors carry the file byte offset ("gltf.glb", "gltf.glb-chunk");
//   - JSON: nested deeper than kMaxJsonDepth levels is refused before parsing
//     ("gltf.json-depth", nlohmann's parser recurses); syntax errors carry
//     line:column (.gltf) or the byte offset in the file (.glb) ("gltf.json");
//   - buffers: the BIN chunk, base64 data: URIs (strict RFC 4648), or files
//     inside ReadOptions::model_dir only (relative, percent-decoded, no "..",
//     no scheme or drive; the one containment check asekit/core/path.h);
//   - buffer views and accessors: every index, offset, stride, count and
//     sparse index against the bytes present; normalized integers decoded as
//     the specification says (signed: max(v / (2^(b−1) − 1), −1));
//   - the decoded-data budget: everything decoded (by this reader and, through
//     charge(), by its user) shares kBudgetFloor + kBudgetPerByte × the bytes of
//     the file and its buffers; past it "gltf.budget" is reported once and the
//     rest refused.
// Semantic errors name the JSON path ("/accessors/3/count: ..."), without a
// line (the JSON is not kept with positions). The reader reports each problem
// as it meets it; what can be kept is.
// Ownership: the Reader owns the Document and every byte it views; `bytes`
// passed to read_json must outlive the Reader.
// Thread safety: one Reader per thread (it writes its Diagnostics and budget).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/gltf/document.h"
#include "asekit/gltf/format.h"

namespace asekit::gltf {

inline constexpr std::size_t kMaxJsonDepth = 512;
inline constexpr std::size_t kBudgetPerByte = 32;
inline constexpr std::size_t kBudgetFloor = std::size_t{64} << 20;
// Accessor counts beyond this are refused outright (before any arithmetic).
inline constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 31;

struct ReadOptions {
  std::string model_dir;  // folder of the .gltf; empty: external buffers are not read ("gltf.external")
};

// Where an image's bytes are (glTF images: bufferView, data: URI or URI).
struct ImageSource {
  bool embedded = false;   // bytes in `bytes` (bufferView or data: URI; empty when they could not be read)
  std::string bytes;
  std::string mime;        // mimeType, or the data: URI's media type
  std::string uri;         // as written (external images)
  std::string path;        // external: the percent-decoded relative path; empty when refused
};

// Decodes a "data:[<mime>];base64,<data>" URI. False with `why` when it is
// not base64 or the base64 is invalid.
bool decode_data_uri(std::string_view uri, std::string& bytes, std::string& mime, std::string& why);
// True when `uri` starts with `scheme` (lower case, e.g. "data:"), ASCII case-insensitively.
bool has_scheme(std::string_view uri, std::string_view scheme);
// %XX decoding; false on a malformed escape.
bool percent_decode(std::string_view in, std::string& out);
// Empty when `path` is relative and cannot leave its folder, else why not.
std::string unsafe_reason(const std::string& path);

class Reader {
 public:
  explicit Reader(Diagnostics& diags) : diags_(diags) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Container and JSON. False when there is no JSON object to read.
  bool read_json(std::string_view bytes);
  // Every /buffers entry (after read_json); sets the budget.
  void read_buffers(const ReadOptions& options);

  const Document& document() const { return doc_; }
  const Json& json() const { return doc_.json; }
  // The top-level array `key` ("nodes", "meshes" …); an empty array when absent,
  // or when not an array ("gltf.type", reported at each call).
  const Json& array(const char* key);

  // The bytes of bufferView `view` and its byteStride (0 when absent).
  bool view_bytes(std::uint64_t view, const std::string& path, std::string_view& out, std::uint64_t& stride);
  // Decodes the accessor *index_json (count × comps values, sparse applied,
  // normalized integers as the specification says) into `out`; T is float or
  // std::uint32_t. `want_uint`: only unsigned integer component types
  // (indices, joints). `path` names the JSON value holding the index.
  template <class T>
  bool read_accessor(const Json* index_json, const std::string& path, std::vector<T>& out, int& comps,
                     std::size_t& count, bool want_uint = false);
  // Image `index` of /images (index must be in range).
  ImageSource image_source(std::uint64_t index);

  // Takes `bytes` from the decoded-data budget; false (reported once) when it would pass it.
  bool charge(std::uint64_t bytes, const std::string& path);
  std::size_t budget_bytes() const { return budget_; }

  // Positioned diagnostics: "<json path>: message".
  void error(std::string_view code, const std::string& path, const std::string& msg) {
    diags_.error(code, SourceLoc{}, path + ": " + msg);
  }
  void warning(std::string_view code, const std::string& path, const std::string& msg) {
    diags_.warning(code, SourceLoc{}, path + ": " + msg);
  }

 private:
  bool parse_json(std::string_view text, std::int64_t base_offset);
  bool read_glb(std::string_view bytes);
  bool buffer_bytes(std::size_t index, const Json& buffer, const ReadOptions& options, std::string_view& data);
  bool external_buffer(const std::string& path, const std::string& uri, const ReadOptions& options,
                       std::string_view& data);
  bool sparse(const Json& sparse, const std::string& path, std::uint64_t count, std::uint64_t element_bytes,
              const std::function<void(const char*, std::uint64_t)>& decode);

  Diagnostics& diags_;
  Document doc_;
  std::size_t budget_ = kBudgetFloor, used_ = 0;
  bool budget_reported_ = false;
};

}  // namespace asekit::gltf
