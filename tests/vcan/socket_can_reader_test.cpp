// SPDX-License-Identifier: Apache-2.0
// SocketCanReader against a real kernel CAN stack (vcan0 in the QEMU guest). On the host these
// skip: its kernel has no CAN.
#include <gtest/gtest.h>

#include <linux/can/error.h>
#include <time.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "socketcan/socket_can_reader.hpp"
#include "vcan_env.hpp"

namespace {

using torsion::plugins::socketcan::BusState;
using torsion::plugins::socketcan::LinkState;
using torsion::plugins::socketcan::RxFrame;
using torsion::plugins::socketcan::SocketCanOptions;
using torsion::plugins::socketcan::SocketCanReader;
using torsion::testing::CanSender;
using namespace std::chrono_literals;

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

// Reads until `want` frames arrived or `limit` passed.
std::vector<RxFrame> collect(SocketCanReader& r, std::size_t want, std::chrono::milliseconds limit = 2000ms) {
  std::vector<RxFrame> got;
  std::array<RxFrame, 16> buf{};
  const auto end = std::chrono::steady_clock::now() + limit;
  while (got.size() < want && std::chrono::steady_clock::now() < end) {
    const std::size_t n = r.read(buf, 50ms);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return got;
}

SocketCanOptions options_for(const std::string& ifname) {
  SocketCanOptions o;
  o.interface = ifname;
  o.reopen_initial = 20ms;
  o.reopen_max = 200ms;
  return o;
}

TEST(SocketCanReader, RejectsBadInterfaceNames) {
  SocketCanOptions o;
  o.interface = "";
  EXPECT_THROW(SocketCanReader{o}, std::invalid_argument);
  o.interface = "an-interface-name-far-too-long";
  EXPECT_THROW(SocketCanReader{o}, std::invalid_argument);
}

TEST(SocketCanReader, KernelFilterPassesOnlyConfiguredIdsWithTimestamps) {
  TORSION_REQUIRE_VCAN(ifname);
  auto o = options_for(ifname);
  o.ids = {{0x101, false}, {0x1ABCDE, true}};
  SocketCanReader reader(o);
  reader.open();
  ASSERT_EQ(reader.link_state(), LinkState::up);
  CanSender tx(ifname);
  const std::uint64_t before = monotonic_ns();
  const std::array<std::uint8_t, 8> payload{1, 2, 3, 4, 5, 6, 7, 8};
  for (int i = 0; i < 10; ++i) {
    tx.send_classic(0x100, payload);       // not configured: the kernel drops it
    tx.send_classic(0x101, payload);
    tx.send_classic(0x1ABCDE, std::span(payload).first(4));  // 29-bit
    tx.send_classic(0x0ABCDE, payload);    // other 29-bit id
  }
  const auto got = collect(reader, 20);
  ASSERT_EQ(got.size(), 20U);
  EXPECT_TRUE(collect(reader, 1, 100ms).empty());
  const std::uint64_t after = monotonic_ns();
  std::uint64_t last_ts = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& f = got[i];
    EXPECT_FALSE(f.is_fd);
    if (i % 2 == 0) {
      EXPECT_EQ(f.frame.can_id, 0x101U);
      EXPECT_EQ(f.frame.len, 8U);
      EXPECT_EQ(f.frame.data[7], 8U);
    } else {
      EXPECT_EQ(f.frame.can_id, 0x1ABCDEU | CAN_EFF_FLAG);
      EXPECT_EQ(f.frame.len, 4U);
    }
    // Kernel receive time, converted to CLOCK_MONOTONIC: inside the send/receive interval (the
    // realtime→monotonic conversion may be off by the few µs between two clock reads).
    EXPECT_GE(f.timestamp_ns + 1'000'000, before);
    EXPECT_LE(f.timestamp_ns, after + 1'000'000);
    EXPECT_GE(f.timestamp_ns + 1000, last_ts);
    last_ts = f.timestamp_ns;
  }
  EXPECT_EQ(reader.counters().frames.load(), 20U);
  EXPECT_EQ(reader.counters().kernel_drops.load(), 0U);
}

TEST(SocketCanReader, FdFramesArriveOnlyOnFdSockets) {
  TORSION_REQUIRE_VCAN(ifname);
  auto fd_opts = options_for(ifname);
  fd_opts.fd = true;
  auto classic_opts = options_for(ifname);
  classic_opts.fd = false;
  SocketCanReader fd_reader(fd_opts);
  SocketCanReader classic_reader(classic_opts);
  fd_reader.open();
  classic_reader.open();
  CanSender tx(ifname);
  std::array<std::uint8_t, 64> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 3);
  tx.send_fd(0x200, payload);
  tx.send_fd(0x201, std::span(payload).first(12));
  tx.send_classic(0x202, std::span(payload).first(8));
  const auto got = collect(fd_reader, 3);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_TRUE(got[0].is_fd);
  EXPECT_EQ(got[0].frame.len, 64U);
  EXPECT_EQ(got[0].frame.data[63], static_cast<std::uint8_t>(63 * 3));
  EXPECT_TRUE(got[0].frame.flags & CANFD_BRS);
  EXPECT_TRUE(got[1].is_fd);
  EXPECT_EQ(got[1].frame.len, 12U);
  EXPECT_FALSE(got[2].is_fd);
  EXPECT_EQ(fd_reader.counters().fd_frames.load(), 2U);
  // A socket without CAN_RAW_FD_FRAMES never sees FD frames, only the classic one.
  const auto classic = collect(classic_reader, 2, 300ms);
  ASSERT_EQ(classic.size(), 1U);
  EXPECT_EQ(classic[0].frame.can_id, 0x202U);
}

