// The OMPL bridge: roadmaps built through an OMPL SpaceInformation (SE(2) with
// a two-disc robot, the joint space of a 7-link planar arm), every node and
// edge re-checked independently; and the PlannerData export used by OMPL's
// GraphML output, PlannerDataStorage and PRM.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <queue>
#include <sstream>

#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include "taws/core/Error.h"
#include "taws/ompl/OmplChecker.h"
#include "taws/ompl/PlannerDataExport.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kPi = std::numbers::pi;

struct Circle {
  double x, y, r;
};

double point_circle_gap(double px, double py, const Circle& c) {
  return std::hypot(px - c.x, py - c.y) - c.r;
}

double segment_circle_gap(double ax, double ay, double bx, double by, const Circle& c) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::clamp(((c.x - ax) * dx + (c.y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return point_circle_gap(ax + t * dx, ay + t * dy, c);
}

// ---- SE(2): a 10 m x 10 m box with discs; the robot is a body disc and a nose
// disc ahead of it along the heading, so that the yaw matters.

constexpr double kBodyRadius = 0.2;
constexpr double kNoseRadius = 0.1;
constexpr double kNoseOffset = 0.4;
// OMPL's longest valid segment (SE(2) distance: metres + 0.5 * radians).
constexpr double kSe2Segment = 0.01;
// The test's own interpolation is this many times finer.
constexpr int kRefine = 10;

const std::vector<Circle> kSe2Obstacles = {
    {2.0, 5.0, 0.5}, {5.0, 2.5, 1.0}, {6.5, 6.5, 1.3}, {3.5, 8.0, 0.7}, {8.5, 3.5, 0.6}};

// `shrink` shrinks the robot: the dense re-check allows for the motion between
// OMPL's samples (see se2_margin).
bool se2_free(double x, double y, double yaw, double shrink = 0.0) {
  const double nx = x + kNoseOffset * std::cos(yaw), ny = y + kNoseOffset * std::sin(yaw);
  for (const Circle& c : kSe2Obstacles) {
    if (point_circle_gap(x, y, c) < kBodyRadius - shrink) return false;
    if (point_circle_gap(nx, ny, c) < kNoseRadius - shrink) return false;
  }
  return true;
}

bool se2_free(const ob::State* s, double shrink = 0.0) {
  const auto* q = s->as<ob::SE2StateSpace::StateType>();
  return se2_free(q->getX(), q->getY(), q->getYaw(), shrink);
}

// Between two of OMPL's samples (SE(2) distance <= kSe2Segment, so at most
// kSe2Segment metres and 2 * kSe2Segment radians apart) no robot point moves
// more than (1 + 2 * kNoseOffset) * kSe2Segment; each lies within half of that
// of a checked sample.
constexpr double se2_margin() {
  return 0.5 * std::max(1.0, 2.0 * kNoseOffset) * kSe2Segment * (1.0 + 1e-9);
}

ob::SpaceInformationPtr make_se2(std::function<bool(const ob::State*)> valid = [](const ob::State* s) {
  return se2_free(s);
}) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0.0);
  b.setHigh(10.0);
  space->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::move(valid));
  si->setStateValidityCheckingResolution(kSe2Segment / space->getMaximumExtent());
  si->setup();
  return si;
}

// ---- 7-D: a planar arm of 7 links from the origin, joint angles relative.

constexpr int kJoints = 7;
constexpr double kLink = 0.25;
constexpr double kArmSegment = 0.005;  // radians, joint-space Euclidean
constexpr int kArmRefine = 4;
const std::vector<Circle> kArmObstacles = {{1.0, 0.8, 0.3}, {-0.9, 0.9, 0.35}, {0.2, -1.2, 0.3}, {-1.1, -0.6, 0.25}};

bool arm_free(const double* q, double shrink = 0.0) {
  double x = 0.0, y = 0.0, angle = 0.0;
  for (int j = 0; j < kJoints; ++j) {
    angle += q[j];
    const double nx = x + kLink * std::cos(angle), ny = y + kLink * std::sin(angle);
    for (const Circle& c : kArmObstacles)
      if (segment_circle_gap(x, y, nx, ny, c) < -shrink) return false;
    x = nx;
    y = ny;
  }
  return true;
}

bool arm_free(const ob::State* s, double shrink = 0.0) {
  return arm_free(s->as<ob::RealVectorStateSpace::StateType>()->values, shrink);
}

