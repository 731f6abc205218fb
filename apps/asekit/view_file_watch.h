// FileWatch: whether a file changed on disk, for the viewer's polls (the model
// and the character file). A change counts once its modification time has held
// for two polls, since an editor may still be writing.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

namespace asekit::view {

class FileWatch {
 public:
  // Remembers the file's time now (after a load or our own save).
  void take(const std::string& path) {
    seen_ = time_of(path);
    pending_.reset();
  }
  // True once per change, when it has settled; the new time is then the one seen.
  bool settled_change(const std::string& path) {
    const Time t = time_of(path);
    if (t == seen_) return false;
    if (pending_ != t) {
      pending_ = t;
      return false;
    }
    pending_.reset();
    seen_ = t;
    return true;
  }

 private:
  using Time = std::optional<std::filesystem::file_time_type>;
  static Time time_of(const std::string& path) {
    std::error_code ec;
    const auto t = std::filesystem::last_write_time(path, ec);
    if (ec) return std::nullopt;
    return t;
  }
  Time seen_, pending_;  // pending_: a new time seen once, not yet acted on
};

}  // namespace asekit::view
