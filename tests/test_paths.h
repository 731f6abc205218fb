// Paths the tests read: the shared corpus (never copied into the project) and
// the project's own fixtures.
#pragma once
#include <string>

namespace asekit::test {
inline std::string corpus(const std::string& rel) { return std::string(ASEKIT_CORPUS_DIR) + "/" + rel; }
inline std::string fixture(const std::string& rel) { return std::string(ASEKIT_FIXTURES_DIR) + "/" + rel; }
inline std::string shared_fixture(const std::string& rel) {
  return std::string(ASEKIT_SHARED_FIXTURES_DIR) + "/" + rel;
}
inline std::string source(const std::string& rel) { return std::string(ASEKIT_SOURCE_DIR) + "/" + rel; }
}  // namespace asekit::test
