// FileBytes on hostile files: FIFOs and devices are refused without waiting,
// and a file that shrinks while mapped is survived and reported.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "asekit/core/file.h"

namespace asekit {
namespace {

namespace fs = std::filesystem;

// One folder per test process, removed when the process exits.
struct ScratchDir {
  fs::path path = fs::temp_directory_path() / ("asekit_test_file_" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

fs::path scratch(const std::string& name) {
  static const ScratchDir dir;
  return dir.path / name;
}

TEST(FileBytes, ReadsARegularFile) {
  const fs::path p = scratch("plain.txt");
  std::ofstream(p) << "hello";
  FileBytes f;
  std::string err;
  ASSERT_TRUE(f.open(p.string(), &err)) << err;
  EXPECT_EQ(f.view(), "hello");
  EXPECT_FALSE(f.truncated());
}

TEST(FileBytes, RefusesAFifoWithoutWaitingForAWriter) {
  const fs::path p = scratch("x.ase");
  fs::remove(p);
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  FileBytes f;
  std::string err;
  EXPECT_FALSE(f.open(p.string(), &err));  // before the fix: blocked forever
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  fs::remove(p);
}

TEST(FileBytes, RefusesADevice) {
  FileBytes f;
  std::string err;
  EXPECT_FALSE(f.open("/dev/zero", &err));  // before the fix: read without bound
  EXPECT_NE(err.find("not a regular file"), std::string::npos) << err;
  std::string bytes;
  EXPECT_FALSE(read_file("/dev/zero", bytes));
}

TEST(FileBytes, SurvivesAFileTruncatedWhileMapped) {
  const fs::path p = scratch("big.bin");
  constexpr std::size_t kSize = 4u << 20;
  {
    std::ofstream out(p, std::ios::binary);
    const std::string block(1 << 16, 'a');
    for (std::size_t i = 0; i < kSize; i += block.size()) out << block;
  }
  FileBytes f;
  std::string err;
  ASSERT_TRUE(f.open(p.string(), &err)) << err;
  ASSERT_EQ(f.size(), kSize);
  EXPECT_EQ(f.data()[0], 'a');
  fs::resize_file(p, 4096);
  // Past the new end: SIGBUS before the fix; zeros now, and reported.
  volatile const char* d = f.data();
  EXPECT_EQ(d[kSize / 2], '\0');
  EXPECT_EQ(d[kSize - 1], '\0');
  EXPECT_EQ(d[100], 'a');
  EXPECT_TRUE(f.truncated());
  // A mapping opened afterwards is not marked.
  FileBytes g;
  ASSERT_TRUE(g.open(p.string(), &err)) << err;
  EXPECT_EQ(g.size(), 4096u);
  EXPECT_FALSE(g.truncated());
  f = FileBytes();
  fs::remove(p);
}

TEST(FileBytes, AFaultOutsideAnyMappingStillKills) {
  // The guard answers only for its own mappings: other SIGBUS keep their action.
  const fs::path p = scratch("guarded.txt");  // made here: the dying child cleans nothing
  std::ofstream(p) << "guarded";
  EXPECT_DEATH(
      {
        FileBytes f;
        std::string err;
        if (f.open(p.string(), &err)) raise(SIGBUS);
      },
      "");
}

}  // namespace
}  // namespace asekit
