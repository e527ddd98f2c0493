#pragma once
// Nearest-neighbour structures over configuration-major coordinate arrays.
//
// IncrementalNeighbors: points are added one at a time (the expansion builder).
//   Dimensions 1-3 use a uniform grid of linked cells (constant time per query
//   at roadmap densities); higher dimensions use nanoflann's dynamic k-d tree.
// StaticNeighbors: a nanoflann k-d tree over a fixed set (the batch builder).
#include <cstdint>
#include <memory>
#include <vector>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/StopToken.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

class IncrementalNeighbors {
 public:
  // `coords` is the growing coordinate store the ids index into; `cell` the
  // grid cell size (typically the smallest query radius).
  IncrementalNeighbors(std::size_t dimension, const Bounds& bounds, double cell, const std::vector<double>& coords);
  ~IncrementalNeighbors();
  IncrementalNeighbors(const IncrementalNeighbors&) = delete;
  IncrementalNeighbors& operator=(const IncrementalNeighbors&) = delete;

  void add(NodeId id);
  std::size_t size() const;
  // True when some point lies strictly closer than r to q.
  bool any_within(const double* q, double r) const;
  // Every point with distance <= r, in increasing id order.
  void within(const double* q, double r, std::vector<NodeId>& out) const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

class StaticNeighbors {
 public:
  // `k_hint`: the typical k of nearest() queries (sizes the grid cells).
  StaticNeighbors(std::size_t dimension, const std::vector<double>& coords, std::size_t k_hint = 10);
  ~StaticNeighbors();
  StaticNeighbors(const StaticNeighbors&) = delete;
  StaticNeighbors& operator=(const StaticNeighbors&) = delete;

  // The k nearest other points of point `i`, nearest first (ties by id).
  void nearest(NodeId i, std::size_t k, std::vector<NodeId>& out) const;
  // The same into out[0..k), returning how many were written; no allocation.
  std::size_t nearest(NodeId i, std::size_t k, NodeId* out) const;
  // The k nearest other points of every point: out[i * k ..] and count[i]
  // (each list nearest first). Equal to calling nearest() for each point, but
  // batched cell by cell in 1-3 dimensions; parallel for large sets, which
  // throw Interrupted (the lists then incomplete) once `stop` says so.
  void all_nearest(std::size_t k, NodeId* out, std::uint32_t* count, const StopToken& stop = {}) const;
  // The k nearest points of an arbitrary query.
  void nearest(const double* q, std::size_t k, std::vector<NodeId>& out) const;
  // Every other point within r of point `i`, in increasing id order.
  void within(NodeId i, double r, std::vector<NodeId>& out) const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace taws
