// taws: the command-line program, a thin layer over the engine library.
#include <fcntl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>

#include <tbb/global_control.h>

#include "cli/Commands.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Parse.h"
#include "taws/core/StopToken.h"
#include "taws/version.h"

int taws_main(int argc, char** argv);

namespace taws::cli {

namespace {
std::unique_ptr<tbb::global_control> thread_limit;
}

void set_thread_limit(std::size_t threads) {
  if (threads > kMaxThreads) {
    throw Error("--threads: expected at most " + std::to_string(kMaxThreads) + " worker threads (0 = all cores), got " +
                std::to_string(threads));
  }
  if (threads > 0) {
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  }
}

std::vector<double> parse_point(const std::string& text, const std::string& field) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string part = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const std::optional<double> v = parse_finite(part);
    if (!v) throw Error(field + ": expected numbers separated by commas (e.g. 6.61,5.41), got '" + text + "'");
    out.push_back(*v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

void require_output_dir(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  const std::filesystem::path p(path);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error(option + ": cannot write '" + path + "': directory '" + dir.string() + "' does not exist");
  }
}

namespace {

// A closed standard descriptor is reopened on /dev/null for reading before
// anything else opens a file: an output file must never land on fd 1, and
// writing to a closed stdout still fails (EBADF) and is reported.
void guard_standard_fds() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) >= 0 || errno != EBADF) continue;
    const int opened = ::open("/dev/null", O_RDONLY | O_NOCTTY);
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
  }
}

// Integer options read exactly: CLI11 saturates an unsigned value out of range
// (18446744073709551616 becomes 2^64 - 1) and wraps a negative one (-1 too).
void strict_integers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type != "UINT" && type != "INT") continue;
    const bool is_unsigned = type == "UINT";
    opt->check(CLI::Validator(
        [is_unsigned](std::string& text) -> std::string {
          const char* first = text.data();
          const char* last = text.data() + text.size();
          if (is_unsigned) {
            if (!text.empty() && text[0] == '-') return "expected a non-negative integer, got " + text;
            std::uint64_t v = 0;
            if (std::from_chars(first, last, v).ec == std::errc::result_out_of_range)
              return "out of range (at most 18446744073709551615): " + text;
          } else {
            std::int64_t v = 0;
            if (std::from_chars(first, last, v).ec == std::errc::result_out_of_range)
              return "out of range for a 64-bit integer: " + text;
          }
          return "";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) strict_integers(*sub);
}

// coreutils' close_stdout: what was printed must have reached stdout, else
// the run did not succeed, whatever it computed.
int close_stdout(int status) {
  errno = 0;
  std::cout.flush();
  bool ok = std::cout.good();
  ok = std::fflush(stdout) == 0 && ok;
  ok = !std::ferror(stdout) && ok;
  int err = errno;
  // Closing the descriptor reports what a deferred write left (NFS, ...); the
  // FILE stays open for the library's exit-time flush, which has nothing left to write.
  if (::close(STDOUT_FILENO) != 0 && errno != EINTR) {
    ok = false;
    if (!err) err = errno;
  }
  if (ok) return status;
  std::fprintf(stderr, "taws: error: write error on standard output%s%s\n", err ? ": " : "",
               err ? std::strerror(err) : "");
  return status == kExitOk || status == kExitFailure ? kExitOutputLost : status;
}

}  // namespace

}  // namespace taws::cli

int main(int argc, char** argv) {
  taws::cli::guard_standard_fds();
  const int status = taws_main(argc, argv);
  return taws::cli::close_stdout(status);
}

int taws_main(int argc, char** argv) {
  using namespace taws;
  CLI::App app{"taws: task-aware waypoint sampling for robot planning"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every command");
  app.set_version_flag("--version", std::string("taws ") + TAWS_VERSION, "Print the version and exit");
  bool verbose = false, quiet = false;
  app.add_flag("-v,--verbose", verbose, "Print progress notes on stderr");
  app.add_flag("-q,--quiet", quiet, "Print only errors on stderr");
  const std::vector<cli::Command> commands = {
      cli::add_plan_command(app),     cli::add_convert_command(app),      cli::add_export_pddl_command(app),
      cli::add_validate_command(app), cli::add_bench_command(app),        cli::add_report_command(app),
      cli::add_roadmap_command(app),  cli::add_generate_map_command(app), cli::add_plugins_command(app),
  };
  cli::strict_integers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "taws: error: %s (see taws --help)\n", printable(e.what()).c_str());
    return cli::kExitBadInput;
  }
  set_log_level(quiet ? LogLevel::quiet : verbose ? LogLevel::info : LogLevel::warning);
  try {
    for (const cli::Command& c : commands) {
      if (c.app->parsed()) return c.run();
    }
  } catch (const Interrupted&) {
    std::fprintf(stderr, "taws: interrupted\n");
    return cli::kExitInterrupted;
  } catch (const Error& e) {
    std::fprintf(stderr, "taws: error: %s\n", printable(e.what()).c_str());
    return cli::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "taws: error: out of memory\n");
    return cli::kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taws: error: %s\n", printable(e.what()).c_str());
    return cli::kExitFailure;
  }
  return cli::kExitBadInput;
}
