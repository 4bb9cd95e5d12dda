// SPDX-License-Identifier: Apache-2.0
#pragma once
// Raw SocketCAN access for the socketcan source: one CAN_RAW socket on one interface, classic and
// (optionally) FD frames, kernel filters for the configured IDs, kernel receive timestamps, error
// frames counted by class, kernel socket-queue drops counted, and an interface that goes down, is
// deleted or comes back survived by reopening with exponential backoff.
//
// Threading: one thread calls open()/read()/close(); wake() and stats() may be called from any
// thread. read() never allocates and never blocks longer than its timeout.
//
// States (state()):
//   closed      ─open()──► up           (socket bound, interface administratively up)
//   up          ─ENETDOWN/ENODEV or interface found down──► down (socket closed; counted)
//   down        ─read() after the backoff, interface up again──► up (reopen counted)
// open() throws std::system_error for anything other than "no such interface"/"interface down",
// which it treats like a later loss (state down, retried by read()) so that a USB adapter that is
// plugged in after start-up is picked up.

#include <linux/can.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <sys/socket.h>

namespace torsion::plugins::socketcan {

struct CanFilterId {
  std::uint32_t id = 0;   // 11-bit or 29-bit identifier
  bool extended = false;  // 29-bit (CAN_EFF_FLAG)
};

struct SocketCanOptions {
  std::string interface = "can0";
  bool fd = true;                               // CAN_RAW_FD_FRAMES: also receive FD frames
  std::vector<CanFilterId> ids;                 // kernel filter; empty = receive every data frame
  bool error_frames = true;                     // subscribe to error frames (CAN_RAW_ERR_FILTER)
  std::chrono::milliseconds reopen_initial{50}; // first retry after a loss, doubled up to max
  std::chrono::milliseconds reopen_max{2000};
  int receive_buffer_bytes = 0;                 // SO_RCVBUFFORCE (SO_RCVBUF without CAP_NET_ADMIN); 0 = default
};

// One received data frame. `frame.len` is the payload length (0..8 classic, 0..64 FD).
struct RxFrame {
  canfd_frame frame;
  bool is_fd = false;
  std::uint64_t timestamp_ns = 0;  // kernel receive time, CLOCK_MONOTONIC domain
};

enum class LinkState : std::uint32_t { closed = 0, up = 1, down = 2 };
// From the controller's error frames (vcan never sends any; real adapters do).
enum class BusState : std::uint32_t { active = 0, warning = 1, passive = 2, bus_off = 3 };

// Counters; monotonically non-decreasing; readable from any thread.
struct SocketCanCounters {
  std::atomic<std::uint64_t> frames{0};          // data frames delivered (classic + FD)
  std::atomic<std::uint64_t> fd_frames{0};       // of which FD
  std::atomic<std::uint64_t> error_frames{0};    // every CAN_ERR_FLAG frame
  std::atomic<std::uint64_t> bus_off{0};         // CAN_ERR_BUSOFF events
  std::atomic<std::uint64_t> error_passive{0};   // controller entered error passive
  std::atomic<std::uint64_t> controller_restarted{0};  // CAN_ERR_RESTARTED
  std::atomic<std::uint64_t> kernel_drops{0};    // SO_RXQ_OVFL: frames the socket queue dropped
  std::atomic<std::uint64_t> link_down{0};       // losses of the interface (down, deleted, error)
  std::atomic<std::uint64_t> reopens{0};         // successful reopen after a loss
  std::atomic<std::uint64_t> reopen_failures{0}; // reopen attempts that found it still gone
  std::atomic<std::uint64_t> malformed{0};       // reads of an unexpected size (never seen in practice)
  std::atomic<std::uint64_t> read_errors{0};     // other recvmmsg errors (counted, retried)
};

class SocketCanReader {
 public:
  static constexpr std::size_t kMaxBatch = 64;  // frames per recvmmsg

  explicit SocketCanReader(SocketCanOptions options);
  ~SocketCanReader();
  SocketCanReader(const SocketCanReader&) = delete;
  SocketCanReader& operator=(const SocketCanReader&) = delete;

  // Opens and binds the socket (see the state diagram above). Throws std::system_error on a
  // failure that retrying will not cure (e.g. no PF_CAN in the kernel, bad filter).
  void open();
  void close() noexcept;

  // Fills up to out.size() (≤ kMaxBatch used per call) frames; waits at most `timeout` for the
  // first. Returns the number written; 0 on timeout, on wake(), or while the interface is down
  // (the reopen is attempted inside read() when the backoff has elapsed).
  std::size_t read(std::span<RxFrame> out, std::chrono::milliseconds timeout) noexcept;

  // Makes a blocked read() return promptly (from any thread).
  void wake() noexcept;

  [[nodiscard]] LinkState link_state() const noexcept { return link_.load(std::memory_order_relaxed); }
  [[nodiscard]] BusState bus_state() const noexcept { return bus_.load(std::memory_order_relaxed); }
  [[nodiscard]] const SocketCanCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const SocketCanOptions& options() const noexcept { return options_; }

 private:
  enum class OpenResult { ok, gone };
  OpenResult try_open();  // throws std::system_error for permanent failures
  void lose_link() noexcept;
  void handle_error_frame(const canfd_frame& f) noexcept;
  bool interface_up() const noexcept;
  std::size_t receive(std::span<RxFrame> out) noexcept;

  SocketCanOptions options_;
  int fd_ = -1;
  int wake_fd_ = -1;
  std::atomic<LinkState> link_{LinkState::closed};
  std::atomic<BusState> bus_{BusState::active};
  SocketCanCounters counters_;
  std::chrono::milliseconds backoff_{0};
  std::chrono::steady_clock::time_point next_attempt_{};
  std::uint32_t last_drop_count_ = 0;

  // recvmmsg buffers, sized once (no allocation in read()).
  std::vector<canfd_frame> rx_frames_;
  std::vector<std::uint8_t> rx_control_;
  std::vector<::mmsghdr> rx_msgs_;
  std::vector<::iovec> rx_iov_;
};

const char* link_state_name(LinkState s) noexcept;
const char* bus_state_name(BusState s) noexcept;

}  // namespace torsion::plugins::socketcan
