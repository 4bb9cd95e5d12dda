// SPDX-License-Identifier: Apache-2.0
// CAN wire format: round trips (classic and FD, ticks and IAS), loss detection, every reject reason.
#include "io/can_codec.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "can_test_util.hpp"

using namespace torsion::io;
using torsion::test::standard_mapping;

namespace {

// A realistic tick stream: a random walk around the paper's 3650 ticks per edge, with rare jumps
// that do not fit an i8 delta and one saturated count.
std::vector<std::uint32_t> tick_stream(std::size_t n, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> step(-6, 6), jump(0, 199);
  std::vector<std::uint32_t> v(n);
  int c = 3650;
  for (std::size_t i = 0; i < n; ++i) {
    c += step(rng);
    if (jump(rng) == 0) c += (jump(rng) % 2 ? 300 : -300);
    c = std::clamp(c, 100, 200000);
    v[i] = static_cast<std::uint32_t>(c);
  }
  if (n > 500) v[500] = 30'000'000;  // > 2^24: saturated (standstill)
  return v;
}

struct Decoded {
  std::vector<Sample> samples;
  std::vector<CanDecodeResult> results;
};

Decoded decode_all(CanDecoder& dec, const std::vector<CanFrame>& frames) {
  Decoded d;
  std::vector<Sample> buf(kCanMaxSamplesPerFrame);
  for (const CanFrame& f : frames) {
    const CanDecodeResult r = dec.decode(f, 42, buf);
    d.results.push_back(r);
    d.samples.insert(d.samples.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.count));
  }
  return d;
}

std::vector<CanFrame> encode_ticks(const CanChannelMap& map, const std::vector<std::uint32_t>& ticks,
                                   std::uint64_t seq0 = 0, std::uint32_t latch0 = 0) {
  CanTickEncoder enc(map, 0, seq0, latch0);
  std::vector<CanFrame> frames;
  CanFrame f;
  for (std::uint32_t t : ticks)
    if (enc.push(t, f)) frames.push_back(f);
  if (enc.flush(f)) frames.push_back(f);
  return frames;
}

}  // namespace

TEST(CanCodec, ClassicTickRoundTrip) {
  const CanMapping m = standard_mapping();
  const auto ticks = tick_stream(20000);
  const auto frames = encode_ticks(m.channels[0], ticks);
  for (const CanFrame& f : frames) {
    EXPECT_EQ(f.id, 0x120u);
    EXPECT_EQ(f.flags, 0u);
    EXPECT_LE(f.len, 8u);
  }
  // Batching: nearly 4 edges per classic frame on a smooth stream.
  EXPECT_LT(static_cast<double>(frames.size()), 20000 / 3.8);
  CanDecoder dec(m);
  const auto d = decode_all(dec, frames);
  ASSERT_EQ(d.samples.size(), ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const Sample& s = d.samples[i];
    EXPECT_EQ(s.index, i);  // 16-bit wire sequence extended past 65535 … (see the wrap test)
    EXPECT_EQ(s.channel, 0u);
    EXPECT_EQ(s.kind, SampleKind::tick_count);
    EXPECT_EQ(s.timestamp_ns, 42);
    if (i == 500) {
      EXPECT_EQ(s.value, static_cast<double>(kCanTickSaturated));
      EXPECT_TRUE(s.flags & kSampleSaturated);
    } else {
      ASSERT_EQ(s.value, static_cast<double>(ticks[i])) << i;
      EXPECT_EQ(s.flags, 0u);
    }
  }
  EXPECT_EQ(dec.stats().frames_ok, frames.size());
  EXPECT_EQ(dec.stats().rejected_total(), 0u);
  EXPECT_EQ(dec.stats().sequence_jumps, 0u);
}

TEST(CanCodec, ClassicSequenceWrapsPast16Bits) {
  const CanMapping m = standard_mapping();
  const std::vector<std::uint32_t> ticks(200000, 3650);
  const auto frames = encode_ticks(m.channels[0], ticks, 65000);
  CanDecoder dec(m);
  const auto d = decode_all(dec, frames);
  ASSERT_EQ(d.samples.size(), ticks.size());
  EXPECT_EQ(d.samples.front().index, 65000u);
  for (std::size_t i = 1; i < d.samples.size(); ++i) ASSERT_EQ(d.samples[i].index, d.samples[i - 1].index + 1);
  EXPECT_EQ(frames.size(), 50000u);  // exactly 4 edges per frame
}