// A point beyond joint i is at most (kJoints - i) * kLink from it, so between
// samples (joint step <= kArmSegment) it moves at most
// kLink * sqrt(sum (kJoints - i)^2) * kArmSegment.
double arm_margin() {
  double s = 0.0;
  for (int i = 0; i < kJoints; ++i) s += double((kJoints - i) * (kJoints - i));
  return 0.5 * kLink * std::sqrt(s) * kArmSegment * (1.0 + 1e-9);
}

ob::SpaceInformationPtr make_arm() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(kJoints);
  space->setBounds(-kPi, kPi);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) { return arm_free(s); });
  si->setStateValidityCheckingResolution(kArmSegment / space->getMaximumExtent());
  si->setup();
  return si;
}

// ---- independent checks

struct StatePair {
  explicit StatePair(const ob::SpaceInformationPtr& si)
      : si_(si), a(si->allocState()), b(si->allocState()), s(si->allocState()) {}
  ~StatePair() {
    si_->freeState(a);
    si_->freeState(b);
    si_->freeState(s);
  }
  ob::SpaceInformationPtr si_;
  ob::State* a;
  ob::State* b;
  ob::State* s;  // interpolation scratch
};

// The motion along the space's own interpolation at `step` spacing.
template <class Free>
bool dense_motion_free(const ob::SpaceInformationPtr& si, const ob::State* a, const ob::State* b, double step,
                       ob::State* scratch, Free&& free) {
  const int n = std::max(1, int(std::ceil(si->distance(a, b) / step)));
  for (int j = 0; j <= n; ++j) {
    si->getStateSpace()->interpolate(a, b, double(j) / n, scratch);
    if (!free(scratch)) return false;
  }
  return true;
}

template <class Free>
void expect_roadmap_valid(const Roadmap& r, const ob::SpaceInformationPtr& si, double step, Free&& free) {
  const auto& space = *si->getStateSpace();
  StatePair st(si);
  for (NodeId i = 0; i < r.size(); ++i) {
    to_ompl_state(space, r.config(i), st.a);
    EXPECT_TRUE(si->isValid(st.a)) << "node " << i;
    EXPECT_TRUE(si->satisfiesBounds(st.a)) << "node " << i;
  }
  std::size_t bad = 0;
  for (const Edge& e : r.edges()) {
    to_ompl_state(space, r.config(e.a), st.a);
    to_ompl_state(space, r.config(e.b), st.b);
    if (!dense_motion_free(si, st.a, st.b, step, st.s, free)) ++bad;
    EXPECT_FLOAT_EQ(e.weight, float(si->distance(st.a, st.b))) << "edge " << e.a << "-" << e.b;
  }
  EXPECT_EQ(bad, 0u) << "of " << r.edge_count() << " edges";
  EXPECT_TRUE(r.connected());
}

bool same_roadmap(const Roadmap& a, const Roadmap& b) {
  return a.coords() == b.coords() && a.offsets() == b.offsets() && a.targets() == b.targets() &&
         a.weights() == b.weights() && a.start() == b.start();
}

// Shortest path costs from `source` over the roadmap's weights.
std::vector<double> dijkstra(const Roadmap& r, NodeId source) {
  std::vector<double> d(r.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    const auto nb = r.neighbors(u);
    const auto w = r.neighbor_weights(u);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      if (du + w[k] < d[nb[k]]) {
        d[nb[k]] = du + w[k];
        open.push({d[nb[k]], nb[k]});
      }
    }
  }
  return d;
}

class OmplBridge : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};

const std::array<double, 3> kSe2Start = {1.0, 1.0, 0.0};

BatchParams se2_batch() {
  BatchParams p;
  p.nodes = 300;
  p.k = 10;
  p.seed = 7;
  return p;
}

TEST_F(OmplBridge, Se2CheckerTakesBoundsAndDimensionFromTheSpace) {
  const OmplCollisionChecker cc(make_se2());
  ASSERT_EQ(cc.dimension(), 3u);
  EXPECT_EQ(cc.bounds().lower, (std::vector<double>{0.0, 0.0, -kPi}));
  EXPECT_EQ(cc.bounds().upper, (std::vector<double>{10.0, 10.0, kPi}));
  EXPECT_FALSE(cc.thread_safe());
  EXPECT_NE(cc.describe().find("SE2"), std::string::npos);

  const double free[3] = {1.0, 1.0, 0.0}, body_hit[3] = {5.0, 2.5, 0.0}, outside[3] = {11.0, 1.0, 0.0};
  EXPECT_TRUE(cc.point_valid(free));
  EXPECT_FALSE(cc.point_valid(body_hit));
  EXPECT_FALSE(cc.point_valid(outside));  // out of the space's bounds
  const double a[3] = {1.0, 1.0, 0.0}, b[3] = {4.0, 1.0, 0.5};
  StatePair st(cc.space_information());
  to_ompl_state(*cc.space_information()->getStateSpace(), a, st.a);
  to_ompl_state(*cc.space_information()->getStateSpace(), b, st.b);
  EXPECT_DOUBLE_EQ(cc.distance(a, b), cc.space_information()->distance(st.a, st.b));
  EXPECT_DOUBLE_EQ(cc.distance(a, b), 3.0 + 0.5 * 0.5);  // SE(2): metres + 0.5 * radians
}

