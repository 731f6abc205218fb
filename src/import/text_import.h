// text_import.h — private to asekit_scene: the one decoding step at the
// document → Scene boundary (docs/encodings.md).
//
// An importer lists the raw strings of its document with their positions,
// prepare_text() chooses the file's encoding from all of them
// (asekit/text/encoding.h), records it in Scene::text and warns once per
// distinct string that does not convert ("scene.encoding", at the first place
// it is written). The importer then works on raw bytes as before (names match
// names of the same file) and ends with decode_scene_text(), which converts
// every string the Scene holds. Implemented in text_import.cpp.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "asekit/core/diagnostics.h"
#include "asekit/core/text.h"
#include "asekit/scene/scene.h"
#include "asekit/text/encoding.h"

namespace asekit {

// One string of a document: its bytes (viewing the document), what it is
// ("node name", "texture path") and where: `loc` for text, `byte_offset` (≥ 0)
// for binary input.
struct RawText {
  std::string_view bytes;
  const char* what = "string";
  SourceLoc loc;
  std::int64_t byte_offset = -1;
};

text::TextDecoder prepare_text(const std::vector<RawText>& strings, TextEncoding file_encoding,
                               const std::string& override_name, Scene& scene, Diagnostics& diags);

// Node names, material names and classes, texture paths, helper classes and
// clip names, in place.
void decode_scene_text(Scene& scene, const text::TextDecoder& decoder);

}  // namespace asekit
