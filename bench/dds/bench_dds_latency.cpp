// SPDX-License-Identifier: Apache-2.0
// FaultIndicators latency, writer → reader, on the loopback profile, with the daemon's QoS.
//
// BM_IndicatorLatency_CrossProcess: the reader is another process (forked before any DDS entity
// exists, with its own domain instance), so samples go through the loopback UDP stack as they do
// between torsiond and a dashboard. The child echoes each sample back on a second partition; the
// one-way latency is half the round trip (same host, same clock). Reported: p50/p99/max in µs.
// BM_IndicatorLatency_InProcess: writer and reader in one process (Cyclone's local delivery).
//
// The end-to-end figure (last sample of a window → indicator at a subscriber) is measured on a
// running torsiond with `torsion-sub --stats --count N` (window_end_ns → received_ns).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "daemon/dds/entity.hpp"
#include "daemon/dds/topics.hpp"

namespace {

namespace dds = torsion::daemon::dds;
using Clock = std::chrono::steady_clock;

dds::DdsConfig bench_config() {
  dds::DdsConfig c;
  c.domain_id = 200 + static_cast<std::uint32_t>(getpid() % 30);
  c.partition = "bench-" + std::to_string(getpid());
  return c;
}

// A full indicator sample (6 families), as the publisher writes it.
struct Sample {
  Sample() {
    dds::set_string(s.channel, "carrier");
    for (auto& f : families) f = {torsion_topics_FAMILY_INNER_RACE, true, 2.0, 2.05, 8.0, 8.2, 15.0, 1.0, 6, 5};
    s.families = {6, 6, families, false};
    s.kurtosis_med = 18.0;
    s.diagnosis = torsion_topics_DIAGNOSIS_INNER_RACE;
  }
  dds::FaultIndicators s{};
  torsion_topics_FamilyIndicator families[6];
};

struct Endpoint {
  Endpoint(const dds::Domain& domain, const dds::DdsConfig& config, const std::string& out_partition,
           const std::string& in_partition)
      : participant(domain),
        topic(dds::make_topic<dds::FaultIndicators>(participant, config)),
        publisher(dds::make_publisher(participant, out_partition)),
        subscriber(dds::make_subscriber(participant, in_partition)),
        writer(publisher.handle(), topic, dds::topic_qos(dds::TopicKind::kIndicators, config)),
        reader(subscriber.handle(), topic, dds::topic_qos(dds::TopicKind::kIndicators, config)),
        waitset(participant) {
    waitset.attach_data(reader);
  }
  // Waits for one sample; returns its window_index or -1 on timeout.
  long long receive(std::chrono::milliseconds timeout) {
    long long index = -1;
    const auto deadline = Clock::now() + timeout;
    while (index < 0 && Clock::now() < deadline) {
      (void)waitset.wait(std::chrono::milliseconds(100));
      (void)reader.take_each<dds::FaultIndicators>([&](const dds::FaultIndicators& s, const dds_sample_info_t&) {
        index = static_cast<long long>(s.window_index);
      });
    }
    return index;
  }
  dds::Participant participant;
  dds::Topic topic;
  dds::Entity publisher;
  dds::Entity subscriber;
  dds::Writer writer;
  dds::Reader reader;
  dds::WaitSet waitset;
};

void report(benchmark::State& state, std::vector<double>& one_way_us) {
  if (one_way_us.empty()) return;
  std::sort(one_way_us.begin(), one_way_us.end());
  auto pct = [&](double p) { return one_way_us[static_cast<std::size_t>(p * static_cast<double>(one_way_us.size() - 1))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = one_way_us.back();
}

// The echo side, in the child process.
[[noreturn]] void echo_child(const dds::DdsConfig& config) {
  try {
    dds::Domain domain(config);
    Endpoint e(domain, config, config.partition + "-echo", config.partition);
    Sample sample;
    while (true) {
      const long long index = e.receive(std::chrono::milliseconds(10000));
      if (index < 0) _exit(0);  // the parent is gone
      sample.s.window_index = static_cast<std::uint64_t>(index);
      (void)e.writer.write(&sample.s);
    }
  } catch (...) {
    _exit(1);
  }
}

void BM_IndicatorLatency_CrossProcess(benchmark::State& state) {
  const dds::DdsConfig config = bench_config();
  const pid_t child = fork();
  if (child == 0) echo_child(config);
  {
    dds::Domain domain(config);
    Endpoint e(domain, config, config.partition, config.partition + "-echo");
    if (!e.writer.wait_for_readers(1, std::chrono::seconds(10)) || !e.reader.wait_for_writers(1, std::chrono::seconds(10))) {
      state.SkipWithError("echo process did not match");
    } else {
      Sample sample;
      std::vector<double> one_way_us;
      std::uint64_t index = 0;
      for (auto _ : state) {
        sample.s.window_index = ++index;
        const auto t0 = Clock::now();
        if (!e.writer.write(&sample.s)) { state.SkipWithError("write failed"); break; }
        long long got = -1;
        do { got = e.receive(std::chrono::milliseconds(2000)); } while (got >= 0 && got != static_cast<long long>(index));
        if (got < 0) { state.SkipWithError("echo timed out"); break; }
        const double rtt_s = std::chrono::duration<double>(Clock::now() - t0).count();
        state.SetIterationTime(rtt_s / 2.0);
        one_way_us.push_back(rtt_s / 2.0 * 1e6);
      }
      report(state, one_way_us);
    }
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
}
BENCHMARK(BM_IndicatorLatency_CrossProcess)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

void BM_IndicatorLatency_InProcess(benchmark::State& state) {
  const dds::DdsConfig config = bench_config();
  dds::Domain domain(config);
  dds::Participant participant(domain);
  dds::Topic topic = dds::make_topic<dds::FaultIndicators>(participant, config);
  dds::Entity pub = dds::make_publisher(participant, config.partition);
  dds::Writer writer(pub.handle(), topic, dds::topic_qos(dds::TopicKind::kIndicators, config));
  dds::Participant participant2(domain);
  dds::Topic topic2 = dds::make_topic<dds::FaultIndicators>(participant2, config);
  dds::Entity sub = dds::make_subscriber(participant2, config.partition);
  dds::Reader reader(sub.handle(), topic2, dds::topic_qos(dds::TopicKind::kIndicators, config));
  dds::WaitSet ws(participant2);
  ws.attach_data(reader);
  if (!writer.wait_for_readers(1, std::chrono::seconds(10))) {
    state.SkipWithError("no match");
    return;
  }
  Sample sample;
  std::vector<double> one_way_us;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    (void)writer.write(&sample.s);
    int n = 0;
    while (n == 0) {
      (void)ws.wait(std::chrono::milliseconds(1000));
      n = reader.take_each<dds::FaultIndicators>([](const dds::FaultIndicators&, const dds_sample_info_t&) {});
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    state.SetIterationTime(s);
    one_way_us.push_back(s * 1e6);
  }
  report(state, one_way_us);
}
BENCHMARK(BM_IndicatorLatency_InProcess)->UseManualTime()->Iterations(2000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
