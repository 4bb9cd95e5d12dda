// SPDX-License-Identifier: Apache-2.0
#include "socketcan/socket_can_reader.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>
#include <utility>

namespace torsion::plugins::socketcan {
namespace {

// Room for SCM_TIMESTAMPNS (struct timespec) and SO_RXQ_OVFL (uint32) with their headers.
constexpr std::size_t kControlBytes = 128;

std::uint64_t to_ns(const timespec& ts) noexcept {
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::uint64_t now_ns(clockid_t clock) noexcept {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return to_ns(ts);
}

[[noreturn]] void throw_errno(int err, const std::string& what) {
  throw std::system_error(err, std::generic_category(), what);
}

bool is_link_loss(int err) noexcept {
  return err == ENETDOWN || err == ENODEV || err == ENXIO || err == ENETUNREACH;
}

}  // namespace

const char* link_state_name(LinkState s) noexcept {
  switch (s) {
    case LinkState::closed: return "closed";
    case LinkState::up: return "up";
    case LinkState::down: return "down";
  }
  return "?";
}

const char* bus_state_name(BusState s) noexcept {
  switch (s) {
    case BusState::active: return "error_active";
    case BusState::warning: return "error_warning";
    case BusState::passive: return "error_passive";
    case BusState::bus_off: return "bus_off";
  }
  return "?";
}

SocketCanReader::SocketCanReader(SocketCanOptions options)
    : options_(std::move(options)),
      rx_frames_(kMaxBatch),
      rx_control_(kMaxBatch * kControlBytes + alignof(::cmsghdr)),
      rx_msgs_(kMaxBatch),
      rx_iov_(kMaxBatch) {
  if (options_.interface.empty() || options_.interface.size() >= IFNAMSIZ) {
    throw std::invalid_argument("socketcan: interface name '" + options_.interface +
                                "' must have 1.." + std::to_string(IFNAMSIZ - 1) + " characters");
  }
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw_errno(errno, "socketcan: eventfd");
}

SocketCanReader::~SocketCanReader() {
  close();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void SocketCanReader::open() {
  close();
  backoff_ = options_.reopen_initial;
  if (try_open() == OpenResult::gone) {
    link_.store(LinkState::down, std::memory_order_relaxed);
    counters_.link_down.fetch_add(1, std::memory_order_relaxed);
    next_attempt_ = std::chrono::steady_clock::now() + backoff_;
  }
}

void SocketCanReader::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  link_.store(LinkState::closed, std::memory_order_relaxed);
}

SocketCanReader::OpenResult SocketCanReader::try_open() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) throw_errno(errno, "socketcan: socket(PF_CAN, SOCK_RAW, CAN_RAW) (does this kernel have CAN?)");
  struct Closer {
    int fd;
    bool keep = false;
    ~Closer() { if (!keep) ::close(fd); }
  } guard{fd};
  const auto set = [&](int level, int name, const void* value, socklen_t size, const char* what) {
    if (::setsockopt(fd, level, name, value, size) != 0) throw_errno(errno, std::string("socketcan: ") + what);
  };
  const int one = 1;
  if (options_.fd) set(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one, "CAN_RAW_FD_FRAMES (kernel without CAN FD?)");
  if (!options_.ids.empty()) {
    std::vector<can_filter> filters;
    filters.reserve(options_.ids.size());
    for (const auto& id : options_.ids) {
      // Match the identifier exactly, data frames only, of the same frame format.
      if (id.extended) filters.push_back({id.id | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
      else filters.push_back({id.id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    set(SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
        static_cast<socklen_t>(filters.size() * sizeof(can_filter)), "CAN_RAW_FILTER");
  }
  const can_err_mask_t err_mask = options_.error_frames ? CAN_ERR_MASK : 0;
  set(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask, "CAN_RAW_ERR_FILTER");
  set(SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one, "SO_TIMESTAMPNS");
  set(SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one, "SO_RXQ_OVFL");
  if (options_.receive_buffer_bytes > 0) {
    // SO_RCVBUF is capped by net.core.rmem_max; with CAP_NET_ADMIN the size asked for is taken.
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &options_.receive_buffer_bytes, sizeof(int)) != 0) {
      set(SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes, sizeof(int), "SO_RCVBUF");
    }
  }

  const unsigned index = ::if_nametoindex(options_.interface.c_str());
  if (index == 0) return OpenResult::gone;  // not (yet / any more) there
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    if (is_link_loss(errno)) return OpenResult::gone;
    throw_errno(errno, "socketcan: bind to " + options_.interface);
  }
  guard.keep = true;
  fd_ = fd;
  if (!interface_up()) {  // bound to a down interface: it would stay silent; wait for it instead
    ::close(fd_);
    fd_ = -1;
    return OpenResult::gone;
  }
  last_drop_count_ = 0;
  link_.store(LinkState::up, std::memory_order_relaxed);
  return OpenResult::ok;
}

bool SocketCanReader::interface_up() const noexcept {
  ifreq req{};
  std::memcpy(req.ifr_name, options_.interface.c_str(), options_.interface.size());
  if (::ioctl(fd_, SIOCGIFFLAGS, &req) != 0) return false;
  return (req.ifr_flags & IFF_UP) != 0;
}

void SocketCanReader::lose_link() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  link_.store(LinkState::down, std::memory_order_relaxed);
  counters_.link_down.fetch_add(1, std::memory_order_relaxed);
  backoff_ = options_.reopen_initial;
  next_attempt_ = std::chrono::steady_clock::now() + backoff_;
}

void SocketCanReader::wake() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
}

