// asekit/gltf/format.h — the numbers of the glTF 2.0 binary layout, shared by
// the reader (asekit/gltf/reader.h) and the writer (asekit/gltf/writer.h).
//
// All values are the specification's own (glTF 2.0 §4.4 binary container,
// §3.6.2 accessors). Little-endian, as asekit's targets are.
// Thread safety: constants and pure functions only.
#pragma once

#include <cstdint>
#include <string_view>

namespace asekit::gltf {

inline constexpr std::uint32_t kGlbMagic = 0x46546C67u;  // "glTF"
inline constexpr std::uint32_t kGlbVersion = 2;
inline constexpr std::uint32_t kChunkJson = 0x4E4F534Au;  // "JSON"
inline constexpr std::uint32_t kChunkBin = 0x004E4942u;   // "BIN\0"
inline constexpr std::size_t kGlbHeaderBytes = 12;         // magic, version, length
inline constexpr std::size_t kChunkHeaderBytes = 8;        // length, type
// GLB chunks and accessor data start on 4-byte boundaries.
inline constexpr std::size_t kAlignment = 4;

// accessor.componentType
inline constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;
// bufferView.target
inline constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Bytes of one component of `component_type`; 0 for a value that is none.
constexpr int component_size(std::uint64_t component_type) {
  switch (component_type) {
    case kByte: case kUByte: return 1;
    case kShort: case kUShort: return 2;
    case kUInt: case kFloat: return 4;
    default: return 0;
  }
}

// Components of accessor.type ("SCALAR" 1 … "MAT4" 16; 0: not a type);
// `columns`: matrix columns (1 for SCALAR / VECn).
constexpr int type_components(std::string_view type, int& columns) {
  columns = 1;
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return columns = 2, 4;
  if (type == "MAT3") return columns = 3, 9;
  if (type == "MAT4") return columns = 4, 16;
  return 0;
}

// Padding that brings `size` to the next multiple of kAlignment.
constexpr std::size_t padding(std::size_t size) { return (kAlignment - size % kAlignment) % kAlignment; }

}  // namespace asekit::gltf
