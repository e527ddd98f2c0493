#pragma once
// The paper's two baselines (SPEC §9) behind the same interface and result
// type as the TAWS loop, so that `taws bench` runs all three the same way.
//
// FWPG (fixed waypoint generation, Edelkamp et al. 2018): one waypoint per
//   activity of the scenario, task and distractors alike, drawn from that
//   activity's region (weighted by the preference product when preferences are
//   given, never where a hard preference forbids stopping), joined to its
//   nearest DPRM nodes by valid motions (the reference never connected them,
//   SPEC §11), travel costs by shortest paths over the DPRM so extended, and
//   one planner call with the whole time limit. Time stamps count from the
//   task space's clock: FWPG needs the DPRM for its travel costs.
// PPRM (pure PRM): per iteration a fresh sparse PRM of k random nodes plus the
//   start (each joined to its k nearest by valid motions), travel costs over
//   that sparse PRM only, its nodes scored by the
//   plugins, every node a waypoint, and the TAWS size rule between iterations.
//   With preferences, new nodes are cast with probability proportional to the
//   preference product (the paper's second variant), and their preference
//   values are kept so that the penalty is real (SPEC §11). PPRM does not use
//   the DPRM, so its time stamps count from its own start.
//
// Solutions of both carry their waypoints' configurations in
// Solution::configs; their Solution::nodes stay empty.
#include <cstdint>

#include "taws/anytime/AnytimeLoop.h"

namespace taws {

struct BaselineOptions {
  AnytimeOptions anytime;  // time limit (both); per-call limit, k0 and step (PPRM)
  std::uint64_t seed = 1;  // the baselines' random streams
  // FWPG: DPRM nodes each fixed waypoint is joined to; PPRM: the k of its
  // k-nearest connection (both by valid motions).
  std::size_t neighbours = 10;
  // FWPG: candidates drawn per activity region before trying the whole space.
  std::uint64_t draws_per_activity = 20000;
};

// `stop` ends either early (an external request is reported as "interrupted").
AnytimeResult run_fwpg(const TaskSpace& space, Planner& planner, const BaselineOptions& options,
                       const StopToken& stop = {}, const AnytimeHooks& hooks = {});
AnytimeResult run_pprm(const TaskSpace& space, Planner& planner, const BaselineOptions& options,
                       const StopToken& stop = {}, const AnytimeHooks& hooks = {});

// Each waypoint's configuration of a solution of any approach (index 0 = start).
std::vector<double> solution_configs(const TaskSpace& space, const Solution& solution);
// Activity steps done where a hard preference is 0, re-evaluated with the
// preference plugins at the waypoints' configurations (not the model's flags).
std::size_t hard_violations(const TaskSpace& space, const Solution& solution);
// Metres travelled: the plan's goto time times the robot's speed.
double travel_distance(const TaskSpace& space, const Plan& plan);

}  // namespace taws
