// asekit/import/resolve.h — finding the texture file a model names.
//
// Real files name textures as absolute Windows paths ("d:\wpsd\wmong.jpg"),
// "//base/..." or "\\base\..." paths, "None", mangled bytes, or with a case that
// differs from the file on disk. resolve_texture() tries, in order:
//   1. the path (separators normalised to '/') relative to the model's folder,
//      when it is relative and stays inside that folder;
//   2. successive tail components of the path (e.g. "tiny/Tiny_skin.dds", then
//      "Tiny_skin.dds") inside the model's folder, then the same tails in each
//      search folder in turn (a folder earlier in the list wins over a longer
//      tail in a later one), matching every component case-insensitively
//      (below); components after the last "..", "." or drive ("d:") only;
// and returns the first regular file found that passes inside_folders() with
// the model's folder and the search folders. It never looks outside the folders
// it was given (no "..", no absolute paths, no symlink leading out). Empty
// result = not found; `refused` (optional) then receives the first candidate
// that existed but led outside (for a diagnostic).
//
// inside_folders() (asekit/core/path.h, included here) is the one containment
// check for every file a model names.
// Components match case-insensitively: ASCII always, other UTF-8 letters with
// core/text.h fold_case() ("É" = "é"); bytes that are not UTF-8 must match as
// they are.
//
// resolve_texture_name() is what importers call for a path whose bytes are in
// a legacy code page: it tries the name converted to UTF-8 first (file names
// on Linux are UTF-8), then the raw bytes (archives unpacked on Linux often
// keep CP949 bytes in names), each through resolve_texture() with its rules,
// and says which one matched (docs/encodings.md). resolve_contained() (paths a
// character file names) goes through inside_folders() too.
// Thread safety: reentrant; touches only the file system (stat / readdir).
#pragma once

#include <string>
#include <vector>

#include "asekit/core/path.h"
#include "asekit/scene/scene.h"

namespace asekit {

std::string resolve_texture(const std::string& written_path, const std::string& model_dir,
                            const std::vector<std::string>& search_dirs, std::string* refused = nullptr);

// The canonical path of the regular file a document names by the RELATIVE path
// `written` (separators '/' or '\\'), looked up relative to `base_dir`, then to each
// of `allowed_dirs`, accepted only when, with symlinks resolved, it lies inside
// `base_dir` or one of `allowed_dirs` (themselves canonicalised). Empty, with the
// reason in *why, otherwise (absolute path, drive, not found, outside the folders).
std::string resolve_contained(const std::string& written, const std::string& base_dir,
                              const std::vector<std::string>& allowed_dirs, std::string* why);

struct ResolvedTexture {
  std::string path;                           // empty: not found
  TextureMatch matched = TextureMatch::kNotFound;
};

// `decoded`: the path as UTF-8; `raw`: as written in the file (may equal `decoded`).
ResolvedTexture resolve_texture_name(const std::string& decoded, const std::string& raw,
                                     const std::string& model_dir, const std::vector<std::string>& search_dirs,
                                     std::string* refused = nullptr);

}  // namespace asekit
