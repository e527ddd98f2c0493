#include "taws/paths/TravelCosts.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <thread>

#include "taws/core/Error.h"
#include "taws/core/LargeArray.h"
#include "taws/core/Log.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Random.h"
#include "taws/core/Stopwatch.h"
#include "taws/kernels/MinPlus.h"
#include "taws/kernels/ShortestPaths.h"

namespace taws {

namespace {

// Floyd–Warshall does n^3 work regardless of edges; Dijkstra about n (m + n log n).
// On roadmap-like sparse graphs Dijkstra wins unless the graph is nearly dense.
constexpr double kDenseGraphFraction = 0.25;
// The row-reusing Dijkstra runs sources in a fixed order; source number k may
// read the rows of sources 0 .. k - window(k) - 1 and no others, so the costs
// are bit-identical whatever the number of threads, while up to window(k)
// sources run at once without a barrier. The window is narrow at first, where
// each source still expands much of the graph and every finished row saves a
// lot, and widens later so that many-core machines keep their threads busy.
constexpr std::size_t kMinWindow = 8;
constexpr std::size_t kMaxWindow = 64;
constexpr std::size_t kWindowDivisor = 16;
std::size_t reuse_limit(std::size_t k) {
  const std::size_t window = std::clamp(k / kWindowDivisor, kMinWindow, kMaxWindow);
  return k > window ? k - window : 0;
}
// Spins of a thread waiting for an earlier source before it computes that source itself.
constexpr unsigned kSpinsBeforeHelping = 256;
// The bits of a source's state: its owner computes it, another thread does,
// one of them writes the row, the row is complete.
enum SourceState : std::uint8_t { kRunning = 1, kHelped = 2, kPublishing = 4, kFinished = 8 };
// Sources that are neighbours in space run back to back on one thread (see source_order).
constexpr std::size_t kSourcesPerGroup = 4;

// Morton keys: the bits of a coordinate spread apart so that another
// coordinate's bits fit in between, by shifts and masks that each double the
// gaps (the classic "part by 1" and "part by 2").
struct SpreadStep {
  unsigned shift;
  std::uint64_t mask;
};
// Bits 0..31 to the even bits.
constexpr SpreadStep kSpreadBy1[] = {{16, 0x0000ffff0000ffffull},
                                     {8, 0x00ff00ff00ff00ffull},
                                     {4, 0x0f0f0f0f0f0f0f0full},
                                     {2, 0x3333333333333333ull},
                                     {1, 0x5555555555555555ull}};
// Bits 0..20 to every third bit.
constexpr SpreadStep kSpreadBy2[] = {{32, 0x001f00000000ffffull},
                                     {16, 0x001f0000ff0000ffull},
                                     {8, 0x100f00f00f00f00full},
                                     {4, 0x10c30c30c30c30c3ull},
                                     {2, 0x1249249249249249ull}};
template <std::size_t N>
std::uint64_t spread_bits(std::uint64_t x, const SpreadStep (&steps)[N]) {
  for (const auto& [shift, mask] : steps) x = (x | x << shift) & mask;
  return x;
}

// The order in which sources run: groups of kSourcesPerGroup nodes that are
// neighbours in space (consecutive along a Morton curve of the first two or
// three coordinates), the groups in a fixed pseudo-random order. Scattered
// groups leave finished rows around every later source; within a group the
// sources pop mostly the same finished nodes, so their rows are read from
// cache rather than memory. Deterministic.
std::vector<NodeId> source_order(const Roadmap& r) {
  const std::size_t n = r.size(), dim = std::min<std::size_t>(r.dimension(), 3);
  std::vector<std::pair<std::uint64_t, NodeId>> keys(n);
  std::vector<double> lo(dim, 1e300), hi(dim, -1e300);
  for (NodeId i = 0; i < n; ++i)
    for (std::size_t d = 0; d < dim; ++d) {
      lo[d] = std::min(lo[d], r.coord(i, d));
      hi[d] = std::max(hi[d], r.coord(i, d));
    }
  const unsigned bits = dim == 3 ? 21 : dim == 2 ? 31 : 62;
  for (NodeId i = 0; i < n; ++i) {
    std::uint64_t q[3] = {0, 0, 0};
    for (std::size_t d = 0; d < dim; ++d) {
      const double t = hi[d] > lo[d] ? (r.coord(i, d) - lo[d]) / (hi[d] - lo[d]) : 0.0;
      q[d] = static_cast<std::uint64_t>(t * double((std::uint64_t(1) << bits) - 1));
    }
    // Bit b of coordinate d goes to bit b * dim + d.
    const std::uint64_t key = dim == 3 ? spread_bits(q[0], kSpreadBy2) | spread_bits(q[1], kSpreadBy2) << 1 |
                                             spread_bits(q[2], kSpreadBy2) << 2
                              : dim == 2 ? spread_bits(q[0], kSpreadBy1) | spread_bits(q[1], kSpreadBy1) << 1
                                         : q[0];
    keys[i] = {key, i};
  }
  std::sort(keys.begin(), keys.end());
  const std::size_t groups = (n + kSourcesPerGroup - 1) / kSourcesPerGroup;
  std::vector<std::pair<std::uint64_t, std::size_t>> shuffled(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    std::uint64_t state = g;
    shuffled[g] = {splitmix64(state), g};
  }
  std::sort(shuffled.begin(), shuffled.end());
  std::vector<NodeId> order;
  order.reserve(n);
  for (const auto& [_, g] : shuffled)
    for (std::size_t k = g * kSourcesPerGroup; k < std::min(n, (g + 1) * kSourcesPerGroup); ++k)
      order.push_back(keys[k].second);
  return order;
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

kernels::CsrView csr_view(const Roadmap& r) {
  return {r.size(), r.offsets().data(), r.targets().data(), r.weights().data()};
}

// The shared state of one run of the row-reusing Dijkstra over all sources
// (see dijkstra_all_sources); every thread of the run calls work().
class RowReusingRun {
 public:
  RowReusingRun(const Roadmap& roadmap, LargeArray<float>& matrix, const StopToken& token)
      : roadmap_(roadmap),
        matrix_(matrix),
        token_(token),
        g_(csr_view(roadmap)),
        n_(roadmap.size()),
        group_state_(new GroupState[(n_ + kSourcesPerGroup - 1) / kSourcesPerGroup]) {
    const std::size_t groups = (n_ + kSourcesPerGroup - 1) / kSourcesPerGroup;
    for (std::size_t k = 0; k < groups * kSourcesPerGroup; ++k)
      group_state_[k / kSourcesPerGroup].source[k % kSourcesPerGroup].store(0, std::memory_order_relaxed);
  }

  // One thread's part: the set-up, then groups of sources until none is left or the run stops.
  void work() {
    try {
      set_up();
      while (!ordered_.load(std::memory_order_acquire)) {
        if (stopping()) return;
        std::this_thread::yield();
      }
      kernels::DijkstraWorkspace ws;
      std::vector<float> row(n_);
      std::size_t seen = 0;  // sources below this one are known to be finished
      while (!stopping()) {
        const std::size_t first = next_.fetch_add(kSourcesPerGroup, std::memory_order_relaxed);
        if (first >= n_) break;
        for (std::size_t k = first; k < std::min(n_, first + kSourcesPerGroup) && !stopping(); ++k) {
          if (!wait_below(reuse_limit(k), seen, row, ws)) return;
          if (state(k).fetch_or(kRunning, std::memory_order_relaxed) == 0) compute(k, row, ws);  // else a helper has it
        }
      }
    } catch (...) {
      failed_.store(true);
      throw;
    }
  }

 private:
  // Per source (in run order): bits of SourceState, set once each. A group's
  // states share one cache line and no other group's: the line then stays
  // with the thread computing the group, where a line shared by the sources
  // of both threads would travel between their cores at every update (half
  // of bench_apsp's BM_CacheLineRoundTrip each time).
  struct alignas(64) GroupState {
    std::atomic<std::uint8_t> source[kSourcesPerGroup];
  };

  // The set-up runs in the parallel region: the first thread in puts the
  // sources in order and starts on them; the second faults the matrix in
  // first (rows published meanwhile are kept), so that two threads writing
  // their first rows into one fresh huge page do not wait on each other's
  // fault. One thread alone faults the pages in as it writes them.
  void set_up() {
    const int place = arrived_.fetch_add(1);
    if (place == 0) {
      order_ = source_order(roadmap_);
      rank_.resize(n_);
      for (std::size_t k = 0; k < n_; ++k) rank_[order_[k]] = std::uint32_t(k);
      ordered_.store(true, std::memory_order_release);
    } else if (place == 1) {
      matrix_.populate(FaultIn::on_this_thread);
    }
  }

  std::atomic<std::uint8_t>& state(std::size_t k) const {
    return group_state_[k / kSourcesPerGroup].source[k % kSourcesPerGroup];
  }

  // A thread threw (out of memory): the others stop too.
  bool stopping() const { return token_.stop_requested() || failed_.load(std::memory_order_relaxed); }

  void compute(std::size_t k, std::vector<float>& row, kernels::DijkstraWorkspace& ws) {
    const NodeId s = order_[k];
    kernels::dijkstra_reusing_rows(g_, s, row.data(), ws, rank_.data(), std::uint32_t(reuse_limit(k)), matrix_.data(),
                                   n_);
    if (state(k).fetch_or(kPublishing, std::memory_order_acq_rel) & kPublishing) return;  // the other was first
    std::copy(row.begin(), row.end(), matrix_.data() + std::size_t(s) * n_);
    state(k).fetch_or(kFinished, std::memory_order_release);
  }

  // Until every source below `limit` is finished (`seen`: those known to be); false to stop.
  bool wait_below(std::size_t limit, std::size_t& seen, std::vector<float>& row, kernels::DijkstraWorkspace& ws) {
    for (unsigned spins = 0; seen < limit;) {
      const std::uint8_t st = state(seen).load(std::memory_order_acquire);
      if (st & kFinished) {
        ++seen;
        spins = 0;
      } else if (stopping()) {
        return false;
      } else if (++spins < kSpinsBeforeHelping) {
        cpu_relax();
      } else if (!(st & (kHelped | kPublishing)) &&
                 !(state(seen).fetch_or(kHelped, std::memory_order_relaxed) & (kHelped | kPublishing))) {
        compute(seen, row, ws);
      } else {
        std::this_thread::yield();  // another thread is on it
      }
    }
    return true;
  }

  const Roadmap& roadmap_;
  LargeArray<float>& matrix_;
  const StopToken& token_;
  const kernels::CsrView g_;
  const std::size_t n_;
  std::vector<NodeId> order_;
  std::vector<std::uint32_t> rank_;
  std::atomic<int> arrived_{0};
  std::atomic<bool> ordered_{false};
  std::unique_ptr<GroupState[]> group_state_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
};

// Every row of `matrix` by the row-reusing Dijkstra on all threads.
void dijkstra_all_sources(const Roadmap& roadmap, LargeArray<float>& matrix, const StopToken& token) {
  // Why reusing rows is exact: take any shortest path from s to v and its
  // first node u whose row is complete. The nodes before u are expanded as in
  // plain Dijkstra, so u is popped with its exact cost and the row pass sets
  // dist[v] <= d(s, u) + d(u, v) = d(s, v). Without such a u the whole path is
  // expanded as in plain Dijkstra. A node lowered by a row pass but not pushed
  // lies on a shortest path through a complete node, which covers its successors.
  //
  // Sources run in scattered groups (source_order): finished rows then
  // surround every later source. (Following the node numbering would leave
  // them on one side for roadmaps numbered in growth order, several times slower.)
  //
  // Each thread claims the next group of sources in order (neighbours in
  // space, so it reads mostly the same finished rows for all of them, from
  // its own cache), and for each waits until every source below
  // reuse_limit(k) is finished (rarely: the window is wider than the sources
  // in flight), computes the row in its own buffer and publishes it; no
  // round barriers. A thread that waits longer than a short spin on the
  // first unfinished source (its owner was preempted, or there are more
  // threads than cores) computes that source itself: every source below it
  // is finished, so this never waits, and the row is the same bits whoever
  // computes it. The first of the two to publish writes the row. So no
  // thread sleeps, and a late thread delays the others by one source at
  // most.
  RowReusingRun run(roadmap, matrix, token);
  const int slots = std::max(1, tbb::this_task_arena::max_concurrency());
  tbb::parallel_for(
      0, slots, [&](int) { run.work(); }, tbb::static_partitioner());
  token.throw_if_stopped();
}

}  // namespace

const char* to_string(ApspMethod m) {
  switch (m) {
    case ApspMethod::automatic:
      return "auto";
    case ApspMethod::dijkstra:
      return "dijkstra";
    case ApspMethod::floyd_warshall:
      return "floyd-warshall";
  }
  return "?";
}

ApspMethod parse_apsp_method(const std::string& text) {
  if (text == "auto") return ApspMethod::automatic;
  if (text == "dijkstra") return ApspMethod::dijkstra;
  if (text == "floyd-warshall" || text == "fw") return ApspMethod::floyd_warshall;
  throw Error("apsp: expected auto, dijkstra or floyd-warshall, got '" + text + "'");
}

TravelCosts::TravelCosts(const Roadmap& roadmap, const TravelCostOptions& options, const StopToken& stop)
    : roadmap_(roadmap), n_(roadmap.size()) {
  Stopwatch clock;
  const double matrix_bytes = 4.0 * double(n_) * double(n_);
  // Within the budget and within this machine's memory (a budget above it would only move the failure later).
  const std::string shortfall = memory_shortfall(matrix_bytes, "the " + std::to_string(n_) + "-node all-pairs matrix");
  const bool fits = matrix_bytes <= double(options.memory_budget_bytes) && shortfall.empty();
  method_ = options.method;
  if (method_ == ApspMethod::automatic) {
    const double density = n_ > 1 ? double(roadmap.targets().size()) / (double(n_) * double(n_ - 1)) : 1.0;
    method_ = density >= kDenseGraphFraction ? ApspMethod::floyd_warshall : ApspMethod::dijkstra;
  }
  if (!fits) {
    if (options.method == ApspMethod::floyd_warshall) {
      if (!shortfall.empty()) throw Error("apsp: floyd-warshall: " + shortfall);
      throw Error("apsp: floyd-warshall needs the whole " + std::to_string(std::size_t(matrix_bytes)) +
                  "-byte matrix, above the memory budget of " + std::to_string(options.memory_budget_bytes) + " bytes");
    }
    method_ = ApspMethod::dijkstra;
    cache_capacity_ = std::max<std::size_t>(1, options.memory_budget_bytes / std::max<std::size_t>(1, 4 * n_));
    seconds_ = clock.seconds();
    return;
  }
  matrix_ = LargeArray<float>(n_ * n_);
  // Fills the matrix on all threads, its pages faulted in first: threads
  // writing rows in one fresh huge page would otherwise wait on each other.
  const auto fill_rows = [&](float value) {
    matrix_.populate();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      std::fill(matrix_.data() + r.begin() * n_, matrix_.data() + r.end() * n_, value);
    });
  };
  // Runs `gpu` when the device is cuda; false (CPU to do the work) otherwise or when it fails.
  const auto on_device = [&](kernels::DeviceKind device, auto&& gpu) {
    if (device != kernels::DeviceKind::cuda) return false;
    std::string error;
    if (gpu(&error)) {
      device_ = kernels::DeviceKind::cuda;
      return true;
    }
    log_warning("apsp on the GPU failed (" + error + "); computing on the CPU");
    return false;
  };
  if (method_ == ApspMethod::floyd_warshall) {
    fill_rows(std::numeric_limits<float>::infinity());
    for (NodeId i = 0; i < n_; ++i) {
      float* row = matrix_.data() + std::size_t(i) * n_;
      row[i] = 0.0f;
      const auto nb = roadmap.neighbors(i);
      const auto w = roadmap.neighbor_weights(i);
      for (std::size_t k = 0; k < nb.size(); ++k) row[nb[k]] = std::min(row[nb[k]], w[k]);
    }
    // Minutes on a big dense graph: both devices stop between rounds, like the Dijkstra sources below.
    const kernels::StopCheck check{[](const void* t) { return static_cast<const StopToken*>(t)->stop_requested(); },
                                   &stop};
    if (!on_device(options.device, [&](std::string* error) {
          const bool done = kernels::floyd_warshall_cuda(matrix_.data(), n_, n_, error, nullptr, check);
          stop.throw_if_stopped();  // stopped on the GPU: no CPU fallback
          return done;
        })) {
      if (!kernels::floyd_warshall(matrix_.data(), n_, n_, kernels::best_isa(), check)) stop.throw_if_stopped();
    }
  } else if (!on_device(options.device, [&](std::string* error) {
               fill_rows(std::numeric_limits<float>::infinity());
               // Every source in one batched call; the rows equal plain Dijkstra's.
               std::vector<std::uint32_t> sources(n_);
               for (std::size_t i = 0; i < n_; ++i) sources[i] = std::uint32_t(i);
               return kernels::multi_source_shortest_paths_cuda(csr_view(roadmap), sources.data(), n_, matrix_.data(),
                                                                n_, error);
             })) {
    dijkstra_all_sources(roadmap, matrix_, stop);
  }
  seconds_ = clock.seconds();
}