std::size_t SocketCanReader::read(std::span<RxFrame> out, std::chrono::milliseconds timeout) noexcept {
  using Clock = std::chrono::steady_clock;
  if (out.empty()) return 0;
  const auto deadline = Clock::now() + timeout;
  if (link_.load(std::memory_order_relaxed) != LinkState::up) {
    if (link_.load(std::memory_order_relaxed) == LinkState::closed) return 0;
    if (Clock::now() >= next_attempt_) {
      OpenResult r = OpenResult::gone;
      try {
        r = try_open();
      } catch (...) {
        r = OpenResult::gone;  // e.g. EMFILE: treat like a failed attempt and keep backing off
      }
      if (r == OpenResult::ok) {
        counters_.reopens.fetch_add(1, std::memory_order_relaxed);
      } else {
        counters_.reopen_failures.fetch_add(1, std::memory_order_relaxed);
        backoff_ = std::min(backoff_ * 2, options_.reopen_max);
        next_attempt_ = Clock::now() + backoff_;
      }
    }
    if (link_.load(std::memory_order_relaxed) != LinkState::up) {
      const auto wait = std::max(std::chrono::milliseconds{0},
                                 std::chrono::duration_cast<std::chrono::milliseconds>(
                                     std::min(deadline, next_attempt_) - Clock::now()));
      pollfd p{wake_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(wait.count())) > 0) {
        std::uint64_t v = 0;
        [[maybe_unused]] const auto n = ::read(wake_fd_, &v, sizeof v);
      }
      return 0;
    }
  }

  // Frames already queued are taken without polling.
  if (const std::size_t n = receive(out); n > 0 || link_.load(std::memory_order_relaxed) != LinkState::up) return n;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    pollfd p[2] = {{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    const int r = ::poll(p, 2, static_cast<int>(std::max<std::int64_t>(0, left.count())));
    if (r < 0 && errno != EINTR) {
      counters_.read_errors.fetch_add(1, std::memory_order_relaxed);
      return 0;
    }
    if (r > 0 && (p[1].revents & POLLIN) != 0) {
      std::uint64_t v = 0;
      [[maybe_unused]] const auto n = ::read(wake_fd_, &v, sizeof v);
      return 0;
    }
    if (r > 0 && p[0].revents != 0) {
      const std::size_t n = receive(out);
      if (n > 0 || link_.load(std::memory_order_relaxed) != LinkState::up) return n;
    }
    if (Clock::now() >= deadline) return 0;
  }
}

