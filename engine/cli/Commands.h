#pragma once
// One file per verb; each registers its subcommand and returns the action to
// run after parsing. The action returns the process exit code.
#include <CLI/CLI.hpp>
#include <functional>

namespace taws::cli {

using Action = std::function<int()>;
struct Command {
  CLI::App* app;
  Action run;
};

// Exit codes shared by every verb.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // the run worked but found no answer (no plan, ...)
inline constexpr int kExitBadInput = 2;       // bad input or usage; nothing was written
inline constexpr int kExitPluginOverrun = 3;  // a plugin callback ran past plugins.call_limit
inline constexpr int kExitOutputLost = 4;     // standard output could not be written (full disk, closed)
inline constexpr int kExitInterrupted = 130;  // SIGINT / SIGTERM; the best result so far was kept

Command add_roadmap_command(CLI::App& app);
Command add_generate_map_command(CLI::App& app);
Command add_plan_command(CLI::App& app);
Command add_convert_command(CLI::App& app);
Command add_export_pddl_command(CLI::App& app);
Command add_validate_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_report_command(CLI::App& app);
Command add_plugins_command(CLI::App& app);

// Parses "X,Y[,...]" into numbers; throws Error naming `field`.
std::vector<double> parse_point(const std::string& text, const std::string& field);
// Throws Error unless the directory that will receive `path` exists.
void require_output_dir(const std::string& path, const std::string& option);
// The most worker threads --threads accepts: each costs a stack, and more than
// this is a typo, not a machine.
inline constexpr std::size_t kMaxThreads = 4096;
// Applies --threads (0 = all cores) for the rest of the process; throws Error above kMaxThreads.
void set_thread_limit(std::size_t threads);

}  // namespace taws::cli