TEST_F(OmplBridge, Se2MotionsTurnTheShortWayRoundLikeOmpl) {
  const OmplCollisionChecker cc(make_se2());
  // The obstacle at (2, 5) radius 0.5 touches the nose when it points at it.
  // Left of it, turning from 2.5 to -2.5 rad through pi points the nose away:
  // valid, although the straight line in coordinates (through 0) collides.
  const double l0[3] = {1.2, 5.0, 2.5}, l1[3] = {1.2, 5.0, -2.5};
  ASSERT_TRUE(cc.point_valid(l0));
  ASSERT_TRUE(cc.point_valid(l1));
  EXPECT_TRUE(cc.motion_valid(l0, l1));
  EXPECT_FALSE(se2_free(1.2, 5.0, 0.0));
  // Right of it, turning from 2 to -2 rad through pi points the nose at it:
  // invalid, although the straight line in coordinates (through 0) is free.
  const double r0[3] = {2.8, 5.0, 2.0}, r1[3] = {2.8, 5.0, -2.0};
  ASSERT_TRUE(cc.point_valid(r0));
  ASSERT_TRUE(cc.point_valid(r1));
  EXPECT_FALSE(cc.motion_valid(r0, r1));
  for (double t = 0.0; t <= 1.0; t += 0.01) EXPECT_TRUE(se2_free(2.8, 5.0, 2.0 - 4.0 * t));
}

TEST_F(OmplBridge, MotionsIncludeTheFirstEndpoint) {
  // Only x = 3 exactly is invalid: no interpolated state hits it, and OMPL's
  // motion validator assumes the first state valid; the interface does not.
  auto si = make_se2([](const ob::State* s) { return s->as<ob::SE2StateSpace::StateType>()->getX() != 3.0; });
  const OmplCollisionChecker cc(si);
  const double a[3] = {3.0, 1.0, 0.0}, b[3] = {4.0, 1.0, 0.0};
  EXPECT_FALSE(cc.motion_valid(a, b));
  EXPECT_FALSE(cc.motion_valid(b, a));
  StatePair st(si);
  to_ompl_state(*si->getStateSpace(), a, st.a);
  to_ompl_state(*si->getStateSpace(), b, st.b);
  EXPECT_TRUE(si->checkMotion(st.a, st.b));
}

TEST_F(OmplBridge, Se2BatchRoadmapIsValidUnderDenseInterpolation) {
  // Serial by default: count overlapping validity calls while the builder runs TBB-parallel.
  std::atomic<int> in_flight{0}, most{0};
  auto si = make_se2([&](const ob::State* s) {
    const int now = ++in_flight;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    const bool ok = se2_free(s);
    --in_flight;
    return ok;
  });
  const OmplCollisionChecker cc(si);
  const Roadmap r = build_batch_roadmap(cc, kSe2Start, se2_batch());
  EXPECT_EQ(most.load(), 1);
  ASSERT_GT(r.size(), 250u);
  EXPECT_GT(r.edge_count(), r.size());
  for (NodeId i = 0; i < r.size(); ++i) {
    EXPECT_GE(r.coord(i, 2), -kPi);
    EXPECT_LE(r.coord(i, 2), kPi);
  }
  expect_roadmap_valid(r, si, kSe2Segment / kRefine, [](const ob::State* s) { return se2_free(s, se2_margin()); });

  // Declaring the checker thread-safe changes nothing but the speed.
  const OmplCollisionChecker parallel(make_se2(), {{}, true});
  EXPECT_TRUE(same_roadmap(r, build_batch_roadmap(parallel, kSe2Start, se2_batch())));
}

