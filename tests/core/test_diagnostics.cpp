#include <gtest/gtest.h>

#include "asekit/core/diagnostics.h"
#include "asekit/core/file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace asekit;

TEST(Diagnostics, FormatsAsEditorsExpect) {
  Diagnostics d("model.ase");
  d.error("ase.syntax", {120, 14}, "bad number");
  d.warning("ase.unknown-keyword", {3, 1}, "unknown keyword *FOO");
  ASSERT_EQ(d.entries().size(), 2u);
  EXPECT_EQ(format(d.entries()[0]), "model.ase:120:14: error: bad number");
  EXPECT_EQ(format(d.entries()[1]), "model.ase:3:1: warning: unknown keyword *FOO");
  EXPECT_EQ(d.error_count(), 1u);
  EXPECT_EQ(d.warning_count(), 1u);
}

TEST(Diagnostics, BinaryOffsetForm) {
  Diagnostics d("tiny.x");
  d.report_at_byte(Severity::kError, "x.truncated", 4096, "truncated");
  EXPECT_EQ(format(d.entries()[0]), "tiny.x:@4096: error: truncated");
}

TEST(Diagnostics, CapKeepsCounting) {
  Diagnostics d("f");
  for (int i = 0; i < 5000; ++i) d.error("e", {1, 1}, "x");
  EXPECT_EQ(d.entries().size(), Diagnostics::kMaxKept);
  EXPECT_EQ(d.error_count(), 5000u);
  EXPECT_EQ(d.suppressed(), 5000u - Diagnostics::kMaxKept);
}

TEST(Diagnostics, PrintableEscapesNonAscii) {
  EXPECT_EQ(printable("a\xC7\xD1" "b\n"), "a\\xC7\\xD1b\\x0A");
}

TEST(FileBytes, MapsAndReadsBack) {
  const auto path = std::filesystem::temp_directory_path() / "asekit_filebytes_test.bin";
  {
    std::ofstream f(path, std::ios::binary);
    f << "hello world";
  }
  FileBytes fb;
  std::string err;
  ASSERT_TRUE(fb.open(path.string(), &err)) << err;
  EXPECT_EQ(fb.view(), "hello world");
  fb.drop_before(5);  // advisory, must not change the view
  EXPECT_EQ(fb.view(), "hello world");
  std::filesystem::remove(path);
}

TEST(FileBytes, MissingFileReportsReason) {
  FileBytes fb;
  std::string err;
  EXPECT_FALSE(fb.open("/nonexistent/asekit/file.ase", &err));
  EXPECT_FALSE(err.empty());
}

TEST(FileBytes, AtomicWriteLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "asekit_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string err;
  ASSERT_TRUE(write_file_atomic((dir / "out.txt").string(), "data", &err)) << err;
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_FALSE(write_file_atomic((dir / "missing" / "out.txt").string(), "data", &err));
  std::filesystem::remove_all(dir);
}
