// SPDX-License-Identifier: Apache-2.0
// Counter-card source: reads the binary tick-count record stream of docs/counter-card-format.md
// (io::CounterStreamDecoder) from
//  * a character device or FIFO ("mode": "device"): opened non-blocking, poll()ed with the read
//    timeout; records may straddle reads; a FIFO whose writer closes is reopened and counted
//    (writer_closed); a character device or file that reads end-of-file (/dev/null, a card
//    driver that went away) ends the source, counted as device_ended and logged: such a device
//    polls readable forever, so treating it like a FIFO would reopen and re-read in a busy loop; or
//  * a recorded count file ("mode": "file"): replayed in real time (paced by the counter's own
//    time base, Σ ticks / f_counter) or as fast as possible, optionally looped.
//
// Options:
//   { "path": "/dev/tcnt0",          // required
//     "mode": "device",              // device | file
//     "header": true,                // the stream starts with the 32-byte header
//     "channels": 1,                 // channels delivered (records of other channels are counted, dropped)
//     "kind": "latch",               // latch | ticks: what the records carry (checked per record)
//     "lines_per_rev": 5000, "counter_clock_hz": 80e6,   // declared to the host; a header overrides
//     "replay": "realtime",          // file mode: realtime | fast
//     "speed_factor": 1,             // file mode: play the recording k times faster, as if the
//                                    //   shaft turned k times faster (the counter clock declared
//                                    //   to the host, and the pacing, are k x f_counter)
//     "loop": false }                // file mode: start again at the end (sequence continued)
// Channel i is named "counter<i>"; sample values are the record's u32 value, sequence the
// record's u32 sequence unwrapped to 64 bits; kCounterGap → GAP_BEFORE, kCounterOverflow → SATURATED.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>
#include <vector>

#include "io/counter_record.hpp"
#include "source/plugin.hpp"

namespace torsion::plugins::counter_card {
namespace {

using Clock = std::chrono::steady_clock;
using source::CounterSet;

enum class Mode { device, file };
enum class Replay { realtime, fast };

struct Options {
  std::string path;
  Mode mode = Mode::device;
  bool header = true;
  std::size_t channels = 1;
  io::CounterKind kind = io::CounterKind::latch;
  std::uint32_t lines_per_rev = 5000;
  double counter_clock_hz = 80e6;
  Replay replay = Replay::realtime;
  double speed_factor = 1.0;
  bool loop = false;
};

void parse_options(config::ObjectReader& r, Options& o) {
  using config::Range;
  r.required("path", o.path);
  r.optional_enum("mode", o.mode, {{"device", Mode::device}, {"file", Mode::file}});
  r.optional("header", o.header);
  r.optional("channels", o.channels, Range::closed(1, 256));
  r.optional_enum("kind", o.kind, {{"latch", io::CounterKind::latch}, {"ticks", io::CounterKind::ticks}});
  r.optional("lines_per_rev", o.lines_per_rev, Range::at_least(1));
  r.optional("counter_clock_hz", o.counter_clock_hz, Range::positive());
  r.optional_enum("replay", o.replay, {{"realtime", Replay::realtime}, {"fast", Replay::fast}});
  r.optional("speed_factor", o.speed_factor, Range::closed(1e-3, 1e3));
  r.optional("loop", o.loop);
  if (o.mode == Mode::device && r.has("speed_factor")) r.report("speed_factor", "only a recorded file (mode 'file') can be played faster");
  r.finish();
}

class CounterCardSource final : public source::Source {
 public:
  CounterCardSource(config::ObjectReader& r, const source::HostContext& host) : host_(host) {
    parse_options(r, opt_);
    if (!r.problems().empty()) return;
    struct stat st {};
    if (::stat(opt_.path.c_str(), &st) != 0) {
      r.report("path", "cannot stat '" + opt_.path + "': " + std::strerror(errno));
      return;
    }
    if (opt_.mode == Mode::file && !S_ISREG(st.st_mode)) r.report("mode", "'file' needs a regular file");
    if (opt_.mode == Mode::file && opt_.header) read_file_header(r);
    for (std::size_t i = 0; i < opt_.channels; ++i) {
      source::ChannelInfo c;
      c.name = "counter" + std::to_string(i);
      c.kind = opt_.kind == io::CounterKind::latch ? TORSION_CHANNEL_ENCODER_LATCH : TORSION_CHANNEL_ENCODER_TICKS;
      // A real-time replay stamps its records at the moment they are due (CLOCK_MONOTONIC), as
      // the simulator does: the host then measures latency from when an edge happened, not from
      // when the first record happened to be read.
      c.clock = opt_.mode == Mode::device || paced() ? TORSION_CLOCK_MONOTONIC : TORSION_CLOCK_SOURCE;
      c.counter_clock_hz = clock_hz();
      c.lines_per_rev = opt_.lines_per_rev;
      channels_.push_back(c);
    }
    bad_records_ = counters_.add("bad_record", CounterSet::Kind::error);
    skipped_bytes_ = counters_.add("skipped_bytes", CounterSet::Kind::info);
    seq_lost_ = counters_.add("sequence_lost", CounterSet::Kind::info);  // the host counts these as gaps too
    wrong_channel_ = counters_.add("unknown_channel", CounterSet::Kind::loss);
    wrong_kind_ = counters_.add("kind_mismatch", CounterSet::Kind::loss);
    reopens_ = counters_.add("writer_closed", CounterSet::Kind::info);
    header_mismatch_ = counters_.add("header_mismatch", CounterSet::Kind::error);
    loops_ = counters_.add("replay_loops", CounterSet::Kind::info);
    device_ended_ = counters_.add("device_ended", CounterSet::Kind::error);
    pending_.resize(8192);
    bytes_.resize(pending_.size() * io::kCounterRecordSize);
    seq_.assign(opt_.channels, {});
    time_.assign(opt_.channels, {});
  }
  ~CounterCardSource() override { close_fd(); }

