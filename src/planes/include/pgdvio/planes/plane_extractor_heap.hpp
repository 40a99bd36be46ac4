#pragma once
// The min-heap of the plane extractor's clustering (PlaneExtractor::cluster): nodes ordered by
// their fit MSE, popped best-fitting first.
#include <cstddef>
#include <vector>

namespace pgdvio {

/// A node waiting in the clustering's heap; stale once the node has merged again (version differs).
struct NodeHeapItem {
  double mse;
  int node;
  int version;
};

/// A binary min-heap on `mse`, its storage kept from frame to frame. Which of several items of
/// equal MSE comes out first decides the clustering (the nodes that merge first), so the order of
/// pops is fixed by the algorithm here and not left to a library: an item is pushed by moving it
/// up past every parent of larger MSE; a pop moves the hole at the root down to a leaf, always into
/// the child of smaller MSE (the right one when they are equal), and the last item up from there.
/// That is the sift of libstdc++'s std::priority_queue with std::greater, which the clustering
/// used before (a test compares the pop sequences). The child choice is computed, not branched
/// on: the MSEs of a frame's nodes make that branch unpredictable.
class NodeHeap {
 public:
  void clear() { key_.clear(), item_.clear(); }
  bool empty() const { return key_.empty(); }
  std::size_t size() const { return key_.size(); }
  NodeHeapItem top() const { return {key_.front(), item_.front().node, item_.front().version}; }

  void push(const NodeHeapItem& x) {
    key_.push_back(x.mse);
    item_.push_back({x.node, x.version});
    sift_up(static_cast<std::ptrdiff_t>(key_.size()) - 1, x.mse, {x.node, x.version});
  }

  void pop() {
    const double last_key = key_.back();
    const Payload last = item_.back();
    key_.pop_back(), item_.pop_back();
    const std::ptrdiff_t len = static_cast<std::ptrdiff_t>(key_.size());
    if (len == 0) return;
    double* k = key_.data();
    Payload* v = item_.data();
    std::ptrdiff_t hole = 0, child = 0;
    while (child < (len - 1) / 2) {  // both children exist
      child = 2 * (child + 1);
      child -= k[child] > k[child - 1];
      k[hole] = k[child], v[hole] = v[child];
      hole = child;
    }
    if ((len & 1) == 0 && child == (len - 2) / 2) {  // a last parent with a left child only
      child = 2 * (child + 1);
      k[hole] = k[child - 1], v[hole] = v[child - 1];
      hole = child - 1;
    }
    sift_up(hole, last_key, last);
  }

 private:
  struct Payload {
    int node, version;
  };

  void sift_up(std::ptrdiff_t hole, double key, Payload x) {
    double* k = key_.data();
    Payload* v = item_.data();
    std::ptrdiff_t parent = (hole - 1) / 2;
    while (hole > 0 && k[parent] > key) {
      k[hole] = k[parent], v[hole] = v[parent];
      hole = parent;
      parent = (hole - 1) / 2;
    }
    k[hole] = key, v[hole] = x;
  }

  // The MSEs apart from the rest: the sift's chain of dependent loads reads only these, half the
  // bytes of whole items (more of them in the nearest cache).
  std::vector<double> key_;
  std::vector<Payload> item_;
};

}  // namespace pgdvio
