// SPDX-License-Identifier: Apache-2.0
// CAN decode + ring push (target >= 1 M frames/s per core), window scheduling, ring throughput.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "io/can_codec.hpp"
#include "io/counter_record.hpp"
#include "io/sample.hpp"
#include "io/spsc_ring.hpp"
#include "io/window_scheduler.hpp"

using namespace torsion::io;

namespace {

CanMapping mapping() {
  CanMapping m;
  CanChannelMap classic;
  classic.can_id = 0x120;
  CanChannelMap fd = classic;
  fd.can_id = 0x121;
  fd.channel = 1;
  fd.fd = true;
  m.channels = {classic, fd};
  return m;
}

// The paper's stream: ~3650 ticks per edge with ±1 tick quantisation and a slow fluctuation.
std::vector<CanFrame> frames_for(const CanChannelMap& map, std::size_t edges) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> q(0, 1);
  CanTickEncoder enc(map);
  std::vector<CanFrame> out;
  CanFrame f;
  for (std::size_t i = 0; i < edges; ++i) {
    const auto t = static_cast<std::uint32_t>(3650 + static_cast<int>(5 * std::sin(0.01 * static_cast<double>(i))) + q(rng));
    if (enc.push(t, f)) out.push_back(f);
  }
  return out;
}

// Decode a stream of frames and push every sample into a ring, as the SocketCAN source's thread
// does; the ring is drained in the same thread every 256 frames (the consumer's cost is not
// part of the figure, but its cache traffic is).
void decode_and_push(benchmark::State& state, bool fd) {
  const CanMapping m = mapping();
  const auto frames = frames_for(m.channels[fd ? 1 : 0], 400'000);
  SpscRing<Sample> ring(1 << 16, OverrunPolicy::drop_oldest);
  std::vector<Sample> out(kCanMaxSamplesPerFrame), drain(4096);
  std::uint64_t n = 0, samples = 0;
  for (auto _ : state) {
    CanDecoder dec(m);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const CanDecodeResult r = dec.decode(frames[i], static_cast<std::int64_t>(i), out);
      for (std::size_t j = 0; j < r.count; ++j) (void)ring.push(out[j]);
      samples += r.count;
      if ((i & 255) == 255)
        while (ring.pop_n(drain) > 0) {
        }
    }
    n += frames.size();
    benchmark::DoNotOptimize(dec.stats().frames_ok);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}

void BM_CanClassicDecodeRingPush(benchmark::State& state) { decode_and_push(state, false); }
void BM_CanFdDecodeRingPush(benchmark::State& state) { decode_and_push(state, true); }

void BM_CanClassicEncode(benchmark::State& state) {
  const CanMapping m = mapping();
  std::uint64_t edges = 0;
  CanFrame f;
  for (auto _ : state) {
    CanTickEncoder enc(m.channels[0]);
    for (std::uint32_t i = 0; i < 100'000; ++i) benchmark::DoNotOptimize(enc.push(3650 + (i & 3), f));
    edges += 100'000;
  }
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsRate);
}

void BM_RingPushPopSameThread(benchmark::State& state) {
  SpscRing<Sample> ring(1024, OverrunPolicy::drop_newest);
  Sample s, out;
  std::uint64_t n = 0;
  for (auto _ : state) {
    for (int i = 0; i < 512; ++i) {
      s.index = n + static_cast<std::uint64_t>(i);
      (void)ring.push(s);
    }
    for (int i = 0; i < 512; ++i) benchmark::DoNotOptimize(ring.try_pop(out));
    n += 512;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
}

// Producer and consumer on two threads (the machine has 2 cores shared with other work).
void BM_RingTwoThreads(benchmark::State& state) {
  const auto policy = state.range(0) == 0 ? OverrunPolicy::drop_newest : OverrunPolicy::drop_oldest;
  const std::uint64_t per_iter = 1'000'000;
  std::uint64_t total = 0, dropped = 0;
  for (auto _ : state) {
    SpscRing<Sample> ring(1 << 14, policy);
    std::atomic<bool> done{false};
    std::thread consumer([&] {
      std::vector<Sample> batch(256);
      for (;;) {
        const bool fin = done.load(std::memory_order_acquire);
        const std::size_t n = ring.pop_n(batch);
        if (n == 0) {
          if (fin) break;
          std::this_thread::yield();
        }
      }
    });
    Sample s;
    for (std::uint64_t i = 0; i < per_iter; ++i) {
      s.index = i;
      if (policy == OverrunPolicy::drop_newest) {
        while (ring.push(s) == PushResult::dropped) std::this_thread::yield();
      } else {
        (void)ring.push(s);
      }
    }
    done.store(true, std::memory_order_release);
    consumer.join();
    total += per_iter;
    dropped += ring.stats().dropped_oldest + ring.stats().dropped_newest;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
  state.counters["dropped_fraction"] = static_cast<double>(dropped) / static_cast<double>(total);
}

void BM_WindowScheduler(benchmark::State& state) {
  WindowScheduler ws({65536, 32768, WindowUnit::samples, GapPolicy::flag});
  Sample s;
  std::uint64_t n = 0, windows = 0;
  for (auto _ : state) {
    for (int i = 0; i < 65536; ++i) {
      s.index = n++;
      s.value = static_cast<double>(i);
      if (ws.push(s)) windows += ws.window().values.size() > 0;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  benchmark::DoNotOptimize(windows);
}

void BM_CounterRecordDecode(benchmark::State& state) {
  std::vector<std::uint8_t> bytes(kCounterHeaderSize);
  encode_counter_header({}, std::span<std::uint8_t, kCounterHeaderSize>(bytes.data(), kCounterHeaderSize));
  for (std::uint32_t i = 0; i < 100'000; ++i) {
    std::uint8_t rec[kCounterRecordSize];
    encode_counter_record({CounterKind::ticks, 0, i, 3650, 0}, std::span<std::uint8_t, kCounterRecordSize>(rec, 16));
    bytes.insert(bytes.end(), rec, rec + 16);
  }
  std::uint64_t records = 0;
  for (auto _ : state) {
    CounterStreamDecoder dec;
    for (std::size_t pos = 0; pos < bytes.size(); pos += 4096)
      dec.feed(std::span<const std::uint8_t>(bytes.data() + pos, std::min<std::size_t>(4096, bytes.size() - pos)),
               [&](const CounterRecord& r) { records += r.value != 0; });
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(records));
}

}  // namespace

BENCHMARK(BM_CanClassicDecodeRingPush)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CanFdDecodeRingPush)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CanClassicEncode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RingPushPopSameThread);
BENCHMARK(BM_RingTwoThreads)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WindowScheduler)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CounterRecordDecode)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