std::shared_ptr<const std::vector<float>> TravelCosts::compute_row(NodeId a) const {
  {
    std::lock_guard lock(cache_mutex_);
    if (auto it = cache_.find(a); it != cache_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.second);
      return it->second.first;
    }
  }
  auto row = std::make_shared<std::vector<float>>(n_);
  kernels::DijkstraWorkspace ws;
  kernels::dijkstra(csr_view(roadmap_), a, row->data(), ws);
  std::lock_guard lock(cache_mutex_);
  if (auto it = cache_.find(a); it != cache_.end()) return it->second.first;  // another thread won
  lru_.push_front(a);
  cache_.emplace(a, std::make_pair(row, lru_.begin()));
  while (cache_.size() > cache_capacity_) {
    cache_.erase(lru_.back());
    lru_.pop_back();
  }
  return row;
}

CostRow TravelCosts::row(NodeId a) const {
  if (a >= n_) throw Error("travel costs: node " + std::to_string(a) + " out of range");
  if (dense()) return CostRow({matrix_.data() + std::size_t(a) * n_, n_}, nullptr);
  auto owner = compute_row(a);
  return CostRow({owner->data(), owner->size()}, owner);
}

float TravelCosts::cost(NodeId a, NodeId b) const {
  if (a >= n_ || b >= n_) throw Error("travel costs: node out of range");
  if (dense()) return matrix_[std::size_t(a) * n_ + b];
  return (*compute_row(a))[b];
}

