// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <spdlog/spdlog.h>

#include "config/json_reader.hpp"
#include "daemon/pipeline/acquisition.hpp"
#include "daemon/pipeline/analysis.hpp"
#include "daemon/pipeline/channel_link.hpp"
#include "daemon/pipeline/clock.hpp"
#include "daemon/pipeline/plugin_loader.hpp"
#include "source/plugin.hpp"

namespace torsion::daemon::pipeline {
namespace {

bool kind_fits(ChannelInput input, torsion_channel_kind kind) noexcept {
  if (input == ChannelInput::ias) return kind == TORSION_CHANNEL_IAS;
  return kind == TORSION_CHANNEL_ENCODER_LATCH || kind == TORSION_CHANNEL_ENCODER_TICKS;
}

io::SampleKind sample_kind(torsion_channel_kind kind) noexcept {
  switch (kind) {
    case TORSION_CHANNEL_ENCODER_LATCH: return io::SampleKind::latch;
    case TORSION_CHANNEL_ENCODER_TICKS: return io::SampleKind::tick_count;
    default: return io::SampleKind::ias;
  }
}

std::string format_rate(double hz) {
  std::ostringstream s;
  s.precision(4);
  s << hz;
  return s.str();
}

struct LoadedSource {
  std::shared_ptr<SourceInstance> instance;  // null: failed
  std::string error;
};

}  // namespace

Pipeline::Pipeline(PipelineConfig cfg, AnalyzerFactory factory) : cfg_(std::move(cfg)) {
  if (cfg_.plugin_dir.empty()) cfg_.plugin_dir = default_plugin_dir();
  config::Problems problems;

  // 1. Plugins: load each module once, create one instance per source.
  std::map<std::string, std::shared_ptr<PluginModule>> modules;
  std::map<std::string, std::string> module_errors;
  std::vector<LoadedSource> loaded(cfg_.sources.size());
  for (std::size_t i = 0; i < cfg_.sources.size(); ++i) {
    const SourceSpec& s = cfg_.sources[i];
    const std::string pointer = s.options_pointer.empty() ? "/sources/" + std::to_string(i) + "/options" : s.options_pointer;
    try {
      auto it = modules.find(s.plugin);
      if (it == modules.end()) {
        if (module_errors.count(s.plugin) != 0U) throw PluginError(module_errors[s.plugin]);
        try {
          it = modules.emplace(s.plugin, PluginModule::load(cfg_.plugin_dir, s.plugin)).first;
        } catch (const PluginError& e) {
          module_errors[s.plugin] = e.what();
          throw;
        }
      }
      loaded[i].instance = std::make_shared<SourceInstance>(it->second, s.name, s.options, pointer, cfg_.data_dir);
    } catch (const PluginError& e) {
      if (!e.problems().empty()) {
        for (const auto& p : e.problems()) problems.add(p.pointer, p.message);
      } else {
        loaded[i].error = e.what();
        spdlog::error("source '{}' disabled: {}", s.name, e.what());
      }
    }
  }

  // 2. Channels: check against what each source declares, build links and analysis.
  open_history();
  results_ = std::make_unique<ResultRing>(cfg_.channels.size(), cfg_.timing.result_ring_capacity);
  std::vector<std::vector<std::shared_ptr<ChannelLink>>> routes(cfg_.sources.size());
  for (std::size_t s = 0; s < cfg_.sources.size(); ++s)
    if (loaded[s].instance) routes[s].assign(loaded[s].instance->channels().size(), nullptr);
  for (std::size_t c = 0; c < cfg_.channels.size(); ++c) {
    ChannelSpec& ch = cfg_.channels[c];
    if (ch.pointer.empty()) ch.pointer = "/channels/" + std::to_string(c);
    if (ch.source >= cfg_.sources.size()) {
      problems.add(ch.pointer + "/source", "names no configured source");
      continue;
    }
    const std::shared_ptr<SourceInstance>& inst = loaded[ch.source].instance;
    torsion_channel_kind kind = ch.input == ChannelInput::ias ? TORSION_CHANNEL_IAS : TORSION_CHANNEL_ENCODER_LATCH;
    double rate_hz = 0.0;
    if (inst) {
      const auto& declared = inst->channels();
      if (ch.source_channel >= declared.size()) {
        problems.add(ch.pointer + "/source_channel",
                     "source '" + cfg_.sources[ch.source].name + "' has " + std::to_string(declared.size()) +
                         " channel(s); index " + std::to_string(ch.source_channel) + " does not exist");
        continue;
      }
      const source::ChannelInfo& d = declared[ch.source_channel];
      if (!kind_fits(ch.input, d.kind)) {
        problems.add(ch.pointer + "/input", std::string("source channel delivers ") + source::channel_kind_name(d.kind) +
                                                ", which does not fit input '" +
                                                (ch.input == ChannelInput::ias ? "ias" : "encoder_ticks") + "'");
        continue;
      }
      if (routes[ch.source][ch.source_channel] != nullptr) {
        problems.add(ch.pointer + "/source_channel", "already read by channel '" +
                                                         routes[ch.source][ch.source_channel]->name + "'");
        continue;
      }
      kind = d.kind;
      rate_hz = d.nominal_rate_hz;
      // eq. 40: an edge period is counted in counter-clock ticks; under 2 ticks per edge the IAS
      // is quantisation noise and the chain makes no windows (issue 13: 2^24 lines at 80 MHz).
      if (ch.input == ChannelInput::encoder_ticks && ch.encoder.counter_clock_hz > 0 &&
          d.nominal_rate_hz > 0.5 * ch.encoder.counter_clock_hz) {
        problems.add(ch.pointer + "/encoder/counter_clock_hz",
                     "source '" + cfg_.sources[ch.source].name + "' delivers " + format_rate(d.nominal_rate_hz) +
                         " edges/s, more than half the counter clock (" + format_rate(ch.encoder.counter_clock_hz) +
                         " Hz): under 2 counts per edge period no speed can be measured (eq. 40); lower the "
                         "lines per revolution or the speed, or raise the clock");
        continue;
      }
      if (ch.input == ChannelInput::encoder_ticks && d.lines_per_rev != 0 &&
          (d.lines_per_rev != ch.encoder.lines_per_rev ||
           std::abs(d.counter_clock_hz - ch.encoder.counter_clock_hz) > 1e-9 * ch.encoder.counter_clock_hz))
        spdlog::warn("channel '{}': source declares R = {}, f_counter = {} Hz but the channel's encoder block says "
                     "R = {}, f_counter = {} Hz; the channel's values are used",
                     ch.name, d.lines_per_rev, d.counter_clock_hz, ch.encoder.lines_per_rev, ch.encoder.counter_clock_hz);
    }
    try {
      links_.push_back(std::make_shared<ChannelLink>(ch.name, ch.ring, sample_kind(kind)));
    } catch (const std::exception& e) {
      problems.add(ch.pointer + "/ring", e.what());
      continue;
    }
    ChannelLink& link = *links_.back();
    if (!inst) link.source_failed.store(true);
    else routes[ch.source][ch.source_channel] = links_.back();
    try {
      channels_.push_back(std::make_unique<ChannelAnalysis>(c, ch, cfg_.sources[ch.source].name, link, *results_,
                                                            factory, rate_hz, cfg_.timing, history_.get()));
    } catch (const std::exception& e) {
      problems.add(ch.pointer, e.what());
    }
  }
  problems.throw_if_any(cfg_.sources.empty() ? "pipeline" : "pipeline (plugins and channels)");

  // 3. Acquisition, one per source (failed ones stay as status carriers).
  for (std::size_t s = 0; s < cfg_.sources.size(); ++s) {
    sources_.push_back(std::make_unique<Acquisition>(cfg_.sources[s], loaded[s].instance, loaded[s].error, routes[s],
                                                     cfg_.timing));
  }
}

Pipeline::~Pipeline() { stop(); }

void Pipeline::open_history() noexcept {
  if (!cfg_.history.enabled || cfg_.state_dir.empty()) return;
  try {
    std::vector<std::string> names;
    for (const ChannelSpec& ch : cfg_.channels) names.push_back(ch.name);
    history_ = std::make_unique<history::HistoryWriter>(cfg_.state_dir, cfg_.history, names);
    spdlog::info("history: {} (every window for {} days, then hourly aggregates for {} months)", history_->path(),
                 cfg_.history.full_resolution_days, cfg_.history.aggregate_months);
  } catch (const std::exception& e) {
    history_.reset();
    try {
      spdlog::error("history disabled, the channels run without it: {}", e.what());
    } catch (...) {
    }
  }
}

void Pipeline::start() {
  if (started_) return;
  started_ = true;
  started_steady_ns_ = steady_ns();
  if (history_) history_->start();
  for (auto& c : channels_) c->start();
  for (auto& s : sources_) s->start();
  spdlog::info("pipeline started: {} source(s), {} channel(s), plugins from {}", sources_.size(), channels_.size(),
               cfg_.plugin_dir);
}

void Pipeline::stop() noexcept {
  if (!started_ || stopped_) return;
  stopped_ = true;
  for (auto& s : sources_) s->request_stop();
  for (auto& s : sources_) s->join();
  for (auto& c : channels_) c->request_stop();
  for (auto& c : channels_) c->join();
  if (history_) history_->stop();  // after the channels: it writes what they queued last
  try {
    spdlog::info("pipeline stopped");
  } catch (...) {
  }
}

std::uint64_t Pipeline::progress() const noexcept {
  if (!channels_.empty()) {
    std::uint64_t m = std::numeric_limits<std::uint64_t>::max();
    for (const auto& c : channels_) m = std::min(m, c->heartbeat());
    return m;
  }
  std::uint64_t sum = 0;
  for (const auto& s : sources_) sum += s->heartbeat();
  return sum;
}

std::chrono::nanoseconds Pipeline::longest_plugin_call() const noexcept {
  std::int64_t longest = 0;
  for (const auto& s : sources_) longest = std::max(longest, s->in_call_for_ns());
  return std::chrono::nanoseconds(longest);
}

StatusSnapshot Pipeline::status() const {
  StatusSnapshot st;
  st.timestamp_ns = realtime_ns();
  st.uptime_s = started_ ? static_cast<double>(steady_ns() - started_steady_ns_) * 1e-9 : 0.0;
  st.progress = progress();
  for (const auto& s : sources_) st.sources.push_back(s->status());
  for (const auto& c : channels_) st.channels.push_back(c->status());
  return st;
}

}  // namespace torsion::daemon::pipeline
