// SPDX-License-Identifier: Apache-2.0
// torsion-canplay: streams simulated or recorded encoder data onto a CAN interface in the torsion
// wire format (docs/can-wire-format.md), classic or FD, at real-time pace or as fast as the bus
// allows. For rig bring-up and for the vcan tests; `candump -L IF` shows what it sends.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "socketcan/frame_sink.hpp"
#include "io/can_codec.hpp"
#include "io/counter_record.hpp"
#include "model/gearbox_config.hpp"
#include "stream_sources.hpp"

namespace {

using torsion::canplay::Edge;
using torsion::plugins::socketcan::FrameSink;
using torsion::canplay::IasPoint;
namespace io = torsion::io;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Options {
  std::string interface;
  std::string log_path;           // candump -L log instead of an interface ("-" = stdout)
  std::string record_path;        // counter-card stream of the edges instead of frames
  bool fd = false;
  bool brs = false;
  std::string id = "0x120";
  bool extended = false;
  std::string payload = "ticks";  // ticks | ias_f32 | ias_i16
  double scale_rad_s = 1e-3;
  double offset_rad_s = 0.0;
  std::size_t batch = 0;          // edges/samples per frame, 0 = the layout's maximum
  std::string ticks_file;         // recorded counter-card stream instead of the simulator
  std::uint16_t record_channel = 0;
  std::string gearbox;            // gearbox JSON; "" = the paper's gearbox (built-in defaults)
  std::string fault = "none";
  std::uint64_t seed = 1;
  std::uint32_t lines_per_rev = 5000;
  double counter_clock_hz = 80e6;
  double edge_jitter_ns = torsion::encoder::kTypicalEdgeJitterS * 1e9;
  double seconds = 0.0;           // stream time to play, 0 = unlimited (until the file ends / --count)
  std::uint64_t count = 0;        // frames to send, 0 = unlimited
  std::string rate = "realtime";  // realtime | max | <factor>
  std::uint64_t drop_every = 0;   // leave out every Nth frame (a lossy link, for gap tests)
  bool json = false;
};

struct Totals {
  std::uint64_t frames = 0;
  std::uint64_t samples = 0;
  std::uint64_t left_out = 0;       // --drop-every
  std::uint64_t bus_dropped = 0;    // the bus stayed busy past the timeout
  double stream_s = 0.0;
};

class Player {
 public:
  Player(const Options& o, FrameSink& sink, double rate_factor)
      : o_(o), sink_(sink), rate_(rate_factor), start_(std::chrono::steady_clock::now()) {}

  // Sends `f`, which completes at stream time t_s. Returns false when playing should stop.
  bool emit(const io::CanFrame& f, double t_s) {
    if (rate_ > 0.0) {
      const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(t_s / rate_));
      std::this_thread::sleep_until(due);
    }
    ++frame_no_;
    totals.stream_s = t_s;
    if (o_.drop_every > 0 && frame_no_ % o_.drop_every == 0) {
      ++totals.left_out;
    } else if (sink_.send(f)) {
      ++totals.frames;
    } else {
      ++totals.bus_dropped;
    }
    return !(o_.count > 0 && totals.frames + totals.left_out >= o_.count) && !g_stop.load();
  }

  Totals totals;

 private:
  const Options& o_;
  FrameSink& sink_;
  double rate_;
  std::chrono::steady_clock::time_point start_;
  std::uint64_t frame_no_ = 0;
};

io::CanChannelMap channel_map(const Options& o) {
  io::CanChannelMap m;
  std::size_t pos = 0;
  const unsigned long id = std::stoul(o.id, &pos, 0);
  if (pos != o.id.size()) throw std::invalid_argument("--id: not a number: '" + o.id + "'");
  if (id > (o.extended ? 0x1FFFFFFFUL : 0x7FFUL)) {
    throw std::invalid_argument("--id " + o.id + " does not fit a " + (o.extended ? "29" : "11") + "-bit identifier");
  }
  m.can_id = static_cast<std::uint32_t>(id);
  m.extended = o.extended;
  m.fd = o.fd;
  m.brs = o.brs;
  m.payload = o.payload == "ticks" ? io::CanPayload::ticks
              : o.payload == "ias_f32" ? io::CanPayload::ias_f32 : io::CanPayload::ias_i16;
  m.scale_rad_s = o.scale_rad_s;
  m.offset_rad_s = o.offset_rad_s;
  return m;
}

