#pragma once
// Outputs are written to a temporary file beside the target and renamed into
// place on commit, so a failed or interrupted run never leaves half a file.
// That holds for regular files and targets that do not exist yet (a symlink
// to a regular file keeps its link: the file it names is replaced). A
// character device, a FIFO or a /dev/stdout-style name is written straight
// through instead, never replaced; other kinds (a directory, a block device,
// a socket) are refused.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "taws/core/Files.h"

namespace taws {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // discards the temporary file unless commit() ran
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  // Flushes, syncs and renames over the target (or, written straight
  // through, flushes and closes). Throws Error on failure.
  void commit();
  const std::filesystem::path& target() const { return target_; }
  // True when the target is a stream (device, FIFO, standard stream) written straight through.
  bool direct() const { return direct_; }

 private:
  void open_direct(int fd);
  std::filesystem::path target_;
  std::filesystem::path final_;  // what the rename replaces: the target after symlinks
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
  bool direct_ = false;
};

// Writes `content` to `path` atomically (or straight through, see AtomicFile).
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace taws
