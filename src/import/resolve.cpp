// Texture path resolution (asekit/import/resolve.h).
#include "asekit/import/resolve.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string_view>
#include <system_error>

#include "asekit/core/path.h"
#include "asekit/core/text.h"

namespace asekit {
namespace {

namespace fs = std::filesystem;

bool file_at(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool dir_at(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// Finds `name` inside `dir`: the exact name first (one stat), then a
// case-insensitive scan, because files made on Windows rarely match the case
// the exporter wrote.
std::optional<fs::path> find_entry(const fs::path& dir, const std::string& name, bool want_file) {
  const fs::path exact = dir / name;
  if (want_file ? file_at(exact) : dir_at(exact)) return exact;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) return std::nullopt;
  const std::string folded = fold_case(name);
  for (const fs::directory_entry& e : it) {
    const std::string entry_name = e.path().filename().string();
    if (!iequals_ascii(entry_name, name) && fold_case(entry_name) != folded) continue;
    if (want_file ? file_at(e.path()) : dir_at(e.path())) return e.path();
  }
  return std::nullopt;
}

std::vector<std::string> split_components(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '/' || c == '\\') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

bool is_absolute_like(const std::string& p) {
  if (!p.empty() && (p[0] == '/' || p[0] == '\\')) return true;
  return p.size() >= 2 && p[1] == ':';  // "d:\..." or "d:foo"
}

// Walks `tail` components below `base`, each matched case-insensitively.
std::string find_below(const fs::path& base, const std::vector<std::string>& parts, std::size_t first) {
  fs::path cur = base;
  for (std::size_t i = first; i < parts.size(); ++i) {
    const bool last = i + 1 == parts.size();
    std::optional<fs::path> next = find_entry(cur, parts[i], last);
    if (!next) return {};
    cur = *next;
  }
  return cur.string();
}

}  // namespace

std::string resolve_texture(const std::string& written_path, const std::string& model_dir,
                            const std::vector<std::string>& search_dirs, std::string* refused) {
  if (written_path.empty() || iequals_ascii(written_path, "none")) return {};
  std::vector<std::string> parts = split_components(written_path);
  // Components that could leave the folder, or that name nothing, end the
  // usable tail: only what follows the last of them is tried.
  std::size_t usable_from = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == ".." || parts[i] == "." || parts[i].find(':') != std::string::npos) usable_from = i + 1;
  }
  if (usable_from >= parts.size()) return {};

  std::vector<std::string> dirs;
  if (!model_dir.empty()) dirs.push_back(model_dir);
  for (const std::string& d : search_dirs) {
    if (!d.empty()) dirs.push_back(d);
  }
  // Every candidate goes through the one containment check.
  auto accept = [&](const std::string& candidate) {
    if (inside_folders(candidate, dirs)) return true;
    if (refused && refused->empty()) *refused = candidate;
    return false;
  };

  // 1. The relative path as written, inside the model's folder.
  if (!model_dir.empty() && !is_absolute_like(written_path) && usable_from == 0) {
    std::string normalised;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (i) normalised.push_back('/');
      normalised += parts[i];
    }
    const fs::path p = fs::path(model_dir) / normalised;
    if (file_at(p) && accept(p.string())) return p.string();
  }
  // 2. Tails, longest first, per folder (the model's folder wins over search folders).
  for (const std::string& d : dirs) {
    if (!dir_at(d)) continue;
    for (std::size_t first = usable_from; first < parts.size(); ++first) {
      std::string found = find_below(fs::path(d), parts, first);
      if (!found.empty() && accept(found)) return found;
    }
  }
  return {};
}

std::string resolve_contained(const std::string& written, const std::string& base_dir,
                              const std::vector<std::string>& allowed_dirs, std::string* why) {
  const auto fail = [&](const char* reason) {
    if (why) *why = reason;
    return std::string();
  };
  if (written.empty()) return fail("empty path");
  if (written.find('\0') != std::string::npos) return fail("NUL byte in path");
  if (is_absolute_like(written)) return fail("absolute path (paths are relative to the file's folder)");
  std::string normalised = written;
  for (char& c : normalised) {
    if (c == '\\') c = '/';
  }
  std::vector<std::string> dirs{base_dir.empty() ? std::string(".") : base_dir};
  for (const std::string& d : allowed_dirs) {
    if (!d.empty()) dirs.push_back(d);
  }
  bool found_outside = false;
  for (const std::string& d : dirs) {
    const fs::path candidate = fs::path(d) / normalised;
    if (!file_at(candidate)) {
      // A missing file behind ".." or a symlink still leads outside: say so.
      std::error_code ec;
      const fs::path weak = fs::weakly_canonical(candidate, ec);
      if (!ec && !below_any(weak, dirs)) found_outside = true;
      continue;
    }
    // The one containment check (symlinks of the file and its folders resolved).
    if (!inside_folders(candidate.string(), dirs)) {
      found_outside = true;
      continue;
    }
    std::error_code ec;
    fs::path canon = fs::canonical(candidate, ec);
    if (!ec) return canon.string();
  }
  return fail(found_outside ? "leads outside the file's folder and the --texture-dir folders" : "file not found");
}

ResolvedTexture resolve_texture_name(const std::string& decoded, const std::string& raw,
                                     const std::string& model_dir, const std::vector<std::string>& search_dirs,
                                     std::string* refused) {
  ResolvedTexture r;
  r.path = resolve_texture(decoded, model_dir, search_dirs, refused);
  if (!r.path.empty()) {
    r.matched = TextureMatch::kDecodedName;
  } else if (raw != decoded) {
    r.path = resolve_texture(raw, model_dir, search_dirs, refused);
    if (!r.path.empty()) r.matched = TextureMatch::kRawBytes;
  }
  return r;
}

}  // namespace asekit