// Writes edges as counter-card "ticks" records (the recording side of --ticks-file).
class Recorder {
 public:
  Recorder(const std::string& path, const Options& o) : out_(path, std::ios::binary) {
    if (!out_) throw std::runtime_error("cannot write " + path);
    io::CounterStreamHeader h;
    h.counter_clock_hz = static_cast<std::uint32_t>(o.counter_clock_hz);
    h.lines_per_rev = o.lines_per_rev;
    h.start_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
    std::array<std::uint8_t, io::kCounterHeaderSize> b{};
    io::encode_counter_header(h, b);
    out_.write(reinterpret_cast<const char*>(b.data()), b.size());
  }
  void edge(const Edge& e) {
    sequence_ += static_cast<std::uint32_t>(e.lost_before);
    io::CounterRecord r;
    r.kind = io::CounterKind::ticks;
    r.sequence = sequence_++;
    r.value = e.ticks;
    r.flags = e.lost_before > 0 ? io::kCounterGap : 0;
    std::array<std::uint8_t, io::kCounterRecordSize> b{};
    io::encode_counter_record(r, b);
    out_.write(reinterpret_cast<const char*>(b.data()), b.size());
    if (!out_) throw std::runtime_error("write error on the recording");
  }

 private:
  std::ofstream out_;
  std::uint32_t sequence_ = 0;
};

template <class Stream>
void record_ticks(const Options& o, Stream& stream, Recorder& rec, Totals& totals) {
  Edge e;
  while (stream.next_edge(e) && !g_stop.load()) {
    if (o.seconds > 0.0 && e.t_s > o.seconds) break;
    rec.edge(e);
    ++totals.samples;
    totals.stream_s = e.t_s;
  }
}

template <class Stream>
void play_ticks(const Options& o, Stream& stream, Player& player) {
  io::CanTickEncoder enc(channel_map(o), o.batch);
  io::CanFrame f;
  Edge e;
  double last_t = 0.0;
  while (stream.next_edge(e)) {
    if (o.seconds > 0.0 && e.t_s > o.seconds) break;
    if (e.lost_before > 0) {  // the recording has a hole: so will the wire sequence
      if (enc.skip(e.lost_before, 0, f) && !player.emit(f, last_t)) return;
    }
    ++player.totals.samples;
    last_t = e.t_s;
    if (enc.push(e.ticks, f) && !player.emit(f, e.t_s)) return;
  }
  if (enc.flush(f)) (void)player.emit(f, last_t);
}

void play_ias(const Options& o, torsion::canplay::SimulatedStream& stream, Player& player) {
  io::CanIasEncoder enc(channel_map(o), o.batch);
  io::CanFrame f;
  IasPoint p;
  std::uint64_t index = 0;
  double last_t = 0.0;
  while (stream.next_ias(p)) {
    if (o.seconds > 0.0 && p.t_s > o.seconds) break;
    ++player.totals.samples;
    last_t = p.t_s;
    if (enc.push(index++, p.speed_rad_s, f) && !player.emit(f, p.t_s)) return;
  }
  if (enc.flush(f)) (void)player.emit(f, last_t);
}

