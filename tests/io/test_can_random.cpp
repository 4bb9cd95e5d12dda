// SPDX-License-Identifier: Apache-2.0
// Randomised robustness of the CAN decoder and the counter-record decoder (the gcc build's
// counterpart of the libFuzzer targets in fuzz/): millions of random and mutated inputs, no crash,
// and every frame accounted for exactly once.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "can_test_util.hpp"
#include "io/can_codec.hpp"
#include "io/counter_record.hpp"

using namespace torsion::io;

namespace {

CanFrame random_frame(std::mt19937_64& rng, const CanMapping& m) {
  CanFrame f;
  const std::uint64_t r = rng();
  // Mostly mapped ids (so the payload decoders are exercised), sometimes anything.
  if ((r & 7) != 0) {
    const CanChannelMap& c = m.channels[(r >> 3) % m.channels.size()];
    f.id = c.can_id;
    f.flags = c.extended ? kCanExtended : 0;
  } else {
    f.id = static_cast<std::uint32_t>(r >> 8) & 0x1FFFFFFF;
    f.flags = static_cast<std::uint8_t>(r >> 40);
  }
  if ((r >> 48) & 1) f.flags |= kCanFd;
  if (((r >> 49) & 31) == 0) f.flags |= kCanRtr;
  f.len = static_cast<std::uint8_t>((r >> 54) % 70);  // includes impossible lengths > 64
  if ((r >> 60) & 1) f.len = (f.flags & kCanFd) ? can_fd_length_for(f.len % 65) : f.len % 9;
  for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
  // Often make the header plausible so deeper checks run.
  if ((r >> 61) & 1) {
    f.data[4] = static_cast<std::uint8_t>(rng() % 52);
    f.data[5] = f.data[6] = f.data[7] = 0;
  }
  return f;
}

}  // namespace

TEST(CanRandom, MillionsOfRandomFramesNeverCrashAndAreEachCountedOnce) {
  const CanMapping m = torsion::test::standard_mapping();
  CanDecoder dec(m);
  std::mt19937_64 rng(20190304);
  std::vector<Sample> out(kCanMaxSamplesPerFrame);
  const std::uint64_t n = 3'000'000;
  std::uint64_t samples = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const CanFrame f = random_frame(rng, m);
    const CanDecodeResult r = dec.decode(f, static_cast<std::int64_t>(i), out);
    ASSERT_LE(r.count, kCanMaxSamplesPerFrame);
    if (!r.accepted) {
      ASSERT_EQ(r.count, 0u);
    }
    samples += r.count;
  }
  const CanDecodeStats& s = dec.stats();
  EXPECT_EQ(s.frames_ok + s.rejected_total(), n);
  EXPECT_EQ(s.samples, samples);
  for (std::size_t k = 0; k < kCanRejectCount; ++k)
    EXPECT_GT(s.rejected[k], 0u) << to_string(static_cast<CanReject>(k));  // every path exercised
  EXPECT_GT(s.frames_ok, 1000u);
}

TEST(CanRandom, MutatedValidFramesNeverCrash) {
  const CanMapping m = torsion::test::standard_mapping();
  std::vector<CanFrame> valid;
  for (const CanChannelMap& c : m.channels) {
    CanFrame f;
    if (c.payload == CanPayload::ticks) {
      CanTickEncoder enc(c);
      for (int i = 0; i < 400; ++i)
        if (enc.push(static_cast<std::uint32_t>(3650 + (i % 7)), f)) valid.push_back(f);
    } else {
      CanIasEncoder enc(c);
      for (int i = 0; i < 100; ++i)
        if (enc.push(static_cast<std::uint64_t>(i), 27.5, f)) valid.push_back(f);
    }
  }
  CanDecoder dec(m);
  std::mt19937_64 rng(7);
  std::vector<Sample> out(kCanMaxSamplesPerFrame);
  const std::uint64_t n = 1'000'000;
  for (std::uint64_t i = 0; i < n; ++i) {
    CanFrame f = valid[rng() % valid.size()];
    const int flips = static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) f.data[rng() % 64] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    if (rng() % 16 == 0) f.len = static_cast<std::uint8_t>(rng() % 65);
    (void)dec.decode(f, 0, out);
  }
  EXPECT_EQ(dec.stats().frames_ok + dec.stats().rejected_total(), n);
}

TEST(CounterRandom, RandomBytesNeverCrashTheRecordDecoder) {
  std::mt19937_64 rng(11);
  std::uint64_t records = 0;
  // A valid header, then garbage interleaved with valid records, fed in random chunk sizes.
  std::vector<std::uint8_t> bytes(kCounterHeaderSize);
  encode_counter_header(CounterStreamHeader{}, std::span<std::uint8_t, kCounterHeaderSize>(bytes.data(), kCounterHeaderSize));
  std::uint32_t seq = 0;
  std::uint64_t valid_written = 0;
  while (bytes.size() < 4'000'000) {
    if (rng() % 3 == 0) {
      const std::size_t junk = rng() % 40;
      for (std::size_t i = 0; i < junk; ++i) bytes.push_back(static_cast<std::uint8_t>(rng() % 3 == 0 ? 0xA5 : rng()));
    } else {
      std::uint8_t rec[kCounterRecordSize];
      encode_counter_record(CounterRecord{CounterKind::ticks, 0, seq++, 3650, 0},
                            std::span<std::uint8_t, kCounterRecordSize>(rec, kCounterRecordSize));
      bytes.insert(bytes.end(), rec, rec + kCounterRecordSize);
      ++valid_written;
    }
  }
  CounterStreamDecoder dec;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t chunk = std::min<std::size_t>(1 + rng() % 100, bytes.size() - pos);
    ASSERT_TRUE(dec.feed(std::span<const std::uint8_t>(bytes.data() + pos, chunk),
                         [&](const CounterRecord&) { ++records; }));
    pos += chunk;
  }
  // Junk may by chance contain a CRC-valid record (1 in 2^16 per candidate): allow a few extra.
  EXPECT_GE(records, valid_written * 99 / 100);
  EXPECT_LE(records, valid_written + valid_written / 1000 + 5);
  EXPECT_GT(dec.stats().bad_records, 0u);

  // Pure noise without a header: either refused at the header or no crash.
  for (int trial = 0; trial < 200; ++trial) {
    CounterStreamDecoder raw(trial % 2 == 0);
    std::vector<std::uint8_t> noise(10000);
    for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
    (void)raw.feed(noise, [](const CounterRecord&) {});
  }
}
