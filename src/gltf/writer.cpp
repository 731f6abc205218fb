// Buffer packing and GLB assembly (asekit/gltf/writer.h).
#include "asekit/gltf/writer.h"

#include <cstdint>
#include <utility>

namespace asekit::gltf {
namespace {

void append_u32(std::string& out, std::size_t v) {
  const std::uint32_t x = static_cast<std::uint32_t>(v);
  out.append(reinterpret_cast<const char*>(&x), 4);  // glTF is little-endian, as are asekit's targets
}

}  // namespace

int BufferWriter::add_view(const void* data, std::size_t size, int target) {
  bin_.append(padding(bin_.size()), '\0');
  OrderedJson v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", size}};
  if (target != 0) v["target"] = target;
  bin_.append(static_cast<const char*>(data), size);
  views_.push_back(std::move(v));
  return static_cast<int>(views_.size() - 1);
}

int BufferWriter::add_accessor(int view, int component_type, std::size_t count, const char* type, OrderedJson min,
                               OrderedJson max, bool normalized) {
  OrderedJson a = {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
  if (normalized) a["normalized"] = true;
  if (!min.is_null()) a["min"] = std::move(min);
  if (!max.is_null()) a["max"] = std::move(max);
  accessors_.push_back(std::move(a));
  return static_cast<int>(accessors_.size() - 1);
}

std::string& BufferWriter::finish_bin() {
  bin_.append(padding(bin_.size()), '\0');
  return bin_;
}

std::size_t glb_size(std::size_t json_bytes, std::size_t bin_bytes) {
  const std::size_t json = json_bytes + padding(json_bytes);
  const std::size_t bin = bin_bytes == 0 ? 0 : kChunkHeaderBytes + bin_bytes + padding(bin_bytes);
  return kGlbHeaderBytes + kChunkHeaderBytes + json + bin;
}

std::string assemble_glb(std::string json, std::string bin) {
  json.append(padding(json.size()), ' ');
  bin.append(padding(bin.size()), '\0');
  std::string glb;
  const std::size_t total = glb_size(json.size(), bin.size());
  glb.reserve(total);
  append_u32(glb, kGlbMagic);
  append_u32(glb, kGlbVersion);
  append_u32(glb, total);
  append_u32(glb, json.size());
  append_u32(glb, kChunkJson);
  glb += json;
  if (!bin.empty()) {
    append_u32(glb, bin.size());
    append_u32(glb, kChunkBin);
    glb += bin;
  }
  return glb;
}

}  // namespace asekit::gltf
