#include "taws/core/Files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "taws/core/Error.h"
#include "taws/core/MemoryBudget.h"

namespace taws {

namespace {

std::string bytes_text(std::uint64_t n) {
  std::string s = std::to_string(n) + " bytes";
  if (n >= input_limit::kMiB && n % input_limit::kMiB == 0) s += " (" + std::to_string(n / input_limit::kMiB) + " MiB)";
  return s;
}

// Closes a descriptor on every path out of read_file.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

const char* file_kind_name(unsigned mode) {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a directory";
    case S_IFIFO:
      return "a FIFO";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFSOCK:
      return "a socket";
    default:
      return "a special file";
  }
}

std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
  const std::string name = path.string();
  Fd f;
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below).
  do {
    f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  } while (f.fd < 0 && errno == EINTR);
  if (f.fd < 0) {
    if (errno == ENOENT) fail(name, "", "file not found");
    fail(name, "", std::string("cannot read: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) fail(name, "", std::string("cannot read: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(name, "", "is a directory, expected a file");
  if (!S_ISREG(st.st_mode))
    fail(name, "", std::string("is ") + file_kind_name(st.st_mode) + ", expected a regular file");
  const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    fail(name, "", "is " + bytes_text(size) + ", above the limit of " + bytes_text(max_bytes) + " for this input");
  }
  // The limits of the larger kinds can exceed a small machine: the file must fit as well.
  if (size > input_limit::text) {
    if (const std::string why = memory_shortfall(double(size), "reading it"); !why.empty()) fail(name, "", why);
  }
  const int flags = ::fcntl(f.fd, F_GETFL);
  if (flags >= 0) ::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string out;
  out.resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  // Reads what fstat announced; a file that grows meanwhile is read up to the limit.
  for (;;) {
    if (done == out.size()) {
      if (out.size() >= max_bytes) {
        char probe;
        const ssize_t extra = ::read(f.fd, &probe, 1);
        if (extra > 0) fail(name, "", "grew above the limit of " + bytes_text(max_bytes) + " while being read");
        break;
      }
      out.resize(std::min<std::uint64_t>(max_bytes, out.size() + 65536));
    }
    const ssize_t n = ::read(f.fd, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(name, "", std::string("read error: ") + std::strerror(errno));
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  out.resize(done);
  return out;
}

int stdio_alias_fd(const std::filesystem::path& path) {
  const std::string s = path.lexically_normal().string();
  if (s == "/dev/stdin") return 0;
  if (s == "/dev/stdout") return 1;
  if (s == "/dev/stderr") return 2;
  for (const std::string_view prefix : {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/")}) {
    if (s.size() > prefix.size() && s.compare(0, prefix.size(), prefix) == 0) {
      int fd = -1;
      const char* first = s.data() + prefix.size();
      const char* last = s.data() + s.size();
      const auto [end, ec] = std::from_chars(first, last, fd);
      if (ec == std::errc() && end == last && fd >= 0) return fd;
    }
  }
  return -1;
}

bool is_stream_output(const std::filesystem::path& path) {
  if (stdio_alias_fd(path) >= 0) return true;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  return S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode);
}

std::optional<FileIdentity> file_identity(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

void RunFiles::add_input(const std::filesystem::path& path, std::string role) {
  if (path.empty()) return;
  Entry e{path, std::move(role), false, file_identity(path), {}};
  std::error_code ec;
  e.resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  entries_.push_back(std::move(e));
}

void RunFiles::add_output(const std::filesystem::path& path, std::string role) {
  if (path.empty() || is_stream_output(path)) return;
  Entry e{path, std::move(role), true, file_identity(path), {}};
  std::error_code ec;
  e.resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  for (const Entry& other : entries_) {
    const bool same = (e.id && other.id) ? *e.id == *other.id : (!e.id && !other.id && e.resolved == other.resolved);
    if (!same) continue;
    const std::string also = other.output ? "also the output " : "also the input ";
    throw Error(e.role + ": '" + path.string() + "' is " + also + other.role +
                (other.path == path ? "" : " ('" + other.path.string() + "')") +
                "; refusing to overwrite it (give another file)");
  }
  entries_.push_back(std::move(e));
}

ExclusiveLock::ExclusiveLock(const std::filesystem::path& file, const std::string& role) {
  std::string quoted = "'";  // built by appending: GCC 12 warns falsely on "'" + string (-Wrestrict)
  quoted.append(file.string()).append("'");
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0644);
  if (fd_ < 0) fail(role, "", "cannot open '" + file.string() + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    fail(role, "", quoted + " is not a regular file");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) {
      fail(role, "",
           quoted + " is in use by another taws process (one writer at a time; wait for it or use another file)");
    }
    fail(role, "", "cannot lock '" + file.string() + "': " + std::strerror(err));
  }
}

ExclusiveLock::~ExclusiveLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace taws
