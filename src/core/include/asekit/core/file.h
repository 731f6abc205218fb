// asekit/core/file.h — reading input files once.
//
// A FileBytes is a read-only view of a whole regular file: memory-mapped where
// the platform allows, else read into a buffer of at most the size the file had
// when opened. FIFOs, devices and sockets are refused (never waited on, never
// read without bound). The bytes stay valid for the lifetime of the object.
// Reading never modifies the file. A file that shrinks while mapped does not
// kill the process (SIGBUS): the bytes past its new end read as zeros and
// truncated() becomes true; callers report it. (The SIGBUS handler is
// installed on the first open; faults elsewhere go to the previous handler.)
// drop_before(n) tells the OS that the first n bytes will not be read again, so
// a streaming parser keeps resident memory near the size of what it builds
// rather than the size of the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace asekit {

class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  FileBytes(FileBytes&& o) noexcept;
  FileBytes& operator=(FileBytes&& o) noexcept;
  ~FileBytes();

  // Opens and maps `path`. On failure (including a path that is not a regular
  // file) returns false and sets *error to a human-readable reason.
  bool open(const std::string& path, std::string* error);
  // Wraps bytes already in memory (decoded data, fuzz inputs). The FileBytes owns a copy.
  static FileBytes from_memory(std::string_view bytes);

  std::string_view view() const { return {data_, size_}; }
  const char* data() const { return data_; }
  std::size_t size() const { return size_; }

  // Advisory: pages wholly before `offset` may be released from memory.
  void drop_before(std::size_t offset);

  // True when the file shrank while it was read (the view's tail is zeros, or
  // the copy is shorter than the size at open). Thread safety: may be called
  // from any thread.
  bool truncated() const;

 private:
  void release();
  bool read_bounded(int fd, std::string* error);

  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::size_t dropped_ = 0;
  int guard_ = -1;  // slot of the SIGBUS guard (file.cpp), -1 without one
  bool short_read_ = false;
  std::vector<char> buffer_;
};

// The whole file as a string (a copy; FileBytes avoids it where a view will
// do). The signature of gltf::ExportOptions::read_file. False with a reason.
bool read_file(const std::string& path, std::string& bytes, std::string* error = nullptr);

// Writes `bytes` to `path` atomically: a temporary file in the same folder,
// fsync'd, then renamed over the target. Never leaves a partial file behind.
bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error);

}  // namespace asekit
