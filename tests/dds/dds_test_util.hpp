// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared helpers of the DDS tests: every test gets its own domain id and partition (derived from
// the test name and the process id) and the embedded loopback profile, so tests running in
// parallel, or beside a live daemon, never see each other's samples.

#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/dds/dds_config.hpp"
#include "daemon/dds/topics.hpp"

namespace torsion::daemon::dds::test {

inline DdsConfig unique_config() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  DdsConfig config;
  // Domains 100..199 are left to tests; the daemon and the demo default to 0.
  config.domain_id = 100 + static_cast<std::uint32_t>((std::hash<std::string>{}(name) + getpid()) % 100);
  config.partition = "test-" + std::to_string(getpid()) + "-" + name;
  config.network = "loopback";
  return config;
}

// Polls until pred() or the timeout; true when pred() held.
template <class Pred>
bool eventually(Pred&& pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

// A FaultIndicators sample with recognisable values derived from the window index; `families`
// must outlive the sample (the sequence points into it).
inline void fill_indicators(FaultIndicators& s, std::string_view channel, std::uint64_t window,
                            torsion_topics_FamilyIndicator (&families)[2]) {
  s = FaultIndicators{};
  set_string(s.channel, channel);
  s.window_index = window;
  s.window_start_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(window) * 1'000'000;
  s.window_end_ns = s.window_start_ns + 500'000;
  s.carrier_speed_hz = 0.5 + 0.001 * static_cast<double>(window);
  s.reference_speed_hz = s.carrier_speed_hz;
  s.rms = 0.25;
  s.crest_factor = 4.5;
  s.kurtosis_raw = 3.1;
  s.kurtosis_lp = 5.2;
  s.kurtosis_med = 12.5;
  s.band = {1200.0, 1600.0, 2400.0, 3200.0, 7.5};
  families[0] = {torsion_topics_FAMILY_INNER_RACE, true, 41.0, 41.2, 82.0, 82.4, 14.0, 0.0, 5, 4};
  families[1] = {torsion_topics_FAMILY_OUTER_RACE, true, 27.0, 0.0, 54.0, 0.0, 1.0, 0.5, 5, 0};
  s.families._buffer = families;
  s.families._length = 2;
  s.families._maximum = 2;
  s.families._release = false;
  s.diagnosis = torsion_topics_DIAGNOSIS_INNER_RACE;
  s.confidence = 0.875;
  s.health = torsion_topics_DIAGNOSIS_HEALTHY;
  s.quality_flags = torsion_topics_QUALITY_GAP | torsion_topics_QUALITY_WINDOW_GAP;
  s.gap_samples = 12;
}

}  // namespace torsion::daemon::dds::test
