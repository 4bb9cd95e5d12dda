// SPDX-License-Identifier: Apache-2.0
#include "weak_memory_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace torsion::test::wmm {
namespace {

bool acquires(std::memory_order mo) noexcept {
  return mo == std::memory_order_acquire || mo == std::memory_order_acq_rel || mo == std::memory_order_seq_cst ||
         mo == std::memory_order_consume;
}

bool releases(std::memory_order mo) noexcept {
  return mo == std::memory_order_release || mo == std::memory_order_acq_rel || mo == std::memory_order_seq_cst;
}

void join_into(View& into, const View& from) noexcept {
  for (std::size_t i = 0; i < kMaxLocations; ++i) into[i] = std::max(into[i], from[i]);
}

std::string describe(const std::vector<std::pair<int, int>>& trail) {
  std::string s;
  for (const auto& [taken, options] : trail) s += std::to_string(taken) + "/" + std::to_string(options) + " ";
  return s;
}

}  // namespace

std::uint64_t Model::explore(int preemption_bound, const std::function<std::string(Model&)>& execution) {
  preemption_bound_ = preemption_bound;
  trail_.clear();
  std::uint64_t executions = 0;
  for (;;) {
    current_ = this;
    position_ = 0;
    preemptions_ = 0;
    history_.clear();
    const std::string problem = execution(*this);
    current_ = nullptr;
    ++executions;
    if (!problem.empty())
      throw std::runtime_error("execution " + std::to_string(executions) + " (choices " + describe(trail_) +
                               "): " + problem);
    trail_.resize(position_);
    // Depth first: advance the deepest choice that has an untried option.
    while (!trail_.empty() && trail_.back().first + 1 >= trail_.back().second) trail_.pop_back();
    if (trail_.empty()) return executions;
    ++trail_.back().first;
  }
}

int Model::choose(int options) {
  if (options <= 1) return 0;
  if (position_ < trail_.size()) {
    if (trail_[position_].second != options) throw std::logic_error("wmm: the execution is not deterministic");
    return trail_[position_++].first;
  }
  trail_.emplace_back(0, options);
  ++position_;
  return 0;
}

void Model::run(const std::function<void()>& thread0, const std::function<void()>& thread1) {
  // Whatever the setup stored happens before both threads.
  View start{};
  for (std::size_t l = 0; l < history_.size(); ++l) start[l] = static_cast<std::uint32_t>(history_[l].size() - 1);
  views_ = {start, start};
  finished_ = {false, false};
  running_ = kNoThread;
  std::thread t0([&] { thread_main(0, thread0); });
  std::thread t1([&] { thread_main(1, thread1); });
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    running_ = choose(2);
  }
  turn_.notify_all();
  t0.join();
  t1.join();
}

void Model::thread_main(int tid, const std::function<void()>& body) {
  tid_ = tid;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    turn_.wait(lock, [&] { return running_ == tid; });
  }
  body();
  finish_thread(tid);
  tid_ = kNoThread;
}

void Model::finish_thread(int tid) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished_[static_cast<std::size_t>(tid)] = true;
    const int other = 1 - tid;
    running_ = finished_[static_cast<std::size_t>(other)] ? kNoThread : other;
  }
  turn_.notify_all();
}

void Model::schedule_point() {
  const int me = tid_;
  if (me == kNoThread) return;
  const int other = 1 - me;
  if (finished_[static_cast<std::size_t>(other)] || preemptions_ >= preemption_bound_) return;
  if (choose(2) == 0) return;
  ++preemptions_;
  hand_over(me, other);
}

void Model::hand_over(int from, int to) {
  std::unique_lock<std::mutex> lock(mutex_);
  running_ = to;
  turn_.notify_all();
  turn_.wait(lock, [&] { return running_ == from; });
}

std::size_t Model::new_location(std::uint64_t initial) {
  if (history_.size() >= kMaxLocations) throw std::logic_error("wmm: more atomics than kMaxLocations");
  history_.push_back({Message{initial, View{}}});
  return history_.size() - 1;
}

Message& Model::read_message(std::size_t loc, std::size_t index, std::memory_order mo) {
  Message& m = history_[loc][index];
  if (tid_ != kNoThread) {
    View& v = views_[static_cast<std::size_t>(tid_)];
    v[loc] = std::max(v[loc], static_cast<std::uint32_t>(index));
    if (acquires(mo)) join_into(v, m.view);
  }
  return m;
}

std::size_t Model::append(std::size_t loc, std::uint64_t value, std::memory_order mo, const View* release_seq) {
  const std::size_t index = history_[loc].size();
  Message m{value, View{}};
  if (tid_ != kNoThread) {
    View& v = views_[static_cast<std::size_t>(tid_)];
    v[loc] = static_cast<std::uint32_t>(index);
    if (releases(mo)) m.view = v;
  }
  if (release_seq != nullptr) join_into(m.view, *release_seq);  // an RMW continues the release sequence
  m.view[loc] = static_cast<std::uint32_t>(index);
  history_[loc].push_back(m);
  return index;
}

std::uint64_t Model::load(std::size_t loc, std::memory_order mo) {
  schedule_point();
  const std::size_t latest = history_[loc].size() - 1;
  if (tid_ == kNoThread) return history_[loc][latest].value;
  const std::size_t oldest = views_[static_cast<std::size_t>(tid_)][loc];
  const std::size_t index = oldest + static_cast<std::size_t>(choose(static_cast<int>(latest - oldest + 1)));
  return read_message(loc, index, mo).value;
}

void Model::store(std::size_t loc, std::uint64_t v, std::memory_order mo) {
  schedule_point();
  (void)append(loc, v, mo, nullptr);
}

bool Model::compare_exchange(std::size_t loc, std::uint64_t& expected, std::uint64_t desired,
                             std::memory_order success, std::memory_order failure) {
  schedule_point();
  const std::size_t latest = history_[loc].size() - 1;
  // A failed exchange is a plain load and may read any store still visible whose value differs;
  // one that reads `expected` must read the latest store, and succeeds.
  std::vector<std::size_t> candidates;
  const std::size_t oldest = tid_ == kNoThread ? latest : views_[static_cast<std::size_t>(tid_)][loc];
  for (std::size_t i = oldest; i < latest; ++i)
    if (history_[loc][i].value != expected) candidates.push_back(i);
  candidates.push_back(latest);
  const std::size_t index = candidates[static_cast<std::size_t>(choose(static_cast<int>(candidates.size())))];
  if (history_[loc][index].value != expected) {
    expected = read_message(loc, index, failure).value;
    return false;
  }
  const View seq = read_message(loc, index, success).view;
  (void)append(loc, desired, success, &seq);
  return true;
}

}  // namespace torsion::test::wmm