TEST(CanCodec, FdTickRoundTripWithLatchAcrossCounterWrap) {
  const CanMapping m = standard_mapping();
  const auto ticks = tick_stream(20000, 2);
  const std::uint32_t latch0 = 0xFFFFFFFFu - 1'000'000u;  // the 32-bit counter wraps early on
  const auto frames = encode_ticks(m.channels[1], ticks, 7, latch0);
  for (const CanFrame& f : frames) {
    EXPECT_TRUE(f.flags & kCanFd);
    EXPECT_TRUE(can_fd_length_valid(f.len));
  }
  EXPECT_LT(static_cast<double>(frames.size()), 20000 / 30.0);  // tens of edges per FD frame
  CanDecoder dec(m);
  const auto d = decode_all(dec, frames);
  ASSERT_EQ(d.samples.size(), ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_EQ(d.samples[i].index, 7 + i);
    if (i != 500) {
      ASSERT_EQ(d.samples[i].value, static_cast<double>(ticks[i]));
    }
  }
  EXPECT_EQ(dec.stats().latch_mismatches, 0u);
  EXPECT_EQ(dec.stats().rejected_total(), 0u);
}

TEST(CanCodec, LostFramesAreCountedAndFlaggedAndFdKnowsTheElapsedTicks) {
  const CanMapping m = standard_mapping();
  for (int fd = 0; fd < 2; ++fd) {
    const std::vector<std::uint32_t> ticks(400, 3650);
    auto frames = encode_ticks(m.channels[fd], ticks);
    const std::size_t lost_k = fd ? 50 : 4;
    frames.erase(frames.begin() + 2);  // one frame lost on the bus
    CanDecoder dec(m);
    const auto d = decode_all(dec, frames);
    EXPECT_EQ(d.samples.size(), ticks.size() - lost_k);
    EXPECT_EQ(d.results[2].lost_samples, lost_k);
    EXPECT_EQ(d.results[2].gap_elapsed_ticks, fd ? lost_k * 3650 : 0u);
    const Sample& first_after = d.samples[2 * lost_k];
    EXPECT_EQ(first_after.index, 3 * lost_k);
    EXPECT_TRUE(first_after.flags & kSampleGapBefore);
    EXPECT_EQ(dec.stats().sequence_jumps, 1u);
    EXPECT_EQ(dec.stats().lost_samples, lost_k);
    EXPECT_EQ(dec.stats().latch_mismatches, 0u);
  }
}

TEST(CanCodec, EncoderSkipProducesADetectableGap) {
  const CanMapping m = standard_mapping();
  CanTickEncoder enc(m.channels[1]);
  std::vector<CanFrame> frames;
  CanFrame f;
  for (int i = 0; i < 10; ++i)
    if (enc.push(3650, f)) frames.push_back(f);
  if (enc.skip(5, 5 * 3650, f)) frames.push_back(f);
  for (int i = 0; i < 10; ++i)
    if (enc.push(3650, f)) frames.push_back(f);
  if (enc.flush(f)) frames.push_back(f);
  CanDecoder dec(m);
  const auto d = decode_all(dec, frames);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(d.results[1].lost_samples, 5u);
  EXPECT_EQ(d.results[1].gap_elapsed_ticks, 5u * 3650u);
  EXPECT_EQ(d.samples[10].index, 15u);
}

TEST(CanCodec, IasRoundTripsFloatAndScaledClassicAndFd) {
  CanMapping m = standard_mapping();
  std::vector<double> speed(1000);
  for (std::size_t i = 0; i < speed.size(); ++i) speed[i] = 27.5 + 0.8 * std::sin(0.01 * static_cast<double>(i));
  for (std::size_t slot : {2u, 3u}) {
    for (int fd = 0; fd < 2; ++fd) {
      CanChannelMap map = m.channels[slot];
      map.fd = fd != 0;
      CanMapping one;
      one.channels = {map};
      CanIasEncoder enc(map);
      std::vector<CanFrame> frames;
      CanFrame f;
      for (std::size_t i = 0; i < speed.size(); ++i)
        if (enc.push(100000 + i, speed[i], f)) frames.push_back(f);
      if (enc.flush(f)) frames.push_back(f);
      CanDecoder dec(one);
      const auto d = decode_all(dec, frames);
      ASSERT_EQ(d.samples.size(), speed.size()) << slot << fd;
      const double tol = map.payload == CanPayload::ias_f32 ? 27.5 * 1e-7 : map.scale_rad_s / 2 + 1e-12;
      // Classic carries the index mod 2^16, FD mod 2^32: the decoder extends from the first frame.
      EXPECT_EQ(d.samples[0].index, fd ? 100000u : 100000u % 65536u);
      for (std::size_t i = 0; i < speed.size(); ++i) {
        EXPECT_EQ(d.samples[i].index - d.samples[0].index, i);
        EXPECT_EQ(d.samples[i].kind, SampleKind::ias);
        ASSERT_NEAR(d.samples[i].value, speed[i], tol) << slot << fd << i;
      }
      EXPECT_EQ(dec.stats().rejected_total(), 0u);
    }
  }
}

