#include "taws/core/AtomicFile.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "taws/core/Error.h"

namespace taws {

namespace {
std::atomic<unsigned> temp_counter{0};

// Temporary files of this target left by a process that no longer exists (a
// SIGKILL during a write): ".NAME.tmp.PID.N" beside it, removed before the next write.
void remove_stale_temps(const std::filesystem::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::size_t dot = name.find('.', prefix.size());
    if (dot == std::string::npos) continue;
    long pid = 0;
    const auto [end_pid, perr] = std::from_chars(name.data() + prefix.size(), name.data() + dot, pid);
    if (perr != std::errc() || end_pid != name.data() + dot || pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code rm;
    std::filesystem::remove(it->path(), rm);
  }
}

[[noreturn]] void fail_errno(const std::filesystem::path& target, const char* what) {
  fail(target.string(), "", std::string(what) + std::strerror(errno));
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  // /dev/stdout, /proc/self/fd/N, ...: the process's own descriptor, offset and append mode kept.
  if (const int alias = stdio_alias_fd(target_); alias >= 0) {
    if (alias == 1) std::fflush(stdout);  // what the process printed before comes first
    if (alias == 2) std::fflush(stderr);
    const int fd = ::fcntl(alias, F_DUPFD_CLOEXEC, 3);
    if (fd < 0) fail_errno(target_, "cannot write: ");
    open_direct(fd);
    return;
  }
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  if (exists && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
    // O_NONBLOCK: a FIFO nobody reads fails at once (ENXIO) instead of waiting.
    const int fd = ::open(target_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0 && errno == ENXIO) fail(target_.string(), "", "cannot write: the FIFO has no reader");
    if (fd < 0) fail_errno(target_, "cannot write: ");
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    open_direct(fd);
    return;
  }
  if (exists && !S_ISREG(st.st_mode)) {
    fail(target_.string(), "",
         std::string("cannot write: is ") + file_kind_name(st.st_mode) +
             ", expected a regular file, a character device or a FIFO");
  }
  std::error_code ec;
  final_ = exists ? std::filesystem::canonical(target_, ec) : target_;
  if (ec) final_ = target_;
  const auto dir = final_.has_parent_path() ? final_.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir, ec)) {
    fail(target_.string(), "", "cannot write: directory '" + dir.string() + "' does not exist");
  }
  std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string (-Wrestrict)
  name.append(final_.filename().string());
  name.append(".tmp.");
  remove_stale_temps(dir, name);
  name.append(std::to_string(::getpid()));
  name.append(".");
  name.append(std::to_string(temp_counter.fetch_add(1)));
  temp_ = dir / name;
  // O_EXCL | O_NOFOLLOW: never write through something planted at the temporary name.
  const mode_t mode = exists ? (st.st_mode & 07777) : 0666;
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) fail_errno(target_, "cannot write: ");
  if (exists) (void)::fchmod(fd, st.st_mode & 07777);  // the replaced file's mode, umask aside
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temp_.c_str());
    errno = saved;
    fail_errno(target_, "cannot write: ");
  }
}

void AtomicFile::open_direct(int fd) {
  direct_ = true;
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    fail_errno(target_, "cannot write: ");
  }
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !direct_ && !temp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (size == 0) return;
  if (!file_ || std::fwrite(data, 1, size, file_) != size) fail_errno(target_, "write failed: ");
}

void AtomicFile::commit() {
  if (!file_) fail(target_.string(), "", "write failed: file already closed");
  errno = 0;
  bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  if (!direct_) ok = ok && ::fsync(::fileno(file_)) == 0;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  if (!ok) fail(target_.string(), "", std::string("write failed: ") + std::strerror(errno ? errno : EIO));
  if (!direct_) {
    std::error_code ec;
    std::filesystem::rename(temp_, final_, ec);
    if (ec) fail(target_.string(), "", "cannot replace file: " + ec.message());
  }
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

}  // namespace taws
