// asekit/gltf/writer.h — the binary side of writing glTF 2.0: data packed into
// one buffer as buffer views and accessors, and the GLB container around the
// JSON and that buffer. The numbers are asekit/gltf/format.h's, shared with
// the reader.
//
//   gltf::BufferWriter w;
//   int a = w.add_accessor(w.add_view(pos.data(), pos.size() * 12, kArrayBuffer), kFloat, pos.size(), "VEC3");
//   ... doc["bufferViews"] = w.views(); doc["accessors"] = w.accessors();
//   std::string glb = gltf::assemble_glb(json_text, w.finish_bin());
//
// Views start on 4-byte boundaries (kAlignment) in buffer 0; data is copied
// as given (little-endian, as asekit's targets are). JSON keys keep the order
// they were added in (nlohmann::ordered_json), so output is stable.
// Thread safety: one BufferWriter per thread; the functions are pure.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "asekit/gltf/format.h"

namespace asekit::gltf {

using OrderedJson = nlohmann::ordered_json;

class BufferWriter {
 public:
  // Appends `size` bytes as a new bufferView (target 0: none written); its index.
  int add_view(const void* data, std::size_t size, int target);
  // A new accessor over `view` (min / max written when not null); its index.
  int add_accessor(int view, int component_type, std::size_t count, const char* type, OrderedJson min = {},
                   OrderedJson max = {}, bool normalized = false);

  const OrderedJson& views() const { return views_; }
  const OrderedJson& accessors() const { return accessors_; }
  OrderedJson& views() { return views_; }
  OrderedJson& accessors() { return accessors_; }
  // The buffer, padded with zeros to kAlignment (empty when nothing was added).
  std::string& finish_bin();

 private:
  std::string bin_;
  OrderedJson views_ = OrderedJson::array(), accessors_ = OrderedJson::array();
};

// Bytes of a GLB holding `json_bytes` of JSON (padded) and `bin_bytes` of BIN
// (none when 0): what the header's 32-bit length must hold.
std::size_t glb_size(std::size_t json_bytes, std::size_t bin_bytes);
// The GLB: header, the JSON chunk (padded with spaces) and, when `bin` is not
// empty, the BIN chunk (padded with zeros). Precondition: glb_size() fits 32 bits.
std::string assemble_glb(std::string json, std::string bin);

}  // namespace asekit::gltf
