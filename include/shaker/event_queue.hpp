#pragma once
// One pending event per sphere, ordered by time in an indexed 4-ary min-heap. Each heap entry
// carries its time, so sifting reads one contiguous array; a sphere's slot is updated in place
// when its event is re-predicted, so no stale copies accumulate.
#include <cstdint>
#include <limits>
#include <vector>

namespace shaker {

class EventQueue {
 public:
  void reset(std::size_t n) {
    heap_.resize(n);
    slot_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      heap_[i] = {std::numeric_limits<double>::infinity(), static_cast<std::uint32_t>(i)};
      slot_[i] = static_cast<std::uint32_t>(i);
    }
  }
  std::uint32_t top() const { return heap_[0].id; }
  double top_time() const { return heap_[0].time; }
  double time(std::uint32_t i) const { return heap_[slot_[i]].time; }
  // Checkpoints: the heap as it stands (times and ids in heap order), and back; import
  // refuses anything that is not a heap over every id exactly once.
  void export_to(std::vector<double>& times, std::vector<std::uint32_t>& ids) const {
    times.clear();
    ids.clear();
    for (const Entry& e : heap_) {
      times.push_back(e.time);
      ids.push_back(e.id);
    }
  }
  bool import_from(const std::vector<double>& times, const std::vector<std::uint32_t>& ids) {
    const std::size_t n = ids.size();
    if (times.size() != n) return false;
    std::vector<std::uint32_t> slot(n, static_cast<std::uint32_t>(n));
    std::vector<Entry> heap(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (ids[k] >= n || slot[ids[k]] != n || times[k] != times[k]) return false;  // out of range, twice, NaN
      slot[ids[k]] = static_cast<std::uint32_t>(k);
      heap[k] = {times[k], ids[k]};
      if (k > 0 && less(heap[k], heap[(k - 1) / kArity])) return false;
    }
    heap_.swap(heap);
    slot_.swap(slot);
    return true;
  }
  void update(std::uint32_t i, double t) {
    const std::size_t k = slot_[i];
    const double old = heap_[k].time;
    heap_[k].time = t;
    if (t < old) sift_up(k);
    else sift_down(k);
  }

 private:
  static constexpr std::size_t kArity = 4;
  struct Entry {
    double time;
    std::uint32_t id;
  };
  // Ties go to the lower id, so the order of events never depends on the heap's history.
  static bool less(const Entry& a, const Entry& b) { return a.time < b.time || (a.time == b.time && a.id < b.id); }
  void place(std::size_t k, const Entry& e) {
    heap_[k] = e;
    slot_[e.id] = static_cast<std::uint32_t>(k);
  }
  void sift_up(std::size_t k) {
    const Entry e = heap_[k];
    while (k > 0) {
      const std::size_t parent = (k - 1) / kArity;
      if (!less(e, heap_[parent])) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, e);
  }
  void sift_down(std::size_t k) {
    const Entry e = heap_[k];
    const std::size_t n = heap_.size();
    for (;;) {
      const std::size_t first = kArity * k + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t last = std::min(first + kArity, n);
      for (std::size_t c = first + 1; c < last; ++c)
        if (less(heap_[c], heap_[best])) best = c;
      if (!less(heap_[best], e)) break;
      place(k, heap_[best]);
      k = best;
    }
    place(k, e);
  }

  std::vector<Entry> heap_;          // heap order
  std::vector<std::uint32_t> slot_;  // sphere -> heap position
};

}  // namespace shaker
