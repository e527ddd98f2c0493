// The PDDL problem reader (ROB-IS problems, taws validate's model side).
#include "fuzz/FuzzSupport.h"
#include "taws/pddl/PddlProblem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  fuzz::expect_clean([&] {
    const PddlProblem p = parse_pddl_problem(fuzz::bytes(data, size), "fuzz/problem.pddl");
    // The accessors walk what the reader built.
    for (const auto& [name, type] : p.objects) p.objects_of_type(type);
    for (const auto& f : p.facts) p.facts_of(f.predicate);
    to_string(p.goal);
  });
  return 0;
}