std::size_t SocketCanReader::receive(std::span<RxFrame> out) noexcept {
  const std::size_t batch = std::min(out.size(), kMaxBatch);
  auto* control_base = rx_control_.data();
  control_base += (alignof(::cmsghdr) - reinterpret_cast<std::uintptr_t>(control_base) % alignof(::cmsghdr)) %
                  alignof(::cmsghdr);
  for (std::size_t i = 0; i < batch; ++i) {
    rx_iov_[i] = {&rx_frames_[i], sizeof(canfd_frame)};
    auto& h = rx_msgs_[i].msg_hdr;
    h = {};
    h.msg_iov = &rx_iov_[i];
    h.msg_iovlen = 1;
    h.msg_control = control_base + i * kControlBytes;
    h.msg_controllen = kControlBytes;
  }
  const int got = ::recvmmsg(fd_, rx_msgs_.data(), static_cast<unsigned>(batch), MSG_DONTWAIT, nullptr);
  if (got < 0) {
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) return 0;
    if (is_link_loss(err)) {
      lose_link();
    } else {
      counters_.read_errors.fetch_add(1, std::memory_order_relaxed);
    }
    return 0;
  }
  // Kernel timestamps are CLOCK_REALTIME; the host wants CLOCK_MONOTONIC.
  const std::uint64_t mono = now_ns(CLOCK_MONOTONIC);
  const std::int64_t real_minus_mono = static_cast<std::int64_t>(now_ns(CLOCK_REALTIME) - mono);
  std::size_t n = 0;
  for (int i = 0; i < got; ++i) {
    const auto& m = rx_msgs_[static_cast<std::size_t>(i)];
    const canfd_frame& f = rx_frames_[static_cast<std::size_t>(i)];
    std::uint64_t ts = mono;
    for (cmsghdr* c = CMSG_FIRSTHDR(&m.msg_hdr); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&m.msg_hdr), c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec t{};
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        ts = static_cast<std::uint64_t>(static_cast<std::int64_t>(to_ns(t)) - real_minus_mono);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        if (drops != last_drop_count_) {  // cumulative per socket, wraps at 2^32
          counters_.kernel_drops.fetch_add(drops - last_drop_count_, std::memory_order_relaxed);
          last_drop_count_ = drops;
        }
      }
    }
    const bool fd_frame = m.msg_len == CANFD_MTU;
    if ((m.msg_len != CAN_MTU && !fd_frame) || (m.msg_hdr.msg_flags & MSG_TRUNC) != 0 ||
        f.len > (fd_frame ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
      counters_.malformed.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    if ((f.can_id & CAN_ERR_FLAG) != 0) {
      handle_error_frame(f);
      continue;
    }
    RxFrame& o = out[n++];
    o.frame = f;
    o.is_fd = fd_frame;
    o.timestamp_ns = ts;
    counters_.frames.fetch_add(1, std::memory_order_relaxed);
    if (fd_frame) counters_.fd_frames.fetch_add(1, std::memory_order_relaxed);
  }
  return n;
}

void SocketCanReader::handle_error_frame(const canfd_frame& f) noexcept {
  counters_.error_frames.fetch_add(1, std::memory_order_relaxed);
  const canid_t cls = f.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0) {
    counters_.bus_off.fetch_add(1, std::memory_order_relaxed);
    bus_.store(BusState::bus_off, std::memory_order_relaxed);
    return;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0) {
    counters_.controller_restarted.fetch_add(1, std::memory_order_relaxed);
    bus_.store(BusState::active, std::memory_order_relaxed);
  }
  if ((cls & CAN_ERR_CRTL) != 0 && f.len >= 2) {
    const std::uint8_t c = f.data[1];
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      counters_.error_passive.fetch_add(1, std::memory_order_relaxed);
      bus_.store(BusState::passive, std::memory_order_relaxed);
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      bus_.store(BusState::warning, std::memory_order_relaxed);
    } else if ((c & CAN_ERR_CRTL_ACTIVE) != 0) {
      bus_.store(BusState::active, std::memory_order_relaxed);
    }
  }
}

}  // namespace torsion::plugins::socketcan