TEST_F(OmplBridge, Se2ExpansionRoadmapIsValidUnderDenseInterpolation) {
  auto si = make_se2();
  const OmplCollisionChecker cc(si);
  ExpansionParams p;
  p.nodes = 200;
  p.casting_distance = 1.6;
  p.min_separation = 0.4;
  p.connect_radius = 1.5;
  p.attempts = 20000;
  p.seed = 3;
  const Roadmap r = build_expansion_roadmap(cc, kSe2Start, p);
  ASSERT_GT(r.size(), 150u);
  EXPECT_EQ(r.start(), 0u);
  for (std::size_t d = 0; d < 3; ++d) EXPECT_DOUBLE_EQ(r.coord(0, d), kSe2Start[d]);
  expect_roadmap_valid(r, si, kSe2Segment / kRefine, [](const ob::State* s) { return se2_free(s, se2_margin()); });
}

TEST_F(OmplBridge, ArmBatchRoadmapIsValidAtFinerResolution) {
  auto si = make_arm();
  const OmplCollisionChecker cc(si, {{}, true});
  ASSERT_EQ(cc.dimension(), std::size_t(kJoints));
  EXPECT_EQ(cc.bounds().lower, std::vector<double>(kJoints, -kPi));
  const std::vector<double> start(kJoints, 0.0);  // stretched out along +x
  BatchParams p;
  p.nodes = 300;
  p.k = 10;
  p.seed = 5;
  const Roadmap r = build_batch_roadmap(cc, start, p);
  ASSERT_GT(r.size(), 200u);
  EXPECT_GT(r.edge_count(), r.size());
  const double margin = arm_margin();
  expect_roadmap_valid(r, si, kArmSegment / kArmRefine, [margin](const ob::State* s) { return arm_free(s, margin); });
}

TEST_F(OmplBridge, ExplicitBoundsAndUnboundedSpaces) {
  auto si = make_se2();
  OmplCheckerOptions o;
  o.bounds = {{2.0, 2.0, -1.0}, {4.0, 4.0, 1.0}};
  const OmplCollisionChecker cc(si, o);
  EXPECT_EQ(cc.bounds().upper, (std::vector<double>{4.0, 4.0, 1.0}));
  o.bounds = {{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_THROW(OmplCollisionChecker(si, o), Error);
  o.bounds = {{0.0, 0.0, 1.0}, {1.0, 1.0, 0.0}};
  EXPECT_THROW(OmplCollisionChecker(si, o), Error);

  // SO(3) quaternions are not box-samplable: explicit bounds are required.
  auto so3 = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SO3StateSpace>());
  so3->setStateValidityChecker([](const ob::State*) { return true; });
  EXPECT_THROW(OmplCollisionChecker{so3}, Error);
}

TEST_F(OmplBridge, PlannerDataExportRoundTrips) {
  auto si = make_se2();
  const OmplCollisionChecker cc(si);
  const Roadmap r = build_batch_roadmap(cc, kSe2Start, se2_batch());

  ob::PlannerData data(si);
  to_planner_data(r, si, data);
  ASSERT_EQ(data.numVertices(), r.size());
  EXPECT_EQ(data.numEdges(), 2 * r.edge_count());
  ASSERT_EQ(data.numStartVertices(), 1u);
  EXPECT_EQ(data.getStartIndex(0), r.start());
  EXPECT_TRUE(data.isStartVertex(r.start()));
  for (NodeId i = 0; i < r.size(); ++i) {
    const auto reals = from_ompl_state(*si->getStateSpace(), data.getVertex(i).getState());
    EXPECT_TRUE(std::equal(reals.begin(), reals.end(), r.config(i).begin())) << "vertex " << i;
  }
  for (const Edge& e : r.edges()) {
    ob::Cost ab, ba;
    ASSERT_TRUE(data.getEdgeWeight(e.a, e.b, &ab));
    ASSERT_TRUE(data.getEdgeWeight(e.b, e.a, &ba));
    EXPECT_EQ(ab.value(), double(e.weight));
    EXPECT_EQ(ba.value(), double(e.weight));
  }
  EXPECT_TRUE(same_roadmap(r, from_planner_data(data)));

  // One direction only: still the same roadmap back.
  ob::PlannerData one_way(si);
  to_planner_data(r, si, one_way, false);
  EXPECT_EQ(one_way.numEdges(), r.edge_count());
  EXPECT_TRUE(same_roadmap(r, from_planner_data(one_way)));

  // OMPL's own archive keeps states, edges, weights and the start tag.
  std::stringstream archive;
  ob::PlannerDataStorage().store(data, archive);
  ob::PlannerData loaded(si);
  ob::PlannerDataStorage().load(archive, loaded);
  EXPECT_EQ(loaded.numEdges(), data.numEdges());
  EXPECT_TRUE(same_roadmap(r, from_planner_data(loaded)));

  ob::PlannerData not_empty(si);
  to_planner_data(r, si, not_empty);
  EXPECT_THROW(to_planner_data(r, si, not_empty), Error);
  ob::PlannerData other(make_arm());
  EXPECT_THROW(to_planner_data(r, si, other), Error);
}

TEST_F(OmplBridge, PlannerDataImportRenumbersAndRecomputes) {
  auto si = make_se2();
  ob::ScopedState<> a(si), b(si), c(si), d(si);  // outlive `data`, which does not own them
  ob::PlannerData data(si);
  a = std::vector<double>{1.0, 1.0, 0.0};
  b = std::vector<double>{2.0, 1.0, 0.0};
  c = std::vector<double>{2.0, 2.0, 1.0};
  d = std::vector<double>{9.0, 9.0, 0.0};  // unconnected
  data.addVertex(ob::PlannerDataVertex(d.get()));
  data.addStartVertex(ob::PlannerDataVertex(a.get()));
  data.addVertex(ob::PlannerDataVertex(b.get()));
  data.addVertex(ob::PlannerDataVertex(c.get()));
  data.addEdge(1, 2);  // default cost 1
  data.addEdge(2, 3, ob::PlannerDataEdge(), ob::Cost(2.0));
  data.addEdge(3, 2, ob::PlannerDataEdge(), ob::Cost(1.5));

  std::vector<NodeId> renumber;
  const Roadmap r = from_planner_data(data, {}, &renumber);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.start(), 0u);
  EXPECT_EQ(renumber, (std::vector<NodeId>{UINT32_MAX, 0, 1, 2}));
  ASSERT_EQ(r.edge_count(), 2u);
  EXPECT_FLOAT_EQ(r.neighbor_weights(0)[0], 1.0f);
  EXPECT_FLOAT_EQ(r.neighbor_weights(2)[0], 1.5f);  // the cheaper direction

  const Roadmap all = from_planner_data(data, {false, true});
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all.start(), 1u);
  EXPECT_FALSE(all.connected());
  EXPECT_FLOAT_EQ(all.neighbor_weights(1)[0], float(si->distance(a.get(), b.get())));

  EXPECT_THROW(from_planner_data(ob::PlannerData(si)), Error);
}