TEST(SocketCanReader, ErrorFramesAreCountedAndTrackBusState) {
  TORSION_REQUIRE_VCAN(ifname);
  SocketCanReader reader(options_for(ifname));
  reader.open();
  CanSender tx(ifname);
  // vcan forwards what it is given, so error frames can be injected as a controller would emit them.
  canfd_frame e{};
  e.len = CAN_ERR_DLC;
  e.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  e.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  tx.send_raw(e, false);
  e = {};
  e.len = CAN_ERR_DLC;
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  tx.send_raw(e, false);
  const std::array<std::uint8_t, 2> data{9, 9};
  tx.send_classic(0x300, data);  // a data frame after them: the read returns once it arrives
  const auto got = collect(reader, 1);
  ASSERT_EQ(got.size(), 1U);  // error frames are counted, never delivered as data
  EXPECT_EQ(reader.counters().error_frames.load(), 2U);
  EXPECT_EQ(reader.counters().error_passive.load(), 1U);
  EXPECT_EQ(reader.counters().bus_off.load(), 1U);
  EXPECT_EQ(reader.bus_state(), BusState::bus_off);
  e = {};
  e.len = CAN_ERR_DLC;
  e.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  tx.send_raw(e, false);
  tx.send_classic(0x300, data);
  ASSERT_EQ(collect(reader, 1).size(), 1U);
  EXPECT_EQ(reader.bus_state(), BusState::active);
  EXPECT_EQ(reader.counters().controller_restarted.load(), 1U);
}

TEST(SocketCanReader, SurvivesInterfaceDownAndUp) {
  TORSION_REQUIRE_VCAN(ifname);
  SocketCanReader reader(options_for(ifname));
  reader.open();
  CanSender tx(ifname);
  const std::array<std::uint8_t, 1> one{1};
  tx.send_classic(0x10, one);
  ASSERT_EQ(collect(reader, 1).size(), 1U);

  torsion::testing::set_link_up(ifname, false);
  // The kernel reports ENETDOWN on the socket; the reader closes it and waits for the link.
  const auto during = collect(reader, 1, 300ms);
  EXPECT_TRUE(during.empty());
  EXPECT_EQ(reader.link_state(), LinkState::down);
  EXPECT_EQ(reader.counters().link_down.load(), 1U);
  EXPECT_GE(reader.counters().reopen_failures.load(), 1U);  // it kept trying, with backoff

  torsion::testing::set_link_up(ifname, true);
  // Within one maximum backoff (200 ms) plus slack it is back.
  const auto end = std::chrono::steady_clock::now() + 3s;
  std::array<RxFrame, 4> buf{};
  while (reader.link_state() != LinkState::up && std::chrono::steady_clock::now() < end) {
    (void)reader.read(buf, 20ms);
  }
  ASSERT_EQ(reader.link_state(), LinkState::up);
  EXPECT_EQ(reader.counters().reopens.load(), 1U);
  CanSender tx2(ifname);
  tx2.send_classic(0x11, one);
  const auto after = collect(reader, 1);
  ASSERT_EQ(after.size(), 1U);
  EXPECT_EQ(after[0].frame.can_id, 0x11U);
}

