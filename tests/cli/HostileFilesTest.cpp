// What a careless or hostile user does with file names: an activity listed
// twice, an output named like an input (directly, by a symlink or through
// roadmap.cache), device files and FIFOs as outputs or inputs, a closed
// standard output. Each is refused with one line and exit status 2 before any
// work (inputs left as they were), or written straight through as asked.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>

#include "support/TestSupport.h"
#include "taws/core/AtomicFile.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

std::string taws() {
  return test::taws_program().string();
}

bool is_kind(const std::filesystem::path& p, mode_t kind) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && (st.st_mode & S_IFMT) == kind;
}

// A 3 x 2 m map, a ring activity whose instances come from a records file, a small roadmap.
struct Fixture {
  TempDir dir;
  Fixture() {
    save_ros_map(test::make_grid(60, 40, 0.05, {{0, 0, 60, 1}}), dir / "map.yaml");
    test::write_text(dir / "rings.yaml", "rings:\n  - {name: d1, x: 2, y: 1}\n");
    scenario("s.yaml", "");
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  void scenario(const std::string& name, const std::string& extra, const std::string& group = "[d1]") {
    test::write_text(dir / name,
                     "map: map.yaml\nrobot: {start: [1, 1]}\nroadmap: {strategy: batch, nodes: 150, k: 8" + extra +
                         "}\nactivities: [{plugin: ring, options: {instances: {file: rings.yaml, key: rings}}}]\n"
                         "task: {groups: [{name: visit, activities: " +
                         group + "}]}\nanytime: {call_limit: 5, time_limit: 20}\n");
  }
  std::map<std::string, std::string> snapshot() const {
    std::map<std::string, std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
      if (e.is_regular_file()) files[e.path().filename().string()] = read_file(e.path(), input_limit::map_image);
    return files;
  }
};

TEST(HostileFiles, AnActivityListedTwiceInAGroupIsAnErrorNotACrash) {
  Fixture f;
  f.scenario("twice.yaml", "", "[d1, d1]");
  const auto r = run_command(taws() + " plan " + f.path("twice.yaml"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("activity 'd1' is listed twice in group 'visit'"), std::string::npos) << r.err;
}

TEST(HostileFiles, AnOutputOnAnInputIsRefusedBeforeAnyWork) {
  Fixture f;
  std::filesystem::create_symlink(f.dir / "s.yaml", f.dir / "alias.yaml");
  f.scenario("cache-image.yaml", ", cache: map.pgm");
  f.scenario("cache-self.yaml", ", cache: cache-self.yaml");
  test::write_text(f.dir / "objects.yaml", "doughnuts:\n  - {name: dougnut_1, x: 2, y: 1}\n");
  test::write_text(f.dir / "problem.pddl",
                   "(define (problem p) (:domain d) (:objects order_0 - order) (:init (part_of dougnut_1 order_0))"
                   " (:goal (>= (order_complete order_0) 1)))");
  test::write_text(f.dir / "a.db", "");
  const std::string plan = taws() + " plan " + f.path("s.yaml");
  const std::string roadmap = taws() + " roadmap --map " + f.path("map.yaml") + " --strategy batch --nodes 100";
  const std::string convert = taws() + " convert robis --map " + f.path("map.yaml") + " --objects " +
                              f.path("objects.yaml") + " --problem " + f.path("problem.pddl");
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {plan + " --json " + f.path("s.yaml"), "--json: '" + f.path("s.yaml") + "' is also the input scenario"},
      {plan + " --json " + f.path("alias.yaml"), "is also the input scenario"},
      {plan + " --plan " + f.path("map.yaml"), "is also the input map"},
      {plan + " --svg " + f.path("map.pgm"), "is also the input map image"},
      {plan + " --json " + f.path("rings.yaml"), "is also the input ring.options.instances.file"},
      {plan + " --json " + f.path("run.out") + " --plan " + f.path("run.out"), "is also the output --json"},
      {taws() + " plan " + f.path("cache-image.yaml"), "roadmap.cache: '"},
      {taws() + " plan " + f.path("cache-self.yaml"), "is also the input scenario"},
      {roadmap + " --out " + f.path("map.yaml"), "--out: '" + f.path("map.yaml") + "' is also the input --map"},
      {roadmap + " --json " + f.path("map.pgm"), "is also the input the map image"},
      {convert + " -o " + f.path("objects.yaml"), "is also the input --objects"},
      {convert + " -o " + f.path("problem.pddl"), "is also the input --problem"},
      {taws() + " bench --merge " + f.path("a.db") + " --out " + f.path("a.db"), "is also the output --out"},
  };
  const auto before = f.snapshot();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_command(c.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("refusing to overwrite it"), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0 * test::kTimeScale);
    EXPECT_EQ(f.snapshot(), before) << "an input was changed or a file written";
  }
  EXPECT_TRUE(is_kind(f.dir / "alias.yaml", S_IFLNK));
}