TEST(CanCodec, ScaledIasClipsAndMarksInvalid) {
  CanMapping m = standard_mapping();
  CanMapping one;
  one.channels = {m.channels[3]};  // offset 27.5, 1 mrad/s per LSB: range ±32.767 rad/s
  CanIasEncoder enc(one.channels[0]);
  std::vector<CanFrame> frames;
  CanFrame f;
  const double values[] = {27.5, 100.0, std::numeric_limits<double>::quiet_NaN()};
  for (std::size_t i = 0; i < 3; ++i)
    if (enc.push(i, values[i], f)) frames.push_back(f);
  if (enc.flush(f)) frames.push_back(f);
  CanDecoder dec(one);
  const auto d = decode_all(dec, frames);
  ASSERT_EQ(d.samples.size(), 3u);
  EXPECT_EQ(d.samples[0].flags, 0u);
  EXPECT_TRUE(d.samples[1].flags & kSampleClipped);
  EXPECT_NEAR(d.samples[1].value, 27.5 + 32.767, 1e-9);
  EXPECT_TRUE(d.samples[2].flags & kSampleInvalid);
}

TEST(CanCodec, EachBadFrameIsCountedUnderItsReason) {
  const CanMapping m = standard_mapping();
  CanDecoder dec(m);
  std::vector<Sample> out(kCanMaxSamplesPerFrame);
  const auto good_classic = encode_ticks(m.channels[0], std::vector<std::uint32_t>(8, 3650));
  const auto good_fd = encode_ticks(m.channels[1], std::vector<std::uint32_t>(20, 3650));
  ASSERT_EQ(good_classic.size(), 2u);
  ASSERT_EQ(good_fd.size(), 1u);
  auto expect_reject = [&](const CanFrame& f, CanReject why) {
    const CanDecodeResult r = dec.decode(f, 0, out);
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.reason, why) << to_string(r.reason) << " instead of " << to_string(why);
    EXPECT_EQ(r.count, 0u);
  };
  CanFrame f = good_classic[0];
  f.id = 0x555;
  expect_reject(f, CanReject::unknown_id);
  f = good_classic[0];
  f.flags |= kCanExtended;  // same number, other id space
  expect_reject(f, CanReject::unknown_id);
  f = good_classic[0];
  f.flags |= kCanRtr;
  expect_reject(f, CanReject::not_data);
  f.flags = kCanError;
  expect_reject(f, CanReject::not_data);
  f = good_classic[0];
  f.len = 9;
  expect_reject(f, CanReject::bad_length);
  f.len = 4;
  expect_reject(f, CanReject::bad_length);
  f = good_fd[0];
  f.len = 13;  // not a CAN FD size
  expect_reject(f, CanReject::bad_length);
  f = good_fd[0];
  f.len = 64;  // k = 20 needs 34 bytes -> 48
  expect_reject(f, CanReject::bad_length);
  f = good_fd[0];
  f.data[6] = 1;
  expect_reject(f, CanReject::bad_header);
  f = good_fd[0];
  f.data[4] = 0;
  expect_reject(f, CanReject::bad_header);
  f = good_classic[0];
  f.data[2] = f.data[3] = f.data[4] = 0;  // n_1 = 0
  expect_reject(f, CanReject::impossible_count);
  f = good_classic[0];
  f.data[2] = 5;
  f.data[3] = f.data[4] = 0;  // n_1 = 5, then δ = 0, 0, 0: fine; make δ drive it to <= 0
  f.data[5] = static_cast<std::uint8_t>(-10);
  expect_reject(f, CanReject::impossible_count);
  // Nothing above touched the sequence state: the good frames decode without a gap.
  EXPECT_TRUE(dec.decode(good_classic[0], 0, out).accepted);
  EXPECT_TRUE(dec.decode(good_classic[1], 0, out).accepted);
  EXPECT_EQ(dec.stats().sequence_jumps, 0u);
  expect_reject(good_classic[0], CanReject::sequence_stale);  // replayed
  EXPECT_TRUE(dec.decode(good_fd[0], 0, out).accepted);
  expect_reject(good_fd[0], CanReject::sequence_stale);

  const CanDecodeStats& s = dec.stats();
  EXPECT_EQ(s.count(CanReject::unknown_id), 2u);
  EXPECT_EQ(s.count(CanReject::not_data), 2u);
  EXPECT_EQ(s.count(CanReject::bad_length), 4u);
  EXPECT_EQ(s.count(CanReject::bad_header), 2u);
  EXPECT_EQ(s.count(CanReject::impossible_count), 2u);
  EXPECT_EQ(s.count(CanReject::sequence_stale), 2u);
  EXPECT_EQ(s.frames_ok, 3u);
  dec.reset_sequences();
  EXPECT_TRUE(dec.decode(good_classic[0], 0, out).accepted);  // fresh start after reset
}

