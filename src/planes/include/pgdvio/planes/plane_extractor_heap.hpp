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

/// A binary min-heap on `mse` in one vector kept from frame to frame. Which of several items of
/// equal MSE comes out first decides the clustering (the nodes that merge first), so the order of
/// pops is fixed by the algorithm here and not left to a library: an item is pushed by moving it
/// up past every parent of larger MSE; a pop moves the hole at the root down to a leaf, always into
/// the child of smaller MSE (the right one when they are equal), and the last item up from there.
/// That is the sift of libstdc++'s std::priority_queue with std::greater, which the clustering
/// used before (a test compares the pop sequences). The child choice is computed, not branched
/// on: the MSEs of a frame's nodes make that branch unpredictable.
class NodeHeap {
 public:
  void clear() { v_.clear(); }
  bool empty() const { return v_.empty(); }
  std::size_t size() const { return v_.size(); }
  const NodeHeapItem& top() const { return v_.front(); }

  void push(const NodeHeapItem& x) {
    v_.push_back(x);
    sift_up(static_cast<std::ptrdiff_t>(v_.size()) - 1, x);
  }

  void pop() {
    const NodeHeapItem last = v_.back();
    v_.pop_back();
    const std::ptrdiff_t len = static_cast<std::ptrdiff_t>(v_.size());
    if (len == 0) return;
    NodeHeapItem* h = v_.data();
    std::ptrdiff_t hole = 0, child = 0;
    while (child < (len - 1) / 2) {  // both children exist
      child = 2 * (child + 1);
      child -= h[child].mse > h[child - 1].mse;
      h[hole] = h[child];
      hole = child;
    }
    if ((len & 1) == 0 && child == (len - 2) / 2) {  // a last parent with a left child only
      child = 2 * (child + 1);
      h[hole] = h[child - 1];
      hole = child - 1;
    }
    sift_up(hole, last);
  }

 private:
  void sift_up(std::ptrdiff_t hole, const NodeHeapItem& x) {
    NodeHeapItem* h = v_.data();
    std::ptrdiff_t parent = (hole - 1) / 2;
    while (hole > 0 && h[parent].mse > x.mse) {
      h[hole] = h[parent];
      hole = parent;
      parent = (hole - 1) / 2;
    }
    h[hole] = x;
  }

  std::vector<NodeHeapItem> v_;
};

}  // namespace pgdvio
