// The plan parser: planners' console output and plan files (POPF, OPTIC,
// LPG-td, ENHSP, Fast Downward's sas_plan).
#include "fuzz/FuzzSupport.h"
#include "taws/pddl/PlanParser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  const std::string text = fuzz::bytes(data, size);
  fuzz::expect_clean([&] { parse_planner_output(text); });
  fuzz::expect_clean([&] { parse_plan_file(text, "fuzz/plan.txt"); });
  fuzz::expect_clean([&] { read_plan_text(text, "fuzz/plan.txt"); });
  return 0;
}
