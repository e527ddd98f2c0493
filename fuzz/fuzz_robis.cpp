// The ROB-IS converter's readers: object configuration, preference file, and
// the task groups taken from a PDDL problem over those objects.
// Input: objects YAML, NUL, preferences YAML, NUL, PDDL problem.
#include "fuzz/FuzzSupport.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/scenario/RobisConverter.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  const std::vector<std::string> parts = fuzz::split_parts(data, size, 3);
  fuzz::expect_clean([&] { parse_robis_prefs(parts[1], "fuzz/prefs.yaml"); });
  fuzz::expect_clean([&] {
    const RobisObjects objects = parse_robis_objects(parts[0], "fuzz/objects.yaml");
    const PddlProblem problem = parse_pddl_problem(parts[2], "fuzz/problem.pddl");
    robis_task_groups(problem, "fuzz/problem.pddl", objects, "fuzz/objects.yaml");
  });
  return 0;
}
