#include "sim/core/event_queue.h"

#include <stdexcept>

namespace mtp {

namespace {
constexpr std::uint64_t kSequenceBits = 56;
constexpr std::uint64_t kSequenceMask = (std::uint64_t{1} << kSequenceBits) - 1;

}  // namespace

EventId EventQueue::schedule(TimePoint t, Phase phase, EventFn fn) {
  if (t < now_) throw std::logic_error("mtpsim: event scheduled at " + to_string(t) + ", before now " + to_string(now_));
  if (!fn) throw std::invalid_argument("mtpsim: event scheduled without a callback");
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[slot];
  s.fn = std::move(fn);
  s.live = true;
  s.sequence = next_sequence_++ & kSequenceMask;
  const std::uint64_t order = (std::uint64_t{phase} << kSequenceBits) | s.sequence;
  const Entry e{t.ns_since_origin(), order, slot};
  if (root_vacant_) {
    root_vacant_ = false;
    sift_down_from_root(e);
  } else {
    push(e);
  }
  ++live_;
  return EventId{s.sequence, slot};
}

bool EventQueue::is_pending(EventId id) const {
  return id.sequence != 0 && id.slot < slots_.size() && slots_[id.slot].live &&
         slots_[id.slot].sequence == id.sequence;
}

bool EventQueue::cancel(EventId id) {
  if (!is_pending(id)) return false;
  Slot& s = slots_[id.slot];
  s.fn.reset();
  s.live = false;  // the heap entry is dropped when it surfaces
  free_slots_.push_back(id.slot);
  --live_;
  return true;
}

void EventQueue::push(const Entry& e) {
  std::size_t hole = heap_.size();
  heap_.push_back(e);
  while (hole > 0) {
    const std::size_t parent = (hole - 1) / 2;
    if (!before(e, heap_[parent])) break;
    heap_[hole] = heap_[parent];
    hole = parent;
  }
  heap_[hole] = e;
}

void EventQueue::sift_down_from_root(Entry e) {
  const std::size_t n = heap_.size();
  std::size_t hole = 0;
  for (;;) {
    std::size_t child = 2 * hole + 1;
    if (child >= n) break;
    if (child + 1 < n && before(heap_[child + 1], heap_[child])) ++child;
    if (!before(heap_[child], e)) break;
    heap_[hole] = heap_[child];
    hole = child;
  }
  heap_[hole] = e;
}

void EventQueue::pop_root() {
  const Entry last = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) sift_down_from_root(last);
}

void EventQueue::settle_root() {
  if (root_vacant_) {
    root_vacant_ = false;
    pop_root();
  }
}

void EventQueue::pop_dead() {
  settle_root();
  while (!heap_.empty()) {
    const Entry& top = heap_.front();
    const Slot& s = slots_[top.slot];
    if (s.live && s.sequence == (top.order & kSequenceMask)) return;
    pop_root();
  }
}

void EventQueue::run_top() {
  const Entry top = heap_.front();
  Slot& s = slots_[top.slot];
  EventFn fn = std::move(s.fn);
  s.live = false;
  free_slots_.push_back(top.slot);
  --live_;
  now_ = TimePoint::from_ns(top.time_ns);
  ++executed_;
  root_vacant_ = true;
  fn();
  settle_root();
}

TimePoint EventQueue::next_time() {
  pop_dead();
  return heap_.empty() ? TimePoint::max() : TimePoint::from_ns(heap_.front().time_ns);
}

bool EventQueue::step() {
  pop_dead();
  if (heap_.empty()) return false;
  run_top();
  return true;
}

void EventQueue::run_until(TimePoint t) {
  stop_requested_ = false;
  while (!stop_requested_) {
    pop_dead();
    if (heap_.empty() || heap_.front().time_ns > t.ns_since_origin()) break;
    run_top();
  }
  if (!stop_requested_ && t > now_) now_ = t;
}

void EventQueue::run() {
  stop_requested_ = false;
  while (!stop_requested_ && step()) {
  }
}

}  // namespace mtp
