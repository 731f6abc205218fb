// Helpers shared by the character tests.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <system_error>

#include "asekit/core/diagnostics.h"
#include "asekit/core/file.h"

namespace asekit::character::test_util {

// The 1-based line and column of `needle`'s first occurrence in `text`, counted
// from the text itself (independent of the parser's position index).
inline SourceLoc find_loc(std::string_view text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  SourceLoc loc{1, 1};
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      loc.line++;
      loc.column = 1;
    } else {
      loc.column++;
    }
  }
  return loc;
}

// A fixture with a fresh folder for each test under the system's temporary
// folder (named after the test, with a random part so that parallel runs never
// share one), removed with what it holds when the test ends.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const std::string unique = std::to_string(rd()) + std::to_string(rd());
    dir_ = std::filesystem::temp_directory_path() / ("asekit_" + test + "_" + unique);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  // Writes `bytes` to dir_/name (write_file_atomic) and returns that path; a
  // failed write is a test failure.
  std::string write(const std::string& name, const std::string& bytes) {
    const std::string p = (dir_ / name).string();
    std::string err;
    EXPECT_TRUE(write_file_atomic(p, bytes, &err)) << err;
    return p;
  }

  std::filesystem::path dir_;
};

}  // namespace asekit::character::test_util
