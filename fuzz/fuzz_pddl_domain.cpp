// The PDDL domain reader.
#include "fuzz/FuzzSupport.h"
#include "taws/pddl/PddlDomain.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace taws;
  fuzz::expect_clean([&] {
    const PddlDomain d = parse_pddl_domain(fuzz::bytes(data, size), "fuzz/domain.pddl");
    // The queries callers make, over whatever the reader accepted (type cycles included).
    for (const auto& [type, parent] : d.types) d.is_subtype(type, parent), d.is_subtype(parent, type);
    for (const auto& a : d.actions) {
      d.action(a.name);
      for (const auto& p : a.parameters) a.parameter(p.name);
    }
    for (const auto& p : d.predicates) d.predicate(p.name);
    for (const auto& f : d.functions) d.function(f.name);
    for (const auto& r : d.requirements) d.has_requirement(r);
  });
  return 0;
}
