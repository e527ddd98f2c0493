// taws report: the paper's tables and figures from `taws bench` databases.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/Commands.h"
#include "taws/bench/BenchReport.h"
#include "taws/bench/BenchRunner.h"
#include "taws/core/Error.h"

namespace taws::cli {

Command add_report_command(CLI::App& app) {
  struct Options {
    std::vector<std::string> databases;
    std::string out, checkpoints, reference;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("report", "Tables 1-2, Figures 3-6 and the optimality gap from bench databases");
  sub->add_option("databases", o->databases,
                  "Results databases of `taws bench` (one per preference setting: none, hard, hard+soft)")
      ->required();
  sub->add_option("-o,--output", o->out, "Directory for the tables (Markdown, CSV) and figures (SVG)")->required();
  sub->add_option("--checkpoints", o->checkpoints, "Seconds for Table 1 (default: the sweep's --checkpoints)");
  sub->add_option("--reference", o->reference, "A database holding `reference` runs (default: the sweeps' own)");
  return {sub, [o] {
            ReportOptions ro;
            if (!o->checkpoints.empty()) ro.checkpoints = parse_number_list(o->checkpoints, "--checkpoints");
            if (!o->reference.empty()) ro.reference = o->reference;
            std::vector<SweepResults> sweeps;
            for (const std::string& f : o->databases) sweeps.push_back(load_sweep(f));
            const auto files = write_report(sweeps, o->out, ro);
            nlohmann::json j = {{"output", o->out}, {"files", nlohmann::json::array()}};
            for (const auto& f : files) j["files"].push_back(f.string());
            std::cout << j.dump() << std::endl;
            return kExitOk;
          }};
}

}  // namespace taws::cli
