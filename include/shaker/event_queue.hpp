#pragma once
// One pending event per sphere, ordered by time in an indexed binary min-heap: the sphere's
// slot is updated in place when its event is re-predicted, so no stale copies accumulate.
#include <cstdint>
#include <vector>

namespace shaker {

class EventQueue {
 public:
  void reset(std::size_t n) {
    time_.assign(n, 0.0);
    heap_.resize(n);
    slot_.resize(n);
    for (std::size_t i = 0; i < n; ++i) heap_[i] = slot_[i] = static_cast<std::uint32_t>(i);
  }
  // Sets every time at once and heapifies in O(n).
  void build(const std::vector<double>& times) {
    time_ = times;
    for (std::size_t k = heap_.size() / 2; k-- > 0;) sift_down(k);
  }
  std::uint32_t top() const { return heap_[0]; }
  double top_time() const { return time_[heap_[0]]; }
  double time(std::uint32_t i) const { return time_[i]; }
  void update(std::uint32_t i, double t) {
    const double old = time_[i];
    time_[i] = t;
    if (t < old) sift_up(slot_[i]);
    else sift_down(slot_[i]);
  }

 private:
  bool less(std::uint32_t a, std::uint32_t b) const {
    return time_[a] < time_[b] || (time_[a] == time_[b] && a < b);
  }
  void place(std::size_t k, std::uint32_t i) {
    heap_[k] = i;
    slot_[i] = static_cast<std::uint32_t>(k);
  }
  void sift_up(std::size_t k) {
    const std::uint32_t i = heap_[k];
    while (k > 0) {
      const std::size_t parent = (k - 1) / 2;
      if (!less(i, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, i);
  }
  void sift_down(std::size_t k) {
    const std::uint32_t i = heap_[k];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
      if (!less(heap_[child], i)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, i);
  }

  std::vector<double> time_;
  std::vector<std::uint32_t> heap_;  // heap order -> sphere
  std::vector<std::uint32_t> slot_;  // sphere -> heap position
};

}  // namespace shaker
