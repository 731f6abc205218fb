// The containment check (asekit/core/path.h).
#include "asekit/core/path.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace asekit {

namespace fs = std::filesystem;

bool below_any(const fs::path& canon, const std::vector<std::string>& folders) {
  std::error_code ec;
  for (const std::string& folder : folders) {
    if (folder.empty()) continue;
    const fs::path dir = fs::canonical(folder, ec);
    if (ec) continue;
    auto [d, f] = std::mismatch(dir.begin(), dir.end(), canon.begin(), canon.end());
    if (d == dir.end() && f != canon.end()) return true;
  }
  return false;
}

bool inside_folders(const std::string& file, const std::vector<std::string>& folders) {
  std::error_code ec;
  const fs::path canon = fs::canonical(file, ec);
  if (ec || !fs::is_regular_file(canon, ec)) return false;
  return below_any(canon, folders);
}

}  // namespace asekit
