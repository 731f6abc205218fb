#include "asekit/core/file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

namespace asekit {

namespace {
constexpr std::size_t kPage = 4096;
}

FileBytes::FileBytes(FileBytes&& o) noexcept { *this = std::move(o); }

FileBytes& FileBytes::operator=(FileBytes&& o) noexcept {
  if (this == &o) return *this;
  if (mapped_ && data_) munmap(const_cast<char*>(data_), size_);
  buffer_ = std::move(o.buffer_);
  mapped_ = o.mapped_;
  size_ = o.size_;
  dropped_ = o.dropped_;
  data_ = mapped_ ? o.data_ : buffer_.data();
  o.data_ = nullptr;
  o.size_ = 0;
  o.mapped_ = false;
  return *this;
}

FileBytes::~FileBytes() {
  if (mapped_ && data_) munmap(const_cast<char*>(data_), size_);
}

bool FileBytes::open(const std::string& path, std::string* error) {
  *this = FileBytes();
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (error) *error = std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    if (error) *error = std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    if (error) *error = "is a directory";
    ::close(fd);
    return false;
  }
  if (S_ISREG(st.st_mode)) {
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ == 0) {
      data_ = buffer_.data();
      ::close(fd);
      return true;
    }
    void* p = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) {
      madvise(p, size_, MADV_SEQUENTIAL);
      data_ = static_cast<const char*>(p);
      mapped_ = true;
      ::close(fd);
      return true;
    }
  }
  // Pipes, character devices, or mmap refused: read it all.
  buffer_.clear();
  char chunk[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error) *error = std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    buffer_.insert(buffer_.end(), chunk, chunk + n);
  }
  ::close(fd);
  data_ = buffer_.data();
  size_ = buffer_.size();
  return true;
}

bool read_file(const std::string& path, std::string& bytes, std::string* error) {
  FileBytes f;
  if (!f.open(path, error)) return false;
  bytes.assign(f.view());
  return true;
}

FileBytes FileBytes::from_memory(std::string_view bytes) {
  FileBytes f;
  f.buffer_.assign(bytes.begin(), bytes.end());
  f.data_ = f.buffer_.data();
  f.size_ = f.buffer_.size();
  return f;
}

void FileBytes::drop_before(std::size_t offset) {
  if (!mapped_ || offset > size_) return;
  std::size_t end = offset / kPage * kPage;
  if (end <= dropped_ + 4 * kPage * 64) return;  // release in >= 1 MiB steps
  madvise(const_cast<char*>(data_) + dropped_, end - dropped_, MADV_DONTNEED);
  dropped_ = end;
}

bool write_file_atomic(const std::string& path, std::string_view bytes, std::string* error) {
  namespace fs = std::filesystem;
  fs::path target(path);
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::random_device rd;
  // Built with append(): GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string name(1, '.');
  name.append(target.filename().string()).append(".tmp").append(std::to_string(rd()));
  const std::string tmp = (dir / name).string();
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (error) *error = std::strerror(errno);
    return false;
  }
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error) *error = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    if (error) *error = std::strerror(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = std::strerror(errno);
    ::unlink(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace asekit
