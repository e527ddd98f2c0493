#include "taws/pipeline/Approach.h"

#include "taws/core/EnumNames.h"

namespace taws {

namespace {
constexpr EnumName<Approach> kApproaches[] = {
    {Approach::taws, "taws"}, {Approach::fwpg, "fwpg"}, {Approach::pprm, "pprm"}, {Approach::reference, "reference"}};
constexpr Approach kAll[] = {Approach::taws, Approach::fwpg, Approach::pprm, Approach::reference};
}  // namespace

const char* to_string(Approach a) {
  return enum_text<Approach>(kApproaches, a);
}
std::optional<Approach> parse_approach(std::string_view t) {
  return enum_parse<Approach>(kApproaches, t);
}
std::span<const Approach> all_approaches() {
  return kAll;
}

AnytimeResult run_approach(Approach approach, const Workspace& ws, Planner& planner, const StopToken& stop,
                           const AnytimeHooks& hooks) {
  const RunOptions& o = ws.options();
  const StopToken run_stop = ws.stop_token().combined(stop);
  switch (approach) {
    case Approach::taws:
      return run_anytime(ws.space(), planner, o.anytime, o.sampler, run_stop, hooks);
    case Approach::fwpg:
    case Approach::pprm: {
      BaselineOptions bo;
      bo.anytime = o.anytime;
      bo.seed = o.sampler.seed;
      return approach == Approach::fwpg ? run_fwpg(ws.space(), planner, bo, run_stop, hooks)
                                        : run_pprm(ws.space(), planner, bo, run_stop, hooks);
    }
    case Approach::reference:
      return run_reference(ws.space(), planner, o.anytime.time_limit, run_stop);
  }
  return {};
}

std::unique_ptr<Planner> make_planner(const Workspace& ws) {
  return make_planner(ws.options().planner, ws.pddl_vocabulary(), ws.options().origin);
}

}  // namespace taws
