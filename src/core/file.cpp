#include "asekit/core/file.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>

namespace asekit {

namespace {
constexpr std::size_t kPage = 4096;

// A mapped file that shrinks while it is read raises SIGBUS on the pages past
// its new end. The handler below maps zero pages over the rest of such a
// mapping and marks it, so the parser reads zeros instead of dying, and the
// owner reports the truncation (truncated()). Mappings register in a fixed
// table of lock-free slots; a fault outside them goes to the previous handler.
struct Guard {
  std::atomic<bool> used{false};
  std::atomic<char*> begin{nullptr};
  std::atomic<std::size_t> length{0};
  std::atomic<bool> hit{false};
};
constexpr int kGuards = 64;
Guard g_guards[kGuards];
struct sigaction g_previous {};
std::size_t g_page = kPage;  // the system's page size, read when the handler is installed

void on_sigbus(int sig, siginfo_t* info, void* context) {
  char* const addr = static_cast<char*>(info->si_addr);
  // Only a fault on a page past the end of the file (not a raise() or kill()).
  const int guards = info->si_code == BUS_ADRERR ? kGuards : 0;
  for (int i = 0; i < guards; ++i) {
    Guard& g = g_guards[i];
    char* const b = g.begin.load(std::memory_order_acquire);
    const std::size_t n = g.length.load(std::memory_order_acquire);
    if (!b || addr < b || addr >= b + n) continue;
    char* const page = b + static_cast<std::size_t>(addr - b) / g_page * g_page;
    // mmap is a plain system call on Linux, safe here in practice.
    if (mmap(page, static_cast<std::size_t>(b + n - page), PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1,
             0) == MAP_FAILED)
      break;
    g.hit.store(true, std::memory_order_release);
    return;
  }
  if (g_previous.sa_flags & SA_SIGINFO) {
    if (g_previous.sa_sigaction) return g_previous.sa_sigaction(sig, info, context);
  } else if (g_previous.sa_handler != SIG_DFL && g_previous.sa_handler != SIG_IGN) {
    return g_previous.sa_handler(sig);
  }
  // The default action (pending until the handler returns).
  signal(SIGBUS, SIG_DFL);
  raise(SIGBUS);
}

// A free slot for [p, p + length), or -1 when all are taken (then the file is
// read into memory instead).
int guard_mapping(char* p, std::size_t length) {
  static std::once_flag installed;
  std::call_once(installed, [] {
    if (const long page = sysconf(_SC_PAGESIZE); page > 0) g_page = static_cast<std::size_t>(page);
    struct sigaction sa {};
    sa.sa_sigaction = on_sigbus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGBUS, &sa, &g_previous);
  });
  for (int i = 0; i < kGuards; ++i) {
    bool expected = false;
    if (!g_guards[i].used.compare_exchange_strong(expected, true)) continue;
    g_guards[i].hit.store(false);
    g_guards[i].length.store((length + g_page - 1) / g_page * g_page, std::memory_order_release);
    g_guards[i].begin.store(p, std::memory_order_release);
    return i;
  }
  return -1;
}

void unguard(int slot) {
  if (slot < 0) return;
  g_guards[slot].begin.store(nullptr, std::memory_order_release);
  g_guards[slot].used.store(false, std::memory_order_release);
}
}  // namespace

FileBytes::FileBytes(FileBytes&& o) noexcept { *this = std::move(o); }

FileBytes& FileBytes::operator=(FileBytes&& o) noexcept {
  if (this == &o) return *this;
  release();
  buffer_ = std::move(o.buffer_);
  mapped_ = o.mapped_;
  size_ = o.size_;
  dropped_ = o.dropped_;
  guard_ = o.guard_;
  short_read_ = o.short_read_;
  data_ = mapped_ ? o.data_ : buffer_.data();
  o.data_ = nullptr;
  o.size_ = 0;
  o.mapped_ = false;
  o.guard_ = -1;
  return *this;
}

FileBytes::~FileBytes() { release(); }

void FileBytes::release() {
  unguard(guard_);
  guard_ = -1;
  if (mapped_ && data_) munmap(const_cast<char*>(data_), size_);
  mapped_ = false;
  data_ = nullptr;
}

bool FileBytes::truncated() const {
  return short_read_ || (guard_ >= 0 && g_guards[guard_].hit.load(std::memory_order_acquire));
}

bool FileBytes::open(const std::string& path, std::string* error) {
  *this = FileBytes();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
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
  if (!S_ISREG(st.st_mode)) {
    if (error) *error = S_ISDIR(st.st_mode) ? "is a directory" : "not a regular file (FIFO, device or socket)";
    ::close(fd);
    return false;
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ == 0) {
    data_ = buffer_.data();
    ::close(fd);
    return true;
  }
  void* p = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
  if (p != MAP_FAILED) {
    guard_ = guard_mapping(static_cast<char*>(p), size_);
    if (guard_ >= 0) {
      madvise(p, size_, MADV_SEQUENTIAL);
      data_ = static_cast<const char*>(p);
      mapped_ = true;
      ::close(fd);
      return true;
    }
    munmap(p, size_);
  }
  // Not mappable, or no guard slot free: a copy of at most the size stat gave.
  const bool ok = read_bounded(fd, error);
  ::close(fd);
  return ok;
}

bool FileBytes::read_bounded(int fd, std::string* error) {
  buffer_.resize(size_);
  std::size_t got = 0;
  while (got < size_) {
    const ssize_t n = ::read(fd, buffer_.data() + got, size_ - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      if (error) *error = std::strerror(errno);
      return false;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  short_read_ = got < size_;
  buffer_.resize(got);
  data_ = buffer_.data();
  size_ = got;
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
