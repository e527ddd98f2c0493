// The engine's file rules: inputs are bounded regular files (a FIFO or a
// device is refused without blocking), outputs replace regular files
// atomically and write straight through to devices, FIFOs and standard
// streams (never replacing them), and a run's outputs are kept off its inputs
// by file identity.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

#include "support/TestSupport.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Files.h"
#include "taws/core/Log.h"

namespace taws {
namespace {

using test::TempDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

bool is_kind(const std::filesystem::path& p, mode_t kind) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && (st.st_mode & S_IFMT) == kind;
}

TEST(InputFiles, AFifoIsRefusedWithoutBlocking) {
  TempDir dir;
  const auto fifo = dir / "map.pgm";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer ever opens it: a blocking open() would hang here (ctest's timeout is the guard).
  const std::string e = error_of([&] { read_file(fifo); });
  EXPECT_NE(e.find("map.pgm: is a FIFO, expected a regular file"), std::string::npos) << e;
}

TEST(InputFiles, DevicesAndDirectoriesAreRefused) {
  EXPECT_NE(error_of([] { read_file("/dev/zero", input_limit::map_image); }).find("/dev/zero: is a character device"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_file("/dev/null"); }).find("is a character device"), std::string::npos);
  TempDir dir;
  EXPECT_NE(error_of([&] { read_file(dir.path()); }).find("is a directory"), std::string::npos);
  EXPECT_NE(error_of([&] { read_file(dir / "missing.yaml"); }).find("file not found"), std::string::npos);
}

TEST(InputFiles, SizeIsCheckedAgainstTheKindsLimitBeforeReading) {
  TempDir dir;
  test::write_text(dir / "big.yaml", std::string(1001, 'x'));
  const std::string e = error_of([&] { read_file(dir / "big.yaml", 1000); });
  EXPECT_NE(e.find("big.yaml: is 1001 bytes, above the limit of 1000 bytes"), std::string::npos) << e;
  EXPECT_EQ(read_file(dir / "big.yaml", 1001).size(), 1001u);
  test::write_text(dir / "empty", "");
  EXPECT_EQ(read_file(dir / "empty"), "");
  static_assert(input_limit::yaml < input_limit::text && input_limit::text < input_limit::map_image);
}

TEST(OutputFiles, RegularFilesAreReplacedAndASymlinkKeepsItsLink) {
  TempDir dir;
  test::write_text(dir / "real.json", "old");
  ::chmod((dir / "real.json").c_str(), 0640);
  std::filesystem::create_symlink(dir / "real.json", dir / "link.json");
  write_file_atomic(dir / "link.json", "new");
  EXPECT_TRUE(is_kind(dir / "link.json", S_IFLNK));
  EXPECT_EQ(read_file(dir / "real.json"), "new");
  struct stat st {};
  ASSERT_EQ(::stat((dir / "real.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's mode is kept
  write_file_atomic(dir / "fresh.json", "made");
  EXPECT_EQ(read_file(dir / "fresh.json"), "made");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 3u) << "a temporary file was left behind";
}

TEST(OutputFiles, AFifoIsWrittenThroughAndStaysAFifo) {
  TempDir dir;
  const auto fifo = dir / "out.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Nobody reads it: refused at once, not waited on.
  EXPECT_NE(error_of([&] { write_file_atomic(fifo, "x"); }).find("the FIFO has no reader"), std::string::npos);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  {
    AtomicFile f(fifo);
    EXPECT_TRUE(f.direct());
    f.write("{\"a\": 1}\n");
    f.commit();
  }
  char buf[64] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf);
  ::close(reader);
  EXPECT_EQ(std::string(buf, n > 0 ? std::size_t(n) : 0), "{\"a\": 1}\n");
  EXPECT_TRUE(is_kind(fifo, S_IFIFO));
}

TEST(OutputFiles, DevicesAndStandardStreamsAreWrittenThroughNeverReplaced) {
  write_file_atomic("/dev/null", "discarded\n");
  EXPECT_TRUE(is_kind("/dev/null", S_IFCHR));
  EXPECT_TRUE(is_stream_output("/dev/null"));
  // A /proc/self/fd/N name writes to the descriptor itself.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  write_file_atomic("/proc/self/fd/" + std::to_string(fds[1]), "through the pipe");
  ::close(fds[1]);
  char buf[64] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof buf);
  ::close(fds[0]);
  EXPECT_EQ(std::string(buf, n > 0 ? std::size_t(n) : 0), "through the pipe");
  EXPECT_EQ(stdio_alias_fd("/dev/stdout"), 1);
  EXPECT_EQ(stdio_alias_fd("/dev/fd/7"), 7);
  EXPECT_EQ(stdio_alias_fd("/dev/fd/x"), -1);
  EXPECT_EQ(stdio_alias_fd("/tmp/stdout"), -1);
}

TEST(OutputFiles, APrivateCharacterDeviceStaysADevice) {
  if (::geteuid() != 0) GTEST_SKIP() << "mknod needs root";
  TempDir dir;
  const auto node = dir / "null";  // a private /dev/null (1, 3) in the temporary folder
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "mknod not permitted here";
  write_file_atomic(node, "discarded");
  EXPECT_TRUE(is_kind(node, S_IFCHR));
}

TEST(OutputFiles, OtherKindsAreRefused) {
  TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  const std::string e = error_of([&] { write_file_atomic(dir / "sub", "x"); });
  EXPECT_NE(e.find("is a directory, expected a regular file, a character device or a FIFO"), std::string::npos) << e;
}

TEST(RunFiles, AnOutputOnAnInputIsRefusedByIdentity) {
  TempDir dir;
  test::write_text(dir / "scenario.yaml", "x");
  std::filesystem::create_symlink(dir / "scenario.yaml", dir / "alias.yaml");
  std::filesystem::create_hard_link(dir / "scenario.yaml", dir / "hard.yaml");
  RunFiles files;
  files.add_input(dir / "scenario.yaml", "scenario");
  for (const char* name : {"scenario.yaml", "alias.yaml", "hard.yaml"}) {
    const std::string e = error_of([&] { files.add_output(dir / name, "--json"); });
    EXPECT_NE(e.find("is also the input scenario"), std::string::npos) << name << ": " << e;
  }
  // Two outputs on one file that does not exist yet.
  files.add_output(dir / "run.json", "--json");
  const std::string e = error_of([&] { files.add_output(dir / "." / "run.json", "--plan"); });
  EXPECT_NE(e.find("--plan: '"), std::string::npos) << e;
  EXPECT_NE(e.find("is also the output --json"), std::string::npos) << e;
  // Streams may take several outputs.
  files.add_output("/dev/null", "--svg");
  files.add_output("/dev/null", "--plan");
  files.add_output(dir / "other.json", "--plan");
}

TEST(Messages, ControlBytesAreEscapedBeforeTheyReachATerminal) {
  EXPECT_EQ(printable("map\x1b[2J\r.yaml\x7f"), "map\\x1b[2J\\x0d.yaml\\x7f");
  EXPECT_EQ(printable("two\tcolumns\nand lines, caf\xc3\xa9"), "two\tcolumns\nand lines, caf\xc3\xa9");
}

TEST(OutputFiles, TemporariesOfADeadWriterAreRemovedOnTheNextWrite) {
  TempDir dir;
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // a writer that is gone (SIGKILLed mid-write, say)
  const auto stale = dir / (".run.json.tmp." + std::to_string(child) + ".0");
  const auto live = dir / (".run.json.tmp." + std::to_string(::getppid()) + ".0");  // a writer still running
  const auto other = dir / (".other.json.tmp." + std::to_string(child) + ".0");     // another target's
  for (const auto& p : {stale, live, other}) test::write_text(p, "half");
  write_file_atomic(dir / "run.json", "whole");
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_EQ(read_file(dir / "run.json"), "whole");
}

TEST(ExclusiveLock, ASecondWriterIsRefusedAtOnceAndTheLockEndsWithItsHolder) {
  TempDir dir;
  const auto db = dir / "results.db";
  {
    const ExclusiveLock first(db, "--out");
    const std::string e = error_of([&] { ExclusiveLock second(db, "--out"); });
    EXPECT_NE(e.find("--out: '" + db.string() + "' is in use by another taws process"), std::string::npos) << e;
  }
  const ExclusiveLock again(db, "--out");  // released with its holder
  EXPECT_NE(error_of([&] { ExclusiveLock dir_lock(dir.path(), "--out"); }), "");
}

}  // namespace
}  // namespace taws
