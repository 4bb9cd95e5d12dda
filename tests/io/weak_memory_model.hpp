// SPDX-License-Identifier: Apache-2.0
#pragma once
// A small stateless model checker for two-thread lock-free code (after CHESS and CDSChecker).
//
// ModelAtomic<U> stands in for std::atomic<U>. Each test thread runs on its own std::thread, but
// only one runs at a time: every atomic operation is a point where the checker may switch
// threads, and explore() replays the body once per schedule until every schedule within the
// preemption bound has run (depth-first over the recorded choices).
//
// Memory is weak, not sequentially consistent: each atomic keeps its whole modification order,
// and a load may return any store the thread is not already past — its "view" holds, per atomic,
// the oldest store it may still read. A store, a release, or an acquire moves views as C++20's
// release/acquire rules say: an acquire load that reads a release store (or an RMW in its release
// sequence) takes over the storer's view. A successful read-modify-write reads the latest store.
// So a relaxed load can pair a new value of one atomic with an old value of another, which is
// what an ARM core may do. seq_cst is treated as acq_rel (the code under test does not use it).
// Not modelled: spurious compare_exchange_weak failures, fences, non-atomic data races.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace torsion::test::wmm {

inline constexpr std::size_t kMaxLocations = 8;
using View = std::array<std::uint32_t, kMaxLocations>;  // per atomic: oldest readable store

struct Message {
  std::uint64_t value = 0;
  View view{};  // what an acquire that reads this store learns
};

class Model {
 public:
  // Runs `execution` once per schedule. It must build fresh objects, call run() once, check its
  // invariants and return an empty string, or a description of what went wrong (exploration
  // stops there). Returns the number of executions, or throws std::runtime_error on a violation.
  std::uint64_t explore(int preemption_bound, const std::function<std::string(Model&)>& execution);

  // Runs the two threads of one execution to completion under the checker's scheduler.
  void run(const std::function<void()>& thread0, const std::function<void()>& thread1);

  // ---- for ModelAtomic ----
  std::size_t new_location(std::uint64_t initial);
  std::uint64_t load(std::size_t loc, std::memory_order mo);
  void store(std::size_t loc, std::uint64_t v, std::memory_order mo);
  // Strong and weak alike (no spurious failure). On failure `expected` receives the value read.
  bool compare_exchange(std::size_t loc, std::uint64_t& expected, std::uint64_t desired, std::memory_order success,
                        std::memory_order failure);

  static Model* current() noexcept { return current_; }

 private:
  static constexpr int kNoThread = -1;

  int choose(int options);  // next choice of this execution's schedule, in [0, options)
  void schedule_point();    // before every atomic operation of a test thread
  void hand_over(int from, int to);
  void thread_main(int tid, const std::function<void()>& body);
  void finish_thread(int tid);
  Message& read_message(std::size_t loc, std::size_t index, std::memory_order mo);
  std::size_t append(std::size_t loc, std::uint64_t v, std::memory_order mo, const View* release_seq);

  static inline Model* current_ = nullptr;
  static inline thread_local int tid_ = kNoThread;

  // Schedule being replayed and extended: (choice taken, options) per choice point.
  std::vector<std::pair<int, int>> trail_;
  std::size_t position_ = 0;
  int preemption_bound_ = 0;
  int preemptions_ = 0;

  std::vector<std::vector<Message>> history_;  // per location, in modification order
  std::array<View, 2> views_{};
  std::array<bool, 2> finished_{};

  std::mutex mutex_;
  std::condition_variable turn_;
  int running_ = kNoThread;
};

// Drop-in for std::atomic<U> (U an integer up to 64 bits) in code templated on its atomic type.
template <class U>
class ModelAtomic {
 public:
  explicit ModelAtomic(U initial = U{}) : loc_(Model::current()->new_location(static_cast<std::uint64_t>(initial))) {}
  ModelAtomic(const ModelAtomic&) = delete;
  ModelAtomic& operator=(const ModelAtomic&) = delete;

  U load(std::memory_order mo = std::memory_order_seq_cst) const {
    return static_cast<U>(Model::current()->load(loc_, mo));
  }
  void store(U v, std::memory_order mo = std::memory_order_seq_cst) {
    Model::current()->store(loc_, static_cast<std::uint64_t>(v), mo);
  }
  bool compare_exchange_strong(U& expected, U desired, std::memory_order success, std::memory_order failure) {
    std::uint64_t e = static_cast<std::uint64_t>(expected);
    const bool ok = Model::current()->compare_exchange(loc_, e, static_cast<std::uint64_t>(desired), success, failure);
    expected = static_cast<U>(e);
    return ok;
  }
  bool compare_exchange_weak(U& expected, U desired, std::memory_order success, std::memory_order failure) {
    return compare_exchange_strong(expected, desired, success, failure);
  }

 private:
  std::size_t loc_;
};

}  // namespace torsion::test::wmm
