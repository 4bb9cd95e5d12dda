// SPDX-License-Identifier: Apache-2.0
#include "socketcan/frame_sink.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "socketcan/frame_convert.hpp"
#include "socketcan/socket_can_writer.hpp"

namespace torsion::plugins::socketcan {
namespace {

class CanSink final : public FrameSink {
 public:
  CanSink(const std::string& interface, bool fd, std::chrono::milliseconds busy_timeout)
      : writer_(interface, fd), busy_timeout_(busy_timeout) {}
  bool send(const io::CanFrame& frame) override {
    canfd_frame k{};
    bool is_fd = false;
    if (!to_kernel(frame, k, is_fd)) {
      throw std::logic_error("encoder produced a frame the kernel refuses (len " + std::to_string(frame.len) + ")");
    }
    return writer_.write(k, is_fd, busy_timeout_);
  }
  [[nodiscard]] std::uint64_t busy_waits() const noexcept override { return writer_.busy_waits(); }

 private:
  SocketCanWriter writer_;
  std::chrono::milliseconds busy_timeout_;
};

class LogSink final : public FrameSink {
 public:
  LogSink(std::ostream& out, std::string interface) : out_(out), interface_(std::move(interface)) {}
  bool send(const io::CanFrame& frame) override {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    out_ << candump_line(frame, interface_, std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()) << '\n';
    return static_cast<bool>(out_);
  }

 private:
  std::ostream& out_;
  std::string interface_;
};

}  // namespace

std::unique_ptr<FrameSink> make_can_sink(const std::string& interface, bool fd, std::chrono::milliseconds busy_timeout) {
  return std::make_unique<CanSink>(interface, fd, busy_timeout);
}

std::unique_ptr<FrameSink> make_log_sink(std::ostream& out, const std::string& interface) {
  return std::make_unique<LogSink>(out, interface);
}

std::string candump_line(const io::CanFrame& frame, const std::string& interface, std::int64_t time_ns) {
  char head[64];
  std::snprintf(head, sizeof head, "(%lld.%06lld) ", static_cast<long long>(time_ns / 1'000'000'000),
                static_cast<long long>((time_ns % 1'000'000'000) / 1000));
  std::string line = head;
  line += interface;
  line += ' ';
  char id[16];
  if ((frame.flags & io::kCanExtended) != 0) std::snprintf(id, sizeof id, "%08X", static_cast<unsigned>(frame.id));
  else std::snprintf(id, sizeof id, "%03X", static_cast<unsigned>(frame.id));
  line += id;
  line += '#';
  if ((frame.flags & io::kCanFd) != 0) {
    line += '#';
    line += (frame.flags & io::kCanBrs) != 0 ? '1' : '0';
  } else if ((frame.flags & io::kCanRtr) != 0) {
    line += 'R';
    return line;
  }
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::size_t i = 0; i < frame.len; ++i) {
    line += kHex[frame.data[i] >> 4];
    line += kHex[frame.data[i] & 0xF];
  }
  return line;
}

bool parse_candump_line(std::string_view line, io::CanFrame& out) {
  out = io::CanFrame{};
  // "(sec.usec) IF ID#DATA" — skip the time and the interface.
  const auto hash = line.find('#');
  if (hash == std::string_view::npos) return false;
  const auto space = line.rfind(' ', hash);
  const std::string_view id = line.substr(space == std::string_view::npos ? 0 : space + 1,
                                          hash - (space == std::string_view::npos ? 0 : space + 1));
  if (id.empty() || id.size() > 8) return false;
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  std::uint32_t v = 0;
  for (const char c : id) {
    const int h = hex(c);
    if (h < 0) return false;
    v = v << 4 | static_cast<std::uint32_t>(h);
  }
  out.id = v;
  if (id.size() == 8) out.flags |= io::kCanExtended;
  std::string_view data = line.substr(hash + 1);
  while (!data.empty() && (data.back() == '\n' || data.back() == '\r' || data.back() == ' ')) data.remove_suffix(1);
  std::size_t max = 8;
  if (!data.empty() && data.front() == '#') {
    if (data.size() < 2 || hex(data[1]) < 0) return false;
    out.flags |= io::kCanFd;
    if ((hex(data[1]) & 1) != 0) out.flags |= io::kCanBrs;
    data.remove_prefix(2);
    max = 64;
  } else if (!data.empty() && data.front() == 'R') {
    out.flags |= io::kCanRtr;
    return true;
  }
  if (data.size() % 2 != 0 || data.size() / 2 > max) return false;
  for (std::size_t i = 0; i < data.size() / 2; ++i) {
    const int hi = hex(data[2 * i]);
    const int lo = hex(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out.data[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  out.len = static_cast<std::uint8_t>(data.size() / 2);
  return (out.flags & io::kCanFd) == 0 || io::can_fd_length_valid(out.len);
}

}  // namespace torsion::plugins::socketcan
