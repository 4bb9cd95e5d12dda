// SPDX-License-Identifier: Apache-2.0
// history_crash_writer STATE_DIR FIRST: writes windows FIRST, FIRST+1, ... through the real
// HistoryWriter thread as fast as it commits them, and prints each window index on stdout once
// it is committed, until killed. test_history_crash kills it with SIGKILL.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "daemon/history/history_writer.hpp"
#include "history_test_util.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: history_crash_writer STATE_DIR FIRST\n");
    return 2;
  }
  using namespace torsion::daemon::history;
  WriterOptions opt;
  opt.idle_sleep = std::chrono::milliseconds(1);
  HistoryWriter w(argv[1], {}, {"carrier"}, opt);
  w.start();
  const std::uint64_t first = std::strtoull(argv[2], nullptr, 10);
  constexpr std::int64_t kT0 = 1'798'761'600 * torsion::test::kSecondNs;
  for (std::uint64_t i = first;; ++i) {
    const std::uint64_t target = w.committed() + 1;
    while (!w.push(0, torsion::test::history_row(0, kT0 + static_cast<std::int64_t>(i) * 1'500'000'000, i, 1.0)))
      std::this_thread::yield();
    while (w.committed() < target) std::this_thread::yield();
    std::printf("%llu\n", static_cast<unsigned long long>(i));
    std::fflush(stdout);
  }
}
