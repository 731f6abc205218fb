// asekit/gltf/document.h — a glTF 2.0 file as it was written: its JSON and the
// bytes of its buffers.
//
// The JSON is kept as nlohmann-json parsed it (every key, in the file's
// values; nothing converted, no defaults filled in); buffers are views onto
// the GLB BIN chunk, decoded data: URIs or external files, each cut to its
// byteLength. A Document is made by gltf::Reader (asekit/gltf/reader.h), which
// owns it and the storage its views point into; typed access to buffer views,
// accessors and images goes through the Reader, which checks every index,
// offset and count against the bytes present.
// Thread safety: a const Document may be read from several threads.
#pragma once

#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/file.h"

namespace asekit::gltf {

using Json = nlohmann::json;

struct Document {
  Json json;                                // the top-level object (is_object() once read)
  bool glb = false;                         // read from a GLB container
  std::vector<std::string_view> buffers;    // per /buffers entry: its bytes (empty when unusable)
  std::vector<bool> buffer_ok;              // per /buffers entry: its bytes could be read
  std::vector<std::string> external_files;  // files read for buffers, in buffer order
  std::size_t input_bytes = 0;              // the file plus every buffer read (the budget's base)

  // Storage the views point into (the Document is neither copied nor moved).
  std::string_view bin_chunk;
  bool has_bin = false;
  std::deque<std::string> owned;
  std::deque<FileBytes> files;
};

// Small readers of JSON values, each false / a fallback on a value of another type.
const Json* member(const Json& object, const char* key);          // null when absent or not an object
bool as_uint(const Json* value, std::uint64_t& out);             // non-negative integer
double as_num(const Json* value, double fallback);
bool num_array(const Json* value, std::size_t n, float* out);    // an array of exactly n numbers
std::string str(const Json* value);                              // "" unless a string
const Json& empty_array();

}  // namespace asekit::gltf
