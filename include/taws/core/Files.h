#pragma once
// How the engine reads its input files and keeps a run's outputs off its
// inputs. Inputs are regular files only (a FIFO, a device or a directory is
// refused without blocking), each kind capped at a size checked before a byte
// is read. The files of one run are registered with RunFiles before any work:
// an output that is the same file as an input (or as another output), by
// device and inode after symlinks, is refused up front.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace taws {

// The most bytes each kind of input may have (the README's "Inputs and outputs" lists them).
namespace input_limit {
inline constexpr std::uint64_t kMiB = 1024 * 1024;
// Scenarios, map YAML, object, preference, waypoint and records files.
inline constexpr std::uint64_t yaml = 8 * kMiB;
// PDDL domains and problems, plan files and planner output, model.json: the default.
inline constexpr std::uint64_t text = 64 * kMiB;
// PGM map images (also checked against the header's width x height).
inline constexpr std::uint64_t map_image = 1024 * kMiB;
// OBJ / PLY meshes.
inline constexpr std::uint64_t mesh = 1024 * kMiB;
// Saved roadmaps (--out / --load, roadmap.cache).
inline constexpr std::uint64_t roadmap = 16384 * kMiB;
}  // namespace input_limit

// Reads a whole regular file of at most `max_bytes`; throws Error naming the
// file when it is missing, not a regular file (never blocking on a FIFO), too
// large, or cannot be read.
std::string read_file(const std::filesystem::path& path, std::uint64_t max_bytes = input_limit::text);

// "a FIFO", "a character device", ... for a st_mode (messages).
const char* file_kind_name(unsigned mode);

// The file descriptor a /dev/stdout-style name stands for (/dev/stdin, /dev/stdout,
// /dev/stderr, /dev/fd/N, /proc/self/fd/N), or -1.
int stdio_alias_fd(const std::filesystem::path& path);

// True when an output to `path` is written straight through rather than
// replaced atomically: a /dev/stdout-style name, or an existing character
// device or FIFO. Such a target is never used as a cache.
bool is_stream_output(const std::filesystem::path& path);

struct FileIdentity {
  std::uint64_t device = 0, inode = 0;
  bool operator==(const FileIdentity& o) const { return device == o.device && inode == o.inode; }
};
// The identity of the file `path` names after symlinks; nullopt when it does not exist.
std::optional<FileIdentity> file_identity(const std::filesystem::path& path);

// The inputs and outputs of one run. Outputs written straight through (see
// is_stream_output) are exempt: inputs are never streams.
class RunFiles {
 public:
  // `role` names the file in messages: "scenario", "map image", "--json".
  void add_input(const std::filesystem::path& path, std::string role);
  // Throws Error when `path` is the same file as a registered input or output.
  void add_output(const std::filesystem::path& path, std::string role);

 private:
  struct Entry {
    std::filesystem::path path;
    std::string role;
    bool output = false;
    std::optional<FileIdentity> id;
    std::filesystem::path resolved;  // for files that do not exist yet
  };
  std::vector<Entry> entries_;
};

// An exclusive advisory lock (flock) on `file`, created when missing, held
// until destruction: one writer at a time for a file several processes could
// update (a results database). Throws Error naming `role` at once, without
// waiting, when another process holds it.
class ExclusiveLock {
 public:
  ExclusiveLock(const std::filesystem::path& file, const std::string& role);
  ~ExclusiveLock();
  ExclusiveLock(const ExclusiveLock&) = delete;
  ExclusiveLock& operator=(const ExclusiveLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace taws