TEST(CanCodec, PapersEncoderFitsAClassicMegabitBus) {
  // 5000 lines x 4.39 rev/s (27.6 rad/s) = 21.9 k edges/s at 80 MHz: ~3650 ticks per edge with
  // quantisation and torsional fluctuation. One second of edges, encoded, at worst-case stuffing.
  const CanMapping m = standard_mapping();
  const double edges_per_s = 5000 * 27.6 / (2 * 3.14159265358979);
  std::vector<std::uint32_t> ticks(static_cast<std::size_t>(edges_per_s));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> frac(0, 1);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const double t = static_cast<double>(i) / edges_per_s;
    const double exact = 80e6 / edges_per_s * (1 + 0.002 * std::sin(2 * 3.14159265358979 * 433 * t));
    ticks[i] = static_cast<std::uint32_t>(exact + frac(rng));  // ±1 tick quantisation
  }
  const auto classic = encode_ticks(m.channels[0], ticks);
  unsigned long bits = 0;
  for (const CanFrame& f : classic) bits += torsion::test::classic_frame_bits_worst(f.len);
  EXPECT_LT(bits, 800'000ul) << classic.size() << " frames/s";  // < 80 % of 1 Mbit/s, worst case
  const auto fd = encode_ticks(m.channels[1], ticks);
  EXPECT_LT(fd.size(), ticks.size() / 45);
}

TEST(CanMappingParse, ReadsNumbersAndHexStrings) {
  const auto j = nlohmann::json::parse(R"({"channels": [
      {"id": "0x120", "channel": 0},
      {"id": 289, "channel": 1, "payload": "ias_f32", "fd": true, "brs": true},
      {"id": "0x18FF0010", "extended": true, "channel": 2, "payload": "ias_i16", "scale_rad_s": 0.0005}]})");
  torsion::config::Problems p;
  torsion::config::ObjectReader r(j, "/can", p);
  CanMapping m;
  parse_can_mapping(r, m);
  ASSERT_TRUE(p.empty()) << p.format("t");
  ASSERT_EQ(m.channels.size(), 3u);
  EXPECT_EQ(m.channels[0].can_id, 0x120u);
  EXPECT_EQ(m.channels[1].can_id, 289u);
  EXPECT_TRUE(m.channels[1].brs);
  EXPECT_EQ(m.channels[2].can_id, 0x18FF0010u);
  EXPECT_EQ(m.channels[2].payload, CanPayload::ias_i16);
  EXPECT_NO_THROW(CanDecoder{m});
}

TEST(CanMappingParse, ReportsEveryProblem) {
  const auto j = nlohmann::json::parse(R"({"channels": [
      {"id": "0x900", "channel": 0},
      {"id": "12z", "channel": 1},
      {"channel": 2},
      {"id": 5, "channel": 0, "payload": "ias_f64", "brs": true},
      {"id": 5, "channel": 9}]})");
  torsion::config::Problems p;
  torsion::config::ObjectReader r(j, "/can", p);
  CanMapping m;
  parse_can_mapping(r, m);
  auto has = [&](const std::string& ptr) {
    for (const auto& e : p.list())
      if (e.pointer == ptr) return true;
    return false;
  };
  EXPECT_TRUE(has("/can/channels/0/id")) << p.format("t");  // 11-bit id too large
  EXPECT_TRUE(has("/can/channels/1/id"));                    // not a number
  EXPECT_TRUE(has("/can/channels/2"));                       // id missing
  EXPECT_TRUE(has("/can/channels/3/payload"));
  EXPECT_TRUE(has("/can/channels/3/brs"));
  EXPECT_TRUE(has("/can/channels/3/channel"));  // channel 0 twice
  EXPECT_TRUE(has("/can/channels/4/id"));       // id 5 twice
}

TEST(CanFd, LengthTable) {
  EXPECT_EQ(can_fd_length_for(0), 0u);
  EXPECT_EQ(can_fd_length_for(8), 8u);
  EXPECT_EQ(can_fd_length_for(9), 12u);
  EXPECT_EQ(can_fd_length_for(33), 48u);
  EXPECT_EQ(can_fd_length_for(64), 64u);
  EXPECT_TRUE(can_fd_length_valid(20));
  EXPECT_FALSE(can_fd_length_valid(21));
  EXPECT_FALSE(can_fd_length_valid(65));
}