TEST_F(OmplBridge, OmplToolsAndPlannersUseTheExportedRoadmap) {
  auto si = make_se2();
  const OmplCollisionChecker cc(si);
  const Roadmap r = build_batch_roadmap(cc, kSe2Start, se2_batch());
  auto data = std::make_unique<ob::PlannerData>(si);
  to_planner_data(r, si, *data);

  std::ostringstream graphml;
  data->printGraphML(graphml);
  const std::string text = graphml.str();
  EXPECT_NE(text.find("attr.name=\"coords\""), std::string::npos);
  EXPECT_NE(text.find("attr.name=\"weight\""), std::string::npos);
  std::size_t nodes = 0, edges = 0;
  for (std::size_t at = text.find("<node "); at != std::string::npos; at = text.find("<node ", at + 1)) ++nodes;
  for (std::size_t at = text.find("<edge "); at != std::string::npos; at = text.find("<edge ", at + 1)) ++edges;
  EXPECT_EQ(nodes, r.size());
  EXPECT_EQ(edges, 2 * r.edge_count());

  // PRM adopts the graph and answers a query between the start and the node
  // farthest from it at no more than the roadmap's own shortest-path cost.
  const std::vector<double> cost = dijkstra(r, r.start());
  const auto goal = NodeId(std::max_element(cost.begin(), cost.end()) - cost.begin());
  ASSERT_TRUE(std::isfinite(cost[goal]));
  ASSERT_GT(cost[goal], 5.0);
  og::PRM prm(*data);
  EXPECT_EQ(prm.milestoneCount(), r.size());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si), target(si);
  start = std::vector<double>(r.config(r.start()).begin(), r.config(r.start()).end());
  target = std::vector<double>(r.config(goal).begin(), r.config(goal).end());
  pdef->setStartAndGoalStates(start, target);
  prm.setProblemDefinition(pdef);
  prm.setup();
  const ob::PlannerStatus status = prm.solve(ob::timedPlannerTerminationCondition(10.0));
  ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  EXPECT_TRUE(path->check());
  EXPECT_LE(path->length(), cost[goal] * (1.0 + 1e-5));
}

}  // namespace
}  // namespace taws
