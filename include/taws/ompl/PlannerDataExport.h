#pragma once
// The OMPL bridge, roadmap side: a taws roadmap as ompl::base::PlannerData, so
// OMPL's GraphML output, PlannerDataStorage and planners (PRM's PlannerData
// constructor) can use it; and a PlannerData back as a taws roadmap.
#include <vector>

#include <ompl/base/PlannerData.h>

#include "taws/roadmap/Roadmap.h"

namespace taws {

// Appends one vertex per node (node i becomes vertex i; the start is tagged as
// a start vertex) and, per roadmap edge, the edge with its weight as
// ompl::base::Cost — in both directions by default, as OMPL's undirected
// roadmap planners (PRM) export themselves; PRM's PlannerData constructor then
// holds each edge twice, which does not change its shortest paths.
// `out` must be empty and built on a SpaceInformation with the same state space
// as `si`, whose reals count is the roadmap's dimension. The states are owned
// by `out` (decoupled). Throws Error otherwise.
void to_planner_data(const Roadmap& roadmap, const ompl::base::SpaceInformationPtr& si, ompl::base::PlannerData& out,
                     bool both_directions = true);

struct FromPlannerDataOptions {
  // Keep only the start's component (the builders' invariant; the first start
  // vertex, or vertex 0 when none is tagged).
  bool start_component_only = true;
  // Weights as si->distance instead of the stored costs (planners that do not
  // set costs store 1.0).
  bool recompute_weights = false;
};

// Directed edges a->b and b->a become one undirected edge (the smaller cost);
// self-loops are dropped. `vertex_to_node` (optional) receives the renumbering
// (UINT32_MAX for dropped vertices). Throws Error when there are no vertices or
// a cost is negative or not finite.
Roadmap from_planner_data(const ompl::base::PlannerData& data, const FromPlannerDataOptions& options = {},
                          std::vector<NodeId>* vertex_to_node = nullptr);

}  // namespace taws