double parse_rate(const std::string& r) {
  if (r == "realtime") return 1.0;
  if (r == "max") return 0.0;
  std::size_t pos = 0;
  const double v = std::stod(r, &pos);
  if (pos != r.size() || !(v > 0.0)) throw std::invalid_argument("--rate must be realtime, max or a factor > 0");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"torsion-canplay: stream simulated or recorded encoder data onto a CAN interface in the torsion "
               "wire format (docs/can-wire-format.md). Watch it with `candump -L <interface>`."};
  auto* dest = app.add_option_group("destination");
  dest->add_option("-i,--interface", o.interface, "SocketCAN interface to send on (e.g. vcan0, can0)");
  dest->add_option("--log", o.log_path, "write a candump -L log instead (\"-\" = stdout)");
  dest->add_option("--record", o.record_path,
                   "write the edges as a counter-card stream (docs/counter-card-format.md) instead of frames, "
                   "for later playing with --ticks-file");
  dest->require_option(1);
  app.add_flag("--fd", o.fd, "send CAN FD frames (up to 50 edges per frame) instead of classic frames");
  app.add_flag("--brs", o.brs, "set the FD bit-rate-switch flag");
  app.add_option("--id", o.id, "CAN identifier (decimal or 0x...)")->capture_default_str();
  app.add_flag("--extended", o.extended, "29-bit identifier");
  app.add_option("--payload", o.payload, "payload kind")
      ->check(CLI::IsMember({"ticks", "ias_f32", "ias_i16"}))->capture_default_str();
  app.add_option("--scale", o.scale_rad_s, "ias_i16: rad/s per count")->capture_default_str();
  app.add_option("--offset", o.offset_rad_s, "ias_i16: rad/s at count 0")->capture_default_str();
  app.add_option("--batch", o.batch, "samples per frame (0 = the most the layout holds)")->capture_default_str();
  app.add_option("--ticks-file", o.ticks_file,
                 "play a recorded counter-card stream (docs/counter-card-format.md) instead of simulating");
  app.add_option("--record-channel", o.record_channel, "channel of the recording to play")->capture_default_str();
  app.add_option("--gearbox", o.gearbox, "gearbox JSON (configs/paper-gearbox.json shape); default: the paper's");
  app.add_option("--fault", o.fault, "simulated fault")
      ->check(CLI::IsMember({"none", "inner", "outer", "ball", "slip"}))->capture_default_str();
  app.add_option("--seed", o.seed, "simulator seed")->capture_default_str();
  app.add_option("--lines-per-rev", o.lines_per_rev, "encoder lines R (simulation)")
      ->check(CLI::Range(1U, 1U << 20))->capture_default_str();
  app.add_option("--counter-clock-hz", o.counter_clock_hz, "counter clock f_counter (simulation)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--edge-jitter-ns", o.edge_jitter_ns, "rms edge-timing noise of the encoder (simulation; 0: ideal)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  app.add_option("--seconds", o.seconds, "stream seconds to play (0 = unlimited)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--count", o.count, "frames to send (0 = unlimited)")->capture_default_str();
  app.add_option("--rate", o.rate, "realtime, max (as fast as the bus allows) or a speed-up factor")
      ->capture_default_str();
  app.add_option("--drop-every", o.drop_every, "leave out every Nth frame (simulates a lossy link)");
  app.add_flag("--json", o.json, "print a JSON summary at the end (stderr when the log goes to stdout)");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (!o.record_path.empty() && (o.seconds == 0.0 || o.payload != "ticks" || !o.ticks_file.empty())) {
      throw std::invalid_argument("--record writes simulated edges: it needs --seconds and --payload ticks");
    }
    if (o.ticks_file.empty() && o.seconds == 0.0 && o.count == 0 && o.rate == "max") {
      throw std::invalid_argument("simulating as fast as possible needs --seconds or --count");
    }
    if (!o.ticks_file.empty() && o.payload != "ticks") {
      throw std::invalid_argument("a recorded counter-card stream can only be sent as --payload ticks");
    }
    const double rate = parse_rate(o.rate);
    std::ofstream log_file;
    std::unique_ptr<FrameSink> sink;
    const std::string if_name = o.interface.empty() ? "can0" : o.interface;
    if (!o.record_path.empty()) {
      sink = torsion::plugins::socketcan::make_log_sink(log_file, if_name);  // unused: nothing is framed
    } else if (!o.log_path.empty()) {
      if (o.log_path != "-") {
        log_file.open(o.log_path);
        if (!log_file) throw std::runtime_error("cannot write " + o.log_path);
      }
      sink = torsion::plugins::socketcan::make_log_sink(o.log_path == "-" ? std::cout : log_file, if_name);
    } else {
      sink = torsion::plugins::socketcan::make_can_sink(o.interface, o.fd);
    }
    Player player(o, *sink, rate);
    const auto wall0 = std::chrono::steady_clock::now();
    if (!o.ticks_file.empty()) {
      torsion::canplay::TickFileStream stream(o.ticks_file, o.record_channel);
      play_ticks(o, stream, player);
    } else {
      torsion::model::GearboxConfig gearbox;
      if (!o.gearbox.empty()) gearbox = torsion::model::load_gearbox_config(o.gearbox);
      torsion::encoder::EncoderConfig enc;
      enc.lines_per_rev = o.lines_per_rev;
      enc.counter_clock_hz = o.counter_clock_hz;
      enc.edge_jitter_s = o.edge_jitter_ns * 1e-9;
      enc.edge_jitter_seed = o.seed;
      torsion::canplay::SimulatedStream stream(gearbox, torsion::canplay::fault_from_name(o.fault), o.seed, enc);
      if (!o.record_path.empty()) {
        Recorder rec(o.record_path, o);
        record_ticks(o, stream, rec, player.totals);
      } else if (o.payload == "ticks") {
        play_ticks(o, stream, player);
      } else {
        play_ias(o, stream, player);
      }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const auto& t = player.totals;
    if (o.json) {
      const nlohmann::json summary = {
          {"frames", t.frames}, {"samples", t.samples}, {"left_out", t.left_out},
          {"bus_dropped", t.bus_dropped}, {"busy_waits", sink->busy_waits()},
          {"stream_s", t.stream_s}, {"wall_s", wall_s}, {"fd", o.fd}, {"payload", o.payload},
          {"interface", o.interface.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.interface)},
          {"source", o.ticks_file.empty() ? "simulator" : "ticks_file"},
          {"fault", o.ticks_file.empty() ? nlohmann::json(o.fault) : nlohmann::json(nullptr)},
          {"record", o.record_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.record_path)}};
      (o.log_path == "-" ? std::cerr : std::cout) << summary.dump() << std::endl;
    }
    return t.bus_dropped > 0 ? 3 : 0;
  } catch (const torsion::config::ConfigError& e) {
    std::cerr << "torsion-canplay: " << e.what() << '\n';
    for (const auto& p : e.problems()) std::cerr << "  " << e.source() << ": " << p.pointer << ": " << p.message << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "torsion-canplay: " << e.what() << '\n';
    return 1;
  }
}
