#pragma once
// Outputs are written to a temporary file beside the target and renamed into
// place on commit, so a failed or interrupted run never leaves half a file.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace taws {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // discards the temporary file unless commit() ran
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t size);
  void write(std::string_view text) { write(text.data(), text.size()); }
  // Flushes, syncs and renames over the target. Throws Error on failure.
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// Writes `content` to `path` atomically.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Reads a whole file; throws Error naming the file when it cannot.
std::string read_file(const std::filesystem::path& path);

}  // namespace taws
