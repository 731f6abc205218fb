// Paths the tests read: the shared corpus (never copied into the project) and
// the project's own fixtures.
#pragma once
#include <cstdlib>
#include <string>

namespace asekit::test {
inline std::string corpus(const std::string& rel) { return std::string(ASEKIT_CORPUS_DIR) + "/" + rel; }
inline std::string fixture(const std::string& rel) { return std::string(ASEKIT_FIXTURES_DIR) + "/" + rel; }
inline std::string shared_fixture(const std::string& rel) {
  return std::string(ASEKIT_SHARED_FIXTURES_DIR) + "/" + rel;
}
inline std::string source(const std::string& rel) { return std::string(ASEKIT_SOURCE_DIR) + "/" + rel; }
// CI=true: a missing tool or corpus file fails the run instead of skipping.
inline bool under_ci() {
  const char* v = std::getenv("CI");
  return v && std::string(v) == "true";
}
}  // namespace asekit::test

// In a gtest body: skip for a missing tool or corpus file, but fail under CI=true.
#define ASEKIT_SKIP_UNLESS_CI(why)                       \
  do {                                                   \
    if (::asekit::test::under_ci()) FAIL() << (why);     \
    GTEST_SKIP() << (why);                               \
  } while (0)