  const std::vector<source::ChannelInfo>& channels() const noexcept override { return channels_; }

  void start() override {
    open_fd();
    decoder_ = io::CounterStreamDecoder(opt_.header);
    head_ = tail_ = 0;
    eof_ = false;
    t0_ = Clock::now();
  }

  source::ReadStatus read(std::span<torsion_sample> out, std::size_t& count, std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    count = 0;
    if (paced()) {  // one block per kReplayBlock, as a card's driver hands over its DMA buffer
      if (Clock::now() < next_block_) std::this_thread::sleep_until(std::min(next_block_, deadline));
      next_block_ = Clock::now() + kReplayBlock;
    }
    for (;;) {
      if (head_ == tail_ && !eof_) fill(deadline);
      const std::int64_t now_rel_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0_).count();
      while (head_ < tail_ && count < out.size()) {
        const torsion_sample& s = pending_[head_];
        if (paced() && static_cast<std::int64_t>(s.timestamp_ns - first_ts_) > now_rel_ns) break;
        out[count++] = s;
        ++head_;
      }
      if (count > 0) return source::ReadStatus::ok;
      if (eof_ && head_ == tail_) return source::ReadStatus::end_of_stream;
      if (Clock::now() >= deadline) return source::ReadStatus::timeout;
      if (head_ < tail_ && paced())  // the next record is not due yet: sleep until it is
        std::this_thread::sleep_until(std::min(deadline, t0_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                                                   pending_[head_].timestamp_ns - first_ts_))));
    }
  }

  void stop() override { close_fd(); }

  void fill_stats(torsion_source_stats& out) const noexcept override { counters_.fill(out); }

 private:
  struct Seq { bool have = false; bool rebase = false; std::uint32_t last32 = 0; std::uint64_t value = 0; };
  struct Time { bool have = false; std::uint32_t last_latch = 0; std::uint64_t ticks = 0; };

  bool paced() const noexcept { return opt_.mode == Mode::file && opt_.replay == Replay::realtime; }
  // The counter clock as the host sees it: the card's, times the replay's speed factor.
  double clock_hz() const noexcept { return opt_.counter_clock_hz * opt_.speed_factor; }

  // A real-time replay delivers what is due once a millisecond: waking for every edge (every
  // 45 us at the paper's rate) cost the host more than the analysis of the channel did.
  static constexpr std::chrono::milliseconds kReplayBlock{1};
  Clock::time_point next_block_{};
  // File time 0 on the host's clock: the start of a real-time replay; 0 for a fast one (its own clock).
  std::uint64_t replay_anchor_ns() const noexcept {
    return paced() ? static_cast<std::uint64_t>(
                         std::chrono::duration_cast<std::chrono::nanoseconds>(t0_.time_since_epoch()).count())
                   : 0;
  }

  void read_file_header(config::ObjectReader& r) {
    const int fd = ::open(opt_.path.c_str(), O_RDONLY | O_CLOEXEC);
    std::array<std::uint8_t, io::kCounterHeaderSize> h{};
    if (fd < 0 || ::read(fd, h.data(), h.size()) != static_cast<ssize_t>(h.size())) {
      r.report("path", "cannot read the 32-byte header of '" + opt_.path + "'");
      if (fd >= 0) ::close(fd);
      return;
    }
    ::close(fd);
    io::CounterStreamDecoder d(true);
    (void)d.feed(h, [](const io::CounterRecord&) {});
    if (!d.header_done()) {
      r.report("path", "'" + opt_.path + "': bad header: " + std::string(io::to_string(d.header_error())));
      return;
    }
    opt_.counter_clock_hz = d.header().counter_clock_hz;  // the recording knows best
    opt_.lines_per_rev = d.header().lines_per_rev;
    if (d.header().channels < opt_.channels)
      r.report("channels", "the file has " + std::to_string(d.header().channels) + " channel(s)");
  }

  void open_fd() {
    close_fd();
    const int flags = O_RDONLY | O_CLOEXEC | (opt_.mode == Mode::device ? O_NONBLOCK : 0);
    fd_ = ::open(opt_.path.c_str(), flags);
    if (fd_ < 0) throw source::IoError("cannot open '" + opt_.path + "': " + std::strerror(errno));
    struct stat st{};
    is_fifo_ = ::fstat(fd_, &st) == 0 && S_ISFIFO(st.st_mode);
  }
  void close_fd() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  // Reads at most what fits into pending_ and decodes it. Device: waits until `deadline` for data.
  void fill(Clock::time_point deadline) {
    head_ = tail_ = 0;
    if (opt_.mode == Mode::device) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      pollfd p{fd_, POLLIN, 0};
      const int pr = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(left, 0)));
      if (pr <= 0) return;
      if ((p.revents & POLLIN) == 0 && (p.revents & POLLHUP) != 0) {  // FIFO writer went away
        counters_.bump(reopens_);
        open_fd();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return;
      }
    }
    // At most pending_.size() records can complete from this many bytes (one partial is buffered).
    const std::size_t want = (pending_.size() - 1) * io::kCounterRecordSize;
    const ssize_t n = ::read(fd_, bytes_.data(), want);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return;
      throw source::IoError("read '" + opt_.path + "': " + std::strerror(errno));
    }
    if (n == 0) {
      if (opt_.mode == Mode::file) {
        if (opt_.loop) {
          counters_.bump(loops_);
          if (::lseek(fd_, opt_.header ? static_cast<off_t>(io::kCounterHeaderSize) : 0, SEEK_SET) < 0)
            throw source::IoError("seek '" + opt_.path + "': " + std::strerror(errno));
          // Counter time and sequence restart in the file: continue both without a jump.
          for (auto& t : time_) t = Time{};
          for (auto& q : seq_) q.rebase = q.have;
          loop_base_ns_ = last_rel_ns_ + 1;
          return;
        }
        eof_ = true;
      } else if (is_fifo_) {  // FIFO without writer: wait for the next one
        counters_.bump(reopens_);
        open_fd();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));  // bounds the reopen rate
      } else {
        end_device();
      }
      return;
    }
    const bool ok = decoder_.feed(std::span<const std::uint8_t>(bytes_.data(), static_cast<std::size_t>(n)),
                                  [this](const io::CounterRecord& rec) { on_record(rec); });
    if (!ok) throw source::IoError("'" + opt_.path + "': bad stream header: " + std::string(io::to_string(decoder_.header_error())));
    if (decoder_.header_done() && !header_checked_) {
      header_checked_ = true;
      const auto& h = decoder_.header();
      if (h.counter_clock_hz != static_cast<std::uint32_t>(opt_.counter_clock_hz) || h.lines_per_rev != opt_.lines_per_rev) {
        counters_.bump(header_mismatch_);
        host_.log(TORSION_LOG_WARN, "counter_card: stream header says f_counter " + std::to_string(h.counter_clock_hz) +
                                        " Hz, R " + std::to_string(h.lines_per_rev) + "; options say otherwise");
      }
    }
    const auto& st = decoder_.stats();
    counters_.set(bad_records_, st.bad_records);
    counters_.set(skipped_bytes_, st.skipped_bytes);
  }

  // End-of-file from a device that is not a FIFO: no writer will come back, so the source ends.
  void end_device() {
    eof_ = true;
    counters_.bump(device_ended_);
    host_.log(TORSION_LOG_ERROR, "counter_card: '" + opt_.path +
                                     "' reads end-of-file (a device that delivers no data, e.g. /dev/null, or a "
                                     "driver that went away): the source has ended");
  }

  void on_record(const io::CounterRecord& rec) noexcept {
    if (rec.channel >= opt_.channels) { counters_.bump(wrong_channel_); return; }
    if (rec.kind != opt_.kind) { counters_.bump(wrong_kind_); return; }
    if (tail_ >= pending_.size()) return;  // cannot happen: fill() reads at most what fits
    Seq& q = seq_[rec.channel];
    std::uint64_t seq = rec.sequence;
    if (q.rebase) {
      q.rebase = false;
      seq = q.value + 1;
    } else if (q.have) {
      const std::uint32_t step = rec.sequence - q.last32;  // mod 2^32
      seq = q.value + step;
      if (step > 1) counters_.bump(seq_lost_, step - 1);
    }
    q.have = true;
    q.last32 = rec.sequence;
    q.value = seq;
    // The counter's own time base: Σ ticks / f_counter (latch: unwrapped latch differences).
    Time& t = time_[rec.channel];
    if (rec.kind == io::CounterKind::ticks) t.ticks += rec.value;
    else if (t.have) t.ticks += static_cast<std::uint32_t>(rec.value - t.last_latch);
    t.have = true;
    t.last_latch = rec.value;
    std::uint64_t ts;
    if (opt_.mode == Mode::device) {
      ts = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
    } else {
      last_rel_ns_ = loop_base_ns_ + static_cast<std::uint64_t>(static_cast<double>(t.ticks) / clock_hz() * 1e9);
      ts = replay_anchor_ns() + last_rel_ns_;
      if (!have_first_) { first_ts_ = ts; have_first_ = true; }
    }
    std::uint32_t flags = 0;
    if ((rec.flags & io::kCounterGap) != 0U) flags |= TORSION_SAMPLE_GAP_BEFORE;
    if ((rec.flags & io::kCounterOverflow) != 0U) flags |= TORSION_SAMPLE_SATURATED;
    pending_[tail_++] = torsion_sample{ts, seq, static_cast<double>(rec.value), rec.channel, flags};
  }

  source::HostContext host_;
  Options opt_;
  std::vector<source::ChannelInfo> channels_;
  CounterSet counters_;
  std::size_t bad_records_ = 0, skipped_bytes_ = 0, seq_lost_ = 0, wrong_channel_ = 0, wrong_kind_ = 0, reopens_ = 0,
              header_mismatch_ = 0, loops_ = 0, device_ended_ = 0;
  int fd_ = -1;
  io::CounterStreamDecoder decoder_{true};
  bool header_checked_ = false;
  std::vector<torsion_sample> pending_;
  std::vector<std::uint8_t> bytes_;
  std::size_t head_ = 0, tail_ = 0;
  bool eof_ = false;
  bool is_fifo_ = false;
  std::vector<Seq> seq_;
  std::vector<Time> time_;
  Clock::time_point t0_;
  bool have_first_ = false;
  std::uint64_t first_ts_ = 0, loop_base_ns_ = 0, last_rel_ns_ = 0;  // last_rel_ns_: file time of the last record
};

}  // namespace
}  // namespace torsion::plugins::counter_card

TORSION_SOURCE_PLUGIN(torsion::plugins::counter_card::CounterCardSource, "counter_card", "0.1.0",
                      "counter-card tick-count records from a device, FIFO or recorded file")
