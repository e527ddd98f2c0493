#include "taws/core/AtomicFile.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "taws/core/Error.h"

namespace taws {

namespace {
std::atomic<unsigned> temp_counter{0};
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    fail(target_.string(), "", "cannot write: directory '" + dir.string() + "' does not exist");
  }
  std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string (-Wrestrict)
  name.append(target_.filename().string());
  name.append(".tmp.");
  name.append(std::to_string(::getpid()));
  name.append(".");
  name.append(std::to_string(temp_counter.fetch_add(1)));
  temp_ = dir / name;
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) fail(target_.string(), "", std::string("cannot write: ") + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (size == 0) return;
  if (!file_ || std::fwrite(data, 1, size, file_) != size) {
    fail(target_.string(), "", std::string("write failed: ") + std::strerror(errno));
  }
}

void AtomicFile::commit() {
  if (!file_) fail(target_.string(), "", "write failed: file already closed");
  bool ok = std::fflush(file_) == 0;
  ok = ok && ::fsync(::fileno(file_)) == 0;
  ok = (std::fclose(file_) == 0) && ok;
  file_ = nullptr;
  if (!ok) fail(target_.string(), "", std::string("write failed: ") + std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) fail(target_.string(), "", "cannot replace file: " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path.string(), "", "file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path.string(), "", "is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "", std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path.string(), "", "read error");
  return std::move(ss).str();
}

}  // namespace taws
