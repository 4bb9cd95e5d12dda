// SPDX-License-Identifier: Apache-2.0
#include "io/counter_record.hpp"

#include <cstring>
#include <vector>

#include <gtest/gtest.h>

using namespace torsion::io;

namespace {

std::vector<std::uint8_t> header_bytes(const CounterStreamHeader& h = {}) {
  std::vector<std::uint8_t> b(kCounterHeaderSize);
  encode_counter_header(h, std::span<std::uint8_t, kCounterHeaderSize>(b.data(), kCounterHeaderSize));
  return b;
}

void append(std::vector<std::uint8_t>& b, const CounterRecord& r) {
  std::uint8_t rec[kCounterRecordSize];
  encode_counter_record(r, std::span<std::uint8_t, kCounterRecordSize>(rec, kCounterRecordSize));
  b.insert(b.end(), rec, rec + kCounterRecordSize);
}

std::vector<CounterRecord> some_records(std::size_t n) {
  std::vector<CounterRecord> v;
  for (std::size_t i = 0; i < n; ++i)
    v.push_back({i % 3 == 0 ? CounterKind::latch : CounterKind::ticks, static_cast<std::uint16_t>(i % 2),
                 static_cast<std::uint32_t>(0xFFFFFFF0u + i / 2), static_cast<std::uint32_t>(3650 + i),
                 static_cast<std::uint16_t>(i == 5 ? kCounterGap : 0)});
  return v;
}

bool same(const CounterRecord& a, const CounterRecord& b) {
  return a.kind == b.kind && a.channel == b.channel && a.sequence == b.sequence && a.value == b.value &&
         a.flags == b.flags;
}

}  // namespace

TEST(CounterRecord, CrcIsCcittFalse) {
  const char* check = "123456789";
  EXPECT_EQ(crc16_ccitt(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(check), 9)), 0x29B1);
}

TEST(CounterRecord, HeaderAndRecordLayoutIsLittleEndian) {
  CounterStreamHeader h;
  h.counter_clock_hz = 80'000'000;
  h.lines_per_rev = 5000;
  h.start_time_ns = 0x0102030405060708;
  h.channels = 2;
  const auto b = header_bytes(h);
  EXPECT_EQ(std::memcmp(b.data(), "TCNT", 4), 0);
  EXPECT_EQ(b[4], 1);  // version
  EXPECT_EQ(b[6], 32); // header size
  EXPECT_EQ(b[8] | b[9] << 8 | b[10] << 16 | b[11] << 24, 80'000'000);
  EXPECT_EQ(b[16], 0x08);
  EXPECT_EQ(b[23], 0x01);
  std::vector<std::uint8_t> r;
  append(r, {CounterKind::ticks, 0x0102, 0x0A0B0C0D, 0x11223344, 0x0004});
  ASSERT_EQ(r.size(), 16u);
  const std::vector<std::uint8_t> expect_prefix{0xA5, 2, 0x02, 0x01, 0x0D, 0x0C, 0x0B, 0x0A, 0x44, 0x33, 0x22, 0x11, 0x04, 0x00};
  EXPECT_EQ(std::vector<std::uint8_t>(r.begin(), r.begin() + 14), expect_prefix);
}

TEST(CounterRecord, RoundTripInAnyChunkSize) {
  const auto records = some_records(200);
  auto bytes = header_bytes();
  for (const auto& r : records) append(bytes, r);
  for (std::size_t chunk : {1u, 3u, 16u, 17u, 4096u}) {
    CounterStreamDecoder dec;
    std::vector<CounterRecord> got;
    for (std::size_t pos = 0; pos < bytes.size(); pos += chunk) {
      const std::size_t n = std::min(chunk, bytes.size() - pos);
      ASSERT_TRUE(dec.feed(std::span<const std::uint8_t>(bytes.data() + pos, n),
                           [&](const CounterRecord& r) { got.push_back(r); }));
    }
    ASSERT_EQ(got.size(), records.size()) << chunk;
    for (std::size_t i = 0; i < records.size(); ++i) EXPECT_TRUE(same(got[i], records[i])) << i;
    EXPECT_TRUE(dec.header_done());
    EXPECT_EQ(dec.header().lines_per_rev, 5000u);
    EXPECT_EQ(dec.stats().bad_records, 0u);
    EXPECT_EQ(dec.stats().sequence_gaps, 0u);  // sequences wrap past 2^32 per channel
  }
}

TEST(CounterRecord, CorruptRecordsAreSkippedAndTheStreamResynchronises) {
  const auto records = some_records(50);
  auto bytes = header_bytes();
  for (const auto& r : records) append(bytes, r);
  bytes[kCounterHeaderSize + 10 * kCounterRecordSize + 9] ^= 0x40;  // record 10: CRC fails
  bytes.insert(bytes.begin() + kCounterHeaderSize + 20 * kCounterRecordSize, {0xA5, 0x02, 0x00});  // junk
  CounterStreamDecoder dec;
  std::vector<CounterRecord> got;
  ASSERT_TRUE(dec.feed(bytes, [&](const CounterRecord& r) { got.push_back(r); }));
  ASSERT_EQ(got.size(), 49u);
  EXPECT_TRUE(same(got[10], records[11]));
  EXPECT_TRUE(same(got[19], records[20]));
  EXPECT_EQ(dec.stats().bad_records, 2u);
  EXPECT_EQ(dec.stats().skipped_bytes, 16u + 3u);
  EXPECT_EQ(dec.stats().sequence_gaps, 1u);  // record 10 missing on its channel
  EXPECT_EQ(dec.stats().lost_records, 1u);
}

TEST(CounterRecord, BadHeadersAreRefusedWithAReason) {
  struct Case {
    std::size_t offset;
    std::uint8_t value;
    CounterHeaderError error;
  };
  for (const Case& c : {Case{0, 'X', CounterHeaderError::bad_magic}, Case{4, 9, CounterHeaderError::bad_version},
                        Case{6, 16, CounterHeaderError::bad_size}}) {
    auto b = header_bytes();
    b[c.offset] = c.value;
    CounterStreamDecoder dec;
    EXPECT_FALSE(dec.feed(b, [](const CounterRecord&) {}));
    EXPECT_EQ(dec.header_error(), c.error) << to_string(c.error);
    EXPECT_FALSE(dec.feed(b, [](const CounterRecord&) {}));  // stays refused
  }
  CounterStreamHeader h;
  h.counter_clock_hz = 0;
  CounterStreamDecoder dec;
  EXPECT_FALSE(dec.feed(header_bytes(h), [](const CounterRecord&) {}));
  EXPECT_EQ(dec.header_error(), CounterHeaderError::bad_clock);
}

TEST(CounterRecord, HeaderlessStreamsStartAtTheFirstRecord) {
  std::vector<std::uint8_t> bytes{0x00, 0x13};  // mid-stream junk
  for (const auto& r : some_records(5)) append(bytes, r);
  CounterStreamDecoder dec(false);
  std::size_t n = 0;
  ASSERT_TRUE(dec.feed(bytes, [&](const CounterRecord&) { ++n; }));
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(dec.stats().skipped_bytes, 2u);
}
