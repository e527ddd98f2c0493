#include "taws/ompl/PlannerDataExport.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "taws/core/Error.h"

namespace taws {

namespace ob = ompl::base;

void to_planner_data(const Roadmap& roadmap, const ob::SpaceInformationPtr& si, ob::PlannerData& out,
                     bool both_directions) {
  if (!si) throw Error("planner data export: space information is null");
  if (out.numVertices() != 0) throw Error("planner data export: expected an empty PlannerData");
  if (out.getSpaceInformation()->getStateSpace() != si->getStateSpace()) {
    throw Error("planner data export: the PlannerData is built on another state space");
  }
  const ob::StateSpacePtr& space = si->getStateSpace();
  if (!si->isSetup()) si->setup();
  const std::size_t dim = space->getValueLocations().size();
  if (dim != roadmap.dimension()) {
    throw Error("planner data export: space '" + space->getName() + "' has " + std::to_string(dim) +
                " reals, the roadmap " + std::to_string(roadmap.dimension()) + " coordinates");
  }
  // PlannerData keeps state pointers without owning them until decoupled
  // (decoupling clones), so ours are freed at the end whatever happens.
  std::vector<ob::State*> states;
  states.reserve(roadmap.size());
  struct FreeStates {
    const ob::SpaceInformation& si;
    std::vector<ob::State*>& states;
    ~FreeStates() { si.freeStates(states); }
  } free_states{*si, states};

  std::vector<double> reals(dim);
  for (NodeId i = 0; i < roadmap.size(); ++i) {
    states.push_back(si->allocState());
    const auto q = roadmap.config(i);
    std::copy(q.begin(), q.end(), reals.begin());
    space->copyFromReals(states.back(), reals);
    const ob::PlannerDataVertex vertex(states.back());
    const unsigned index = i == roadmap.start() ? out.addStartVertex(vertex) : out.addVertex(vertex);
    if (index != i)
      throw Error("planner data export: vertex " + std::to_string(i) + " was numbered " + std::to_string(index));
  }
  for (const Edge& e : roadmap.edges()) {
    const ob::Cost cost(double(e.weight));
    out.addEdge(e.a, e.b, ob::PlannerDataEdge(), cost);
    if (both_directions) out.addEdge(e.b, e.a, ob::PlannerDataEdge(), cost);
  }
  out.decoupleFromPlanner();
}

Roadmap from_planner_data(const ob::PlannerData& data, const FromPlannerDataOptions& options,
                          std::vector<NodeId>* vertex_to_node) {
  const std::size_t n = data.numVertices();
  if (n == 0) throw Error("planner data import: no vertices");
  if (n > std::numeric_limits<NodeId>::max()) throw Error("planner data import: too many vertices");
  const ob::SpaceInformationPtr& si = data.getSpaceInformation();
  const ob::StateSpacePtr& space = si->getStateSpace();
  if (!si->isSetup()) si->setup();
  const std::size_t dim = space->getValueLocations().size();
  if (dim == 0) throw Error("planner data import: space '" + space->getName() + "' has no real values");

  std::vector<double> coords;
  coords.reserve(n * dim);
  std::vector<double> reals;
  for (unsigned i = 0; i < n; ++i) {
    space->copyToReals(reals, data.getVertex(i).getState());
    coords.insert(coords.end(), reals.begin(), reals.end());
  }

  std::vector<Edge> edges;
  std::vector<unsigned> targets;
  for (unsigned i = 0; i < n; ++i) {
    data.getEdges(i, targets);
    for (unsigned j : targets) {
      if (j == i) continue;
      double w = 0.0;
      if (options.recompute_weights) {
        w = si->distance(data.getVertex(i).getState(), data.getVertex(j).getState());
      } else {
        ob::Cost cost;
        data.getEdgeWeight(i, j, &cost);
        w = cost.value();
      }
      if (!std::isfinite(w) || w < 0.0) {
        throw Error("planner data import: edge " + std::to_string(i) + "-" + std::to_string(j) +
                    ": cost must be finite and non-negative");
      }
      edges.push_back({std::min<NodeId>(i, j), std::max<NodeId>(i, j), static_cast<float>(w)});
    }
  }
  // One undirected edge per pair, the cheaper direction.
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.weight < y.weight;
  });
  edges.erase(
      std::unique(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.a == y.a && x.b == y.b; }),
      edges.end());

  const NodeId start = data.numStartVertices() > 0 ? NodeId(data.getStartIndex(0)) : 0;
  Roadmap roadmap;
  if (options.start_component_only) {
    roadmap = keep_component(dim, coords, edges, start, vertex_to_node);
  } else {
    roadmap = Roadmap(dim, std::move(coords), edges, start);
    if (vertex_to_node) {
      vertex_to_node->resize(n);
      for (NodeId i = 0; i < n; ++i) (*vertex_to_node)[i] = i;
    }
  }
  roadmap.provenance.strategy = "planner_data";
  roadmap.provenance.source = "ompl space '" + space->getName() + "'";
  return roadmap;
}

}  // namespace taws