void TravelCosts::submatrix(std::span<const NodeId> nodes, float* out) const {
  const std::size_t k = nodes.size();
  for (std::size_t i = 0; i < k; ++i) {
    const CostRow r = row(nodes[i]);
    for (std::size_t j = 0; j < k; ++j) out[i * k + j] = r[nodes[j]];
  }
}

std::vector<NodeId> TravelCosts::path(NodeId a, NodeId b) const {
  if (a >= n_ || b >= n_) throw Error("travel costs: node out of range");
  if (a == b) return {a};
  constexpr float inf = std::numeric_limits<float>::infinity();
  const CostRow from_a = row(a);
  if (from_a[b] == inf) return {};
  // Walk back from b along neighbours whose cost from a strictly decreases.
  std::vector<NodeId> reversed{b};
  NodeId x = b;
  bool ok = true;
  for (std::size_t guard = 0; x != a && guard <= n_; ++guard) {
    const auto nb = roadmap_.neighbors(x);
    const auto w = roadmap_.neighbor_weights(x);
    NodeId best = x;
    float best_cost = inf;
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const float c = from_a[nb[k]] + w[k];
      if (from_a[nb[k]] < from_a[x] && c < best_cost) {
        best_cost = c;
        best = nb[k];
      }
    }
    if (best == x) {
      ok = false;
      break;
    }
    x = best;
    reversed.push_back(x);
  }
  if (ok && x == a) return {reversed.rbegin(), reversed.rend()};
  // Fallback: an exact Dijkstra with predecessors (zero-length edges, rounding).
  std::vector<float> dist(n_);
  std::vector<std::uint32_t> pred(n_);
  kernels::DijkstraWorkspace ws;
  kernels::dijkstra(csr_view(roadmap_), a, dist.data(), ws, pred.data());
  std::vector<NodeId> out;
  for (NodeId v = b; v != std::numeric_limits<std::uint32_t>::max(); v = pred[v]) out.push_back(v);
  return {out.rbegin(), out.rend()};
}

std::size_t TravelCosts::memory_bytes() const {
  if (dense()) return matrix_.size() * sizeof(float);
  std::lock_guard lock(cache_mutex_);
  return cache_.size() * n_ * sizeof(float);
}

}  // namespace taws
