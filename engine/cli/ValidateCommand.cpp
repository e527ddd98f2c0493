// taws validate: checks a plan from any planner against the task exported in
// a folder (model.json, else its domain.pddl + problem.pddl) with the
// engine's own validator. The plan may be a plan file (timed or sas_plan) or a
// planner's whole console output (its last printed plan is taken).
#include <iostream>

#include "cli/Commands.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pddl/PlanParser.h"

namespace taws::cli {

namespace {

struct ValidateOptions {
  std::string dir, plan, domain, problem;
  bool ignore_times = false;
};

int run_validate(const ValidateOptions& o) {
  const std::string text = read_file(o.plan);  // a regular file of at most input_limit::text bytes
  const LoadedTask task = load_task_export(o.dir, o.domain, o.problem);
  // A clean plan file, else console output (progress lines, several plans: the last).
  const PlannerOutput printed = parse_planner_output(text);
  // Output without a plan says why (e.g. ";; Problem unsolvable!") better than a parse error.
  if (printed.plans.empty() && !printed.unsolvable.empty())
    throw Error(o.plan + ": no plan in it (the planner said: " + printed.unsolvable + ")");
  const PlanText plan = read_plan_text(text, o.plan);
  if (plan.actions.empty()) throw Error(o.plan + ": no plan in it");
  const std::vector<PlanAction>& actions = plan.actions;
  std::string source = "plan file";
  if (plan.printed_plans > 0) source = "the last of " + std::to_string(plan.printed_plans) + " printed plans";
  const ExternalPlanCheck check = check_external_plan(actions, task.model, task.names, !o.ignore_times);
  nlohmann::json out = {{"valid", check.valid}, {"model", task.source}, {"plan", source}, {"actions", actions.size()}};
  if (check.valid) {
    out["duration"] = check.plan.duration;
    out["penalty"] = check.plan.penalty;
  } else {
    out["reason"] = check.reason;
  }
  std::cout << out.dump() << std::endl;
  return check.valid ? kExitOk : kExitFailure;
}

}  // namespace

Command add_validate_command(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* sub =
      app.add_subcommand("validate", "Check a plan from any planner against a task exported by export-pddl");
  sub->add_option("dir", o->dir, "Folder written by taws export-pddl")->required();
  sub->add_option("--plan", o->plan,
                  "Plan file or planner output (POPF/OPTIC/LPG-td/ENHSP timed, Fast Downward sas_plan)")
      ->required();
  sub->add_option("--domain", o->domain, "Read the task from this PDDL domain instead of DIR/model.json");
  sub->add_option("--problem", o->problem, "Read the task from this PDDL problem instead of DIR/model.json");
  sub->add_flag("--ignore-times", o->ignore_times,
                "Check the actions' order only, timed by the model (e.g. ENHSP's step numbers)");
  return {sub, [o] { return run_validate(*o); }};
}

}  // namespace taws::cli