TEST(SocketCanReader, WaitsForAnInterfaceThatAppearsLaterAndSurvivesItsDeletion) {
  TORSION_REQUIRE_VCAN(ifname);
  const std::string late = "vcanlate";
  (void)torsion::testing::run_ip("link del dev " + late + " 2>/dev/null");
  SocketCanReader reader(options_for(late));
  reader.open();  // not there yet: no throw, state down, retried by read()
  EXPECT_EQ(reader.link_state(), LinkState::down);
  ASSERT_EQ(torsion::testing::run_ip("link add dev " + late + " type vcan"), 0);
  ASSERT_EQ(torsion::testing::run_ip("link set " + late + " up"), 0);
  std::array<RxFrame, 4> buf{};
  auto end = std::chrono::steady_clock::now() + 3s;
  while (reader.link_state() != LinkState::up && std::chrono::steady_clock::now() < end) (void)reader.read(buf, 20ms);
  ASSERT_EQ(reader.link_state(), LinkState::up);
  {
    CanSender tx(late);
    const std::array<std::uint8_t, 1> one{7};
    tx.send_classic(0x22, one);
    ASSERT_EQ(collect(reader, 1).size(), 1U);
  }
  // Deleted and created again: a new ifindex, so only a reopen by name finds it.
  ASSERT_EQ(torsion::testing::run_ip("link del dev " + late), 0);
  (void)collect(reader, 1, 200ms);
  EXPECT_EQ(reader.link_state(), LinkState::down);
  ASSERT_EQ(torsion::testing::run_ip("link add dev " + late + " type vcan"), 0);
  ASSERT_EQ(torsion::testing::run_ip("link set " + late + " up"), 0);
  end = std::chrono::steady_clock::now() + 3s;
  while (reader.link_state() != LinkState::up && std::chrono::steady_clock::now() < end) (void)reader.read(buf, 20ms);
  ASSERT_EQ(reader.link_state(), LinkState::up);
  CanSender tx(late);
  const std::array<std::uint8_t, 1> two{8};
  tx.send_classic(0x23, two);
  const auto got = collect(reader, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].frame.data[0], 8U);
  EXPECT_EQ(reader.counters().reopens.load(), 2U);
  (void)torsion::testing::run_ip("link del dev " + late);
}

TEST(SocketCanReader, KernelQueueOverflowIsCountedNotSilent) {
  TORSION_REQUIRE_VCAN(ifname);
  auto o = options_for(ifname);
  o.receive_buffer_bytes = 4096;  // the kernel doubles it and clamps to its minimum: a few dozen frames
  SocketCanReader reader(o);
  reader.open();
  CanSender tx(ifname);
  const std::array<std::uint8_t, 8> payload{};
  constexpr int kSent = 2000;
  for (int i = 0; i < kSent; ++i) tx.send_classic(0x40, payload);
  std::uint64_t received = 0;
  std::array<RxFrame, 64> buf{};
  for (;;) {
    const std::size_t n = reader.read(buf, 100ms);
    if (n == 0) break;
    received += n;
  }
  // The kernel stamps each queued frame with the socket's cumulative drop count, so the drops of
  // an overflow are reported with the next frame that gets in.
  EXPECT_EQ(reader.counters().kernel_drops.load(), 0U);
  tx.send_classic(0x41, payload);
  received += collect(reader, 1).size();
  const std::uint64_t dropped = reader.counters().kernel_drops.load();
  EXPECT_GT(dropped, 0U) << "a 4 KiB receive buffer cannot hold " << kSent << " frames";
  EXPECT_GT(received, 1U);
  EXPECT_EQ(received + dropped, static_cast<std::uint64_t>(kSent) + 1) << "every frame delivered or counted";
}

TEST(SocketCanReader, WakeInterruptsABlockedRead) {
  TORSION_REQUIRE_VCAN(ifname);
  SocketCanReader reader(options_for(ifname));
  reader.open();
  std::array<RxFrame, 4> buf{};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread waker([&] {
    std::this_thread::sleep_for(50ms);
    reader.wake();
  });
  const std::size_t n = reader.read(buf, 5000ms);
  waker.join();
  EXPECT_EQ(n, 0U);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2000ms);
}

}  // namespace
