#pragma once
// Off-roadmap refinement of a plan (the last stage of the TAWS anytime loop).
//
// The loop's plans stop at roadmap nodes and travel along roadmap shortest
// paths, so even the roadmap's optimum is bound to the node spacing and to the
// detours of a graph path. Refinement keeps the plan's structure (the order of
// its stops and the activities done at each) and moves every stop off its node
// to a nearby configuration where the same activities are enabled, the robot
// may stop (no hard preference at 0) and the preference penalty is no higher,
// whenever that shortens the plan. Legs become straight motions where the
// segment is free, and otherwise the cheapest path "straight to a visible
// roadmap node, roadmap shortest path, straight to the stop" — exact roadmap
// costs from the all-pairs matrix, no new shortest-path computation. Every leg
// is a sequence of valid motions, and a refined plan is never worse than the
// one it started from: the stops' own nodes are among their anchors.
//
// Coordinate descent over the stops with candidates drawn in a ball around each
// stop, the ball halving from the roadmap's mean edge length (the first sweep
// also draws across the stop's whole activity region); seeded, so the result
// does not depend on the thread count.
#include <cstdint>
#include <optional>

#include "taws/anytime/AnytimeLoop.h"
#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"

namespace taws {

struct RefineOptions {
  std::uint64_t seed = 1;
  std::size_t candidates = 24;         // drawn per stop and radius
  std::size_t region_candidates = 96;  // drawn once per stop anywhere in its first activity's region
  std::size_t anchors = 8;             // nearest roadmap nodes tried as entry and exit of a leg
  std::size_t halvings = 6;            // radii from the mean edge length down to 1/64 of it
};

// The refined plan of `best` (configurations in Solution::configs, one route
// per goto step in Solution::routes), or nullopt when the deadline left no
// time or nothing improved. Stops early at the deadline with what it has.
std::optional<Solution> refine_solution(const TaskSpace& space, const Solution& best, const RefineOptions& options,
                                        const StopToken& stop);

}  // namespace taws
