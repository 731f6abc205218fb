// asekit/core/path.h — the one containment check for files a document names.
//
// inside_folders() is used for every file a model or character names (ASE / X
// textures, glTF buffers and images, character sources): true when `file` is a
// regular file whose canonical path (every symlink, of the file or of a folder
// on the way, resolved) lies strictly below the canonical path of one of
// `folders`, component-wise ("/a/model" does not admit "/a/model2/x"). A path
// or folder that cannot be resolved admits nothing; empty folders are ignored.
// Thread safety: reentrant; touches only the file system (stat / realpath).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace asekit {

bool inside_folders(const std::string& file, const std::vector<std::string>& folders);

// The comparison inside_folders() makes, for a path already made canonical (or
// weakly canonical: a file that does not exist yet).
bool below_any(const std::filesystem::path& canonical, const std::vector<std::string>& folders);

}  // namespace asekit