TEST(HostileFiles, DevicesFifosAndStandardStreamsAreWrittenThroughNeverReplaced) {
  Fixture f;
  // --svg /dev/stdout: the drawing on standard output, then the summary.
  const auto drawn = run_command(taws() + " roadmap --map " + f.path("map.yaml") +
                                 " --strategy batch --nodes 100 --svg /dev/stdout --json /dev/null");
  ASSERT_EQ(drawn.status, 0) << drawn.err;
  EXPECT_EQ(drawn.out.rfind("<?xml", 0), 0u) << drawn.out.substr(0, 200);
  EXPECT_NE(drawn.out.find("<svg"), std::string::npos);
  EXPECT_NE(drawn.out.find("\"connected\""), std::string::npos);
  EXPECT_TRUE(is_kind("/dev/null", S_IFCHR));
  // A FIFO as roadmap.cache is never read nor written; --json to a FIFO nobody reads fails fast.
  ASSERT_EQ(::mkfifo((f.dir / "cache.fifo").c_str(), 0600), 0);
  f.scenario("fifo-cache.yaml", ", cache: cache.fifo");
  const auto cached = run_command(taws() + " plan " + f.path("fifo-cache.yaml") + " --plan /dev/null");
  EXPECT_EQ(cached.status, 0) << cached.err;
  EXPECT_NE(cached.err.find("is not a regular file; the roadmap is not cached"), std::string::npos) << cached.err;
  EXPECT_TRUE(is_kind(f.dir / "cache.fifo", S_IFIFO));
  const auto unread = run_command(taws() + " roadmap --map " + f.path("map.yaml") +
                                  " --strategy batch --nodes 100 --json " + f.path("cache.fifo"));
  EXPECT_EQ(unread.status, 2) << unread.err;
  EXPECT_NE(unread.err.find("the FIFO has no reader"), std::string::npos) << unread.err;
  EXPECT_TRUE(is_kind(f.dir / "cache.fifo", S_IFIFO));
  if (::geteuid() == 0 && ::mknod((f.dir / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    const auto r = run_command(taws() + " roadmap --map " + f.path("map.yaml") +
                               " --strategy batch --nodes 100 --out " + f.path("null") + " --json " + f.path("null"));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(is_kind(f.dir / "null", S_IFCHR));
  }
}

TEST(HostileFiles, StreamsAndDevicesAsInputsAreRefusedAtOnce) {
  Fixture f;
  ASSERT_EQ(::mkfifo((f.dir / "image.fifo").c_str(), 0600), 0);
  const std::string meta =
      "resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  test::write_text(f.dir / "zero.yaml", "image: /dev/zero\n" + meta);
  test::write_text(f.dir / "fifo.yaml", "image: image.fifo\n" + meta);
  test::write_text(f.dir / "big.yaml", "image: map.pgm\n" + meta + "#" + std::string(input_limit::yaml, 'x') + "\n");
  test::write_text(f.dir / "library.yaml",
                   "map: map.yaml\nrobot: {start: [1, 1]}\nroadmap: {strategy: batch, nodes: 100, k: 8}\n"
                   "activities: [{plugin: ring, library: image.fifo, options: {instances: [{name: d1, x: 2, y: 1}]}}]\n"
                   "task: {groups: [{activities: [d1]}]}\n");
  const std::string roadmap = taws() + " roadmap --strategy batch --nodes 100 --map ";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {roadmap + f.path("zero.yaml"), "/dev/zero: is a character device, expected a regular file"},
      {roadmap + f.path("fifo.yaml"), "image.fifo: is a FIFO, expected a regular file"},
      {roadmap + f.path("big.yaml"), "big.yaml: is "},
      {roadmap + f.path("big.yaml"), " bytes, above the limit of 8388608 bytes (8 MiB) for this input"},
      {roadmap + f.path("map.yaml") + " --load " + f.path("image.fifo"), "is a FIFO"},
      {taws() + " plan " + f.path("image.fifo"), "is a FIFO"},
      {taws() + " plan " + f.path("library.yaml"), "image.fifo: is not a regular file, expected a plugin library"},
      {taws() + " validate " + f.dir.path().string() + " --plan " + f.path("image.fifo"), "is a FIFO"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_command(c.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0 * test::kTimeScale);
  }
}

TEST(HostileFiles, LostStandardOutputIsNotSuccess) {
  Fixture f;
  const std::string roadmap = taws() + " roadmap --map " + f.path("map.yaml") + " --strategy batch --nodes 100";
  const auto closed = run_command("(" + roadmap + " >&-)");
  EXPECT_EQ(closed.status, 4) << closed.err;
  EXPECT_NE(closed.err.find("taws: error: write error on standard output"), std::string::npos) << closed.err;
  if (::geteuid() == 0 && ::mknod((f.dir / "full").c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    // A private /dev/full in the temporary folder.
    const auto full = run_command("(" + roadmap + " >" + f.path("full") + ")");
    EXPECT_EQ(full.status, 4) << full.err;
    EXPECT_NE(full.err.find("taws: error: write error on standard output"), std::string::npos) << full.err;
  }
}

TEST(HostileFiles, AFileNameCannotDriveTheTerminal) {
  Fixture f;
  const std::string name = "evil\x1b]0;owned\x07\x1b[2J.yaml";  // sets the title, clears the screen
  const auto r = run_command(taws() + " plan '" + f.path(name) + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x07'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("evil\\x1b]0;owned\\x07\\x1b[2J.yaml: file not found"), std::string::npos) << r.err;
}

TEST(HostileNumbers, HugeRadiusOrNeighbourCountGiveTheFullGraphNotOneNodeOrGigabytes) {
  Fixture f;
  const std::string roadmap = taws() + " roadmap --map " + f.path("map.yaml") + " --strategy batch --nodes 300";
  for (const std::string& args : {roadmap + " --connect radius --connect-radius 1e19", roadmap + " --k 1000000"}) {
    SCOPED_TRACE(args);
    const auto r = run_command(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["nodes"], 300);
    EXPECT_GT(j["edges"].get<std::size_t>(), 300u);
    EXPECT_EQ(j["connected"], true);
  }
}

TEST(HostileNumbers, IntegersOutOfRangeAreRefusedNotSaturatedOrWrapped) {
  Fixture f;
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {" plan " + f.path("s.yaml") + " --seed 18446744073709551616", "out of range"},
      {" plan " + f.path("s.yaml") + " --seed -1", "expected a non-negative integer"},
      {" roadmap --map " + f.path("map.yaml") + " --nodes -5", "expected a non-negative integer"},
      {" roadmap --map " + f.path("map.yaml") + " --threads 99999999999999999999", "out of range"},
      {" roadmap --map " + f.path("map.yaml") + " --threads 100000000", "--threads: expected at most 4096"},
      {" plan " + f.path("s.yaml") + " --threads 100000000", "--threads: expected at most 4096"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_command(taws() + c.args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
  const auto r = run_command(taws() + " plan " + f.path("s.yaml") + " --seed 18446744073709551615 --print-scenario");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("seed: 18446744073709551615"), std::string::npos);
}

TEST(HostileEnvironment, ATmpdirThatIsNoDirectoryIsNamed) {
  Fixture f;
  const auto r = run_command("TMPDIR=" + f.path("missing") + " " + taws() + " plan " + f.path("s.yaml") +
                             " --planner popf --planner-command /bin/true");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("TMPDIR: '" + f.path("missing") + "' is not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace taws
