// taws: the command-line program, a thin layer over the engine library.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>

#include <tbb/global_control.h>

#include "cli/Commands.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Parse.h"
#include "taws/core/StopToken.h"
#include "taws/version.h"

namespace taws::cli {

namespace {
std::unique_ptr<tbb::global_control> thread_limit;
}

void set_thread_limit(std::size_t threads) {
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

}  // namespace taws::cli

int main(int argc, char** argv) {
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "taws: error: %s (see taws --help)\n", e.what());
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
    std::fprintf(stderr, "taws: error: %s\n", e.what());
    return cli::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "taws: error: out of memory\n");
    return cli::kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taws: error: %s\n", e.what());
    return cli::kExitFailure;
  }
  return cli::kExitBadInput;
}
