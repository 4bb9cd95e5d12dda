// SPDX-License-Identifier: Apache-2.0
#include "model/gearbox_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "model/planetary_model.hpp"
#include "model/steady_state.hpp"

namespace torsion::model {

namespace {
// A growing spall's depth is updated this often (simulated s): growth rates of mm per hour move it by
// nanometres in that time, and each update costs one right-hand side.
constexpr double kGrowthUpdateS = 0.01;

// Platform-independent random numbers: mt19937_64 is fully specified by the standard; the
// conversions below are written out so no library distribution changes the stream.
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0); }
double normal(std::mt19937_64& g) {
  double u1 = uniform01(g);
  if (u1 < 1e-300) u1 = 1e-300;
  const double u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}
}  // namespace

class GearboxSimulator::Impl {
 public:
  Impl(const GearboxConfig& cfg, const FaultConfig& faults, std::uint64_t seed)
      : config_(cfg), faults_(faults), model_(validated(cfg, faults)), rng_(seed) {
    const auto t0 = std::chrono::steady_clock::now();
    config_.faults = faults_;
    const SteadyState st = solve_steady_state(model_);
    y_ = st.y;
    stats_.static_speed_rad_s = st.speed_rad_s;
    zones_.clear();
    for (int i = 0; i < model_.planets(); ++i) zones_.push_back(model_.load_zone(y_.data(), i));
    std::vector<PlanetaryModel::Spall> spalls;
    for (auto& s : faults_.spalls) {
      spalls.push_back(model_.resolve(s, y_.data()));
      spalls.back().active = s.onset_s <= 0;  // a later fault is not there yet, not even in the modes
      if (!s.angle_rad) {  // report the resolved default
        const auto& r = spalls.back();
        s.angle_rad = s.kind == FaultKind::ball ? 0.0
                                                : zones_[static_cast<std::size_t>(s.planet - 1)].angle_rad -
                                                      r.width_rad / 2;
      }
    }
    model_.set_spalls(std::move(spalls));
    const ModeSummary modes = linear_modes(model_, y_);
    stats_.highest_mode_hz = modes.highest_mode_hz;
    const auto& sim = config_.simulation;
    double dt = sim.time_step_s > 0 ? sim.time_step_s
                                    : std::min(sim.max_time_step_s, sim.stability_safety * modes.rk4_stable_step_s);
    if (!(dt > 0)) dt = sim.max_time_step_s;
    dt_ = dt;
    stats_.time_step_s = dt_;
    const std::size_t ns = y_.size();
    k1_.resize(ns);
    k2_.resize(ns);
    k3_.resize(ns);
    k4_.resize(ns);
    tmp_.resize(ns);
    const auto settle_steps = static_cast<std::uint64_t>(std::llround(sim.settle_s / dt_));
    t_origin_ = static_cast<double>(settle_steps) * dt_;
    setup_slip();
    setup_schedule();
    for (std::uint64_t s = 0; s < settle_steps; ++s) step();
    if (!k1_valid_) evaluate_k1();
    end_ = point();
    prev_ = end_;
    last_ = {0.0, end_.angle, end_.speed};
    stats_.startup_rhs_evals = stats_.rhs_evals;
    stats_.startup_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Samples fall between steps: cubic Hermite interpolation of the carrier angle (from angle and
  // speed at both step ends) and of the speed (from speed and acceleration; the acceleration at a
  // step's end is the next step's first stage, so it costs nothing).
  std::size_t produce(std::span<CarrierSample> out) noexcept {
    const double rate = config_.simulation.output_rate_hz;
    for (auto& s : out) {
      const double rel = static_cast<double>(sample_index_) / rate;
      const double ts = t_origin_ + rel;
      ++sample_index_;
      while (!frozen_ && end_.t < ts - 1e-9 * dt_) {
        prev_ = end_;
        step();
        if (!frozen_) end_ = point();
      }
      if (frozen_) {
        last_.t_s = rel;
        s = last_;
        continue;
      }
      const double h = end_.t - prev_.t;
      if (end_.t - ts <= 1e-9 * dt_ || h <= 0) {
        last_ = {rel, end_.angle, end_.speed};
      } else {
        const double u = (ts - prev_.t) / h, u2 = u * u, u3 = u2 * u;
        const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        last_ = {rel, h00 * prev_.angle + h10 * h * prev_.speed + h01 * end_.angle + h11 * h * end_.speed,
                 h00 * prev_.speed + h10 * h * prev_.accel + h01 * end_.speed + h11 * h * end_.accel};
      }
      s = last_;
    }
    return out.size();
  }

  double time_s() const noexcept { return static_cast<double>(sample_index_) / config_.simulation.output_rate_hz; }

  void set_input_torque(double torque_n_m) noexcept {
    model_.set_input_torque(torque_n_m);
    k1_valid_ = false;  // the cached first stage holds the old torque
  }

  GearboxConfig config_;
  FaultConfig faults_;
  PlanetaryModel model_;
  std::mt19937_64 rng_;
  std::vector<double> y_, k1_, k2_, k3_, k4_, tmp_;
  std::vector<LoadZone> zones_;
  SimulatorStats stats_;
  double dt_ = 0;
  std::uint64_t sample_index_ = 0, step_index_ = 0;
  double t_origin_ = 0;  // integration time of output sample 0 (end of the start-up transient)
  struct Point {
    double t = 0, angle = 0, speed = 0, accel = 0;
  };
  Point prev_, end_;
  bool k1_valid_ = false;
  CarrierSample last_;
  // Slippage.
  std::vector<int> slip_planets_;
  std::uint64_t steps_per_slip_ = 0;
  double slip_keep_ = 0, slip_sigma_ = 0;
  bool slip_active_ = false;
  std::uint64_t slip_start_step_ = 0;  // the step that drew the first offsets (or will)
  bool frozen_ = false;
  // The fault schedule: spalls that appear later or grow, and a slip that starts later. Nothing
  // here runs per step but one comparison with next_event_step_.
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};
  struct Timed {
    std::size_t spall = 0;         // index into faults_.spalls and the model's spalls
    std::uint64_t onset_step = 0;  // first step it acts in
  };
  std::vector<Timed> timed_;
  std::uint64_t next_event_step_ = kNever;
  std::uint64_t growth_steps_ = 1;  // steps between depth updates of a growing spall
  double depth_cap_m_ = 0;          // the ball radius: what the model accepts as a spall

 private:
  static const GearboxConfig& validated(const GearboxConfig& c, const FaultConfig& faults) {
    GearboxConfig full = c;
    full.faults = faults;
    config::Problems problems;
    validate_gearbox_config(full, problems);
    problems.throw_if_any("gearbox configuration");
    return c;
  }

  // The first step at or after output time t_s (step k integrates from k·dt − t_origin).
  [[nodiscard]] std::uint64_t step_at(double t_s) const noexcept {
    if (t_s <= 0) return 0;
    return static_cast<std::uint64_t>(std::ceil((t_origin_ + t_s) / dt_ - 1e-9));
  }

  void setup_slip() {
    const auto& slip = faults_.slip;
    if (slip.model == SlipModel::none || slip.amplitude_rad <= 0) return;
    if (slip.planets.empty()) {
      for (int i = 0; i < model_.planets(); ++i) slip_planets_.push_back(i);
    } else {
      for (int p : slip.planets) slip_planets_.push_back(p - 1);
    }
    steps_per_slip_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1.0 / (slip.update_hz * dt_))));
    const double period = static_cast<double>(steps_per_slip_) * dt_;
    slip_sigma_ = slip.amplitude_rad / std::sqrt(12.0);  // std of the paper's (0.5 - rand)·Φ_slip
    slip_keep_ = std::exp(-period / slip.correlation_time_s);
    slip_start_step_ = step_at(slip.onset_s);
    if (slip.onset_s <= 0) start_slip();  // else at its step (apply_schedule)
  }

  // The slip's first offsets; it is redrawn every steps_per_slip_ steps from here on.
  void start_slip() noexcept {
    const auto& slip = faults_.slip;
    slip_active_ = true;
    for (int p : slip_planets_) {
      double* off = model_.ball_offsets(p);
      for (int j = 0; j < model_.balls(); ++j) {
        off[j] = slip.model == SlipModel::jitter ? (0.5 - uniform01(rng_)) * slip.amplitude_rad
                                                 : slip_sigma_ * normal(rng_);
      }
      model_.refresh_ball_offsets(p);
    }
  }

  // Spalls with a time course, and a late slip, become events on the step counter.
  void setup_schedule() {
    depth_cap_m_ = config_.bearing.geometry.element_diameter_m / 2;
    growth_steps_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(kGrowthUpdateS / dt_)));
    for (std::size_t i = 0; i < faults_.spalls.size(); ++i) {
      const auto& s = faults_.spalls[i];
      if (s.onset_s > 0 || s.growth_m_per_s > 0) timed_.push_back({i, step_at(s.onset_s)});
    }
    if (!timed_.empty() || (!slip_active_ && !slip_planets_.empty())) next_event_step_ = 0;
  }

  // At next_event_step_: switches on what is due, deepens what grows, and finds the next event.
  void apply_schedule() noexcept {
    const double t = static_cast<double>(step_index_) * dt_ - t_origin_;
    std::uint64_t next = kNever;
    for (const Timed& e : timed_) {
      if (step_index_ < e.onset_step) {
        next = std::min(next, e.onset_step);
        continue;
      }
      const SpallConfig& cfg = faults_.spalls[e.spall];
      const double depth = std::min(spall_depth_at(cfg, t), depth_cap_m_);
      model_.set_spall_state(e.spall, true, depth);
      // Deeper than the geometry lets the ball drop (or than a spall can be): nothing changes any more.
      const bool saturated = depth >= depth_cap_m_ || depth >= model_.spalls()[e.spall].limit_m;
      if (cfg.growth_m_per_s > 0 && !saturated) next = std::min(next, step_index_ + growth_steps_);
    }
    if (!slip_active_ && !slip_planets_.empty()) {
      if (step_index_ >= slip_start_step_) start_slip();
      else next = std::min(next, slip_start_step_);
    }
    next_event_step_ = next;
  }

  void update_slip() noexcept {
    const auto& slip = faults_.slip;
    const double innov = slip_sigma_ * std::sqrt(1 - slip_keep_ * slip_keep_);
    for (int p : slip_planets_) {
      double* off = model_.ball_offsets(p);
      for (int j = 0; j < model_.balls(); ++j) {
        off[j] = slip.model == SlipModel::jitter ? (0.5 - uniform01(rng_)) * slip.amplitude_rad
                                                 : slip_keep_ * off[j] + innov * normal(rng_);
      }
      model_.refresh_ball_offsets(p);
    }
  }

  void evaluate_k1() noexcept {
    model_.rhs(y_.data(), k1_.data());
    ++stats_.rhs_evals;
    k1_valid_ = true;
  }

  [[nodiscard]] Point point() const noexcept {
    const std::size_t n = model_.dof();
    return {static_cast<double>(step_index_) * dt_, y_[PlanetaryModel::kThetaCarrier],
            y_[n + PlanetaryModel::kThetaCarrier], k1_[n + PlanetaryModel::kThetaCarrier]};
  }

  // Classic fourth-order Runge-Kutta, fixed step (docs/model.md: why). The first stage of a step
  // is the last evaluation of the previous one (its end state), unless the slip changed between.
  void step() noexcept {
    if (frozen_) return;
    if (step_index_ >= next_event_step_) {
      apply_schedule();
      k1_valid_ = false;
    }
    if (slip_active_ && step_index_ % steps_per_slip_ == 0 && step_index_ > slip_start_step_) {
      update_slip();
      k1_valid_ = false;
    }
    if (!k1_valid_) evaluate_k1();
    const std::size_t ns = y_.size();
    const double h = dt_;
    double* y = y_.data();
    double* t = tmp_.data();
    for (std::size_t i = 0; i < ns; ++i) t[i] = y[i] + 0.5 * h * k1_[i];
    model_.rhs(t, k2_.data());
    for (std::size_t i = 0; i < ns; ++i) t[i] = y[i] + 0.5 * h * k2_[i];
    model_.rhs(t, k3_.data());
    for (std::size_t i = 0; i < ns; ++i) t[i] = y[i] + h * k3_[i];
    model_.rhs(t, k4_.data());
    bool finite = true;
    for (std::size_t i = 0; i < ns; ++i) {
      t[i] = y[i] + h / 6.0 * (k1_[i] + 2 * k2_[i] + 2 * k3_[i] + k4_[i]);
      finite = finite && std::isfinite(t[i]);
    }
    stats_.rhs_evals += 3;
    ++stats_.steps;
    ++step_index_;
    if (!finite) {
      ++stats_.nonfinite_events;
      frozen_ = true;  // keep the last finite state; produce() repeats the last sample
      return;
    }
    std::copy(t, t + ns, y);
    evaluate_k1();  // first stage of the next step, and the acceleration for the interpolation
  }
};

GearboxSimulator::GearboxSimulator(const GearboxConfig& config, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(config, config.faults, seed)) {}
GearboxSimulator::GearboxSimulator(const GearboxConfig& config, const FaultConfig& faults, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(config, faults, seed)) {}
GearboxSimulator::~GearboxSimulator() = default;
GearboxSimulator::GearboxSimulator(GearboxSimulator&&) noexcept = default;
GearboxSimulator& GearboxSimulator::operator=(GearboxSimulator&&) noexcept = default;

std::size_t GearboxSimulator::produce(std::span<CarrierSample> out) noexcept { return impl_->produce(out); }
double GearboxSimulator::sample_rate_hz() const noexcept { return impl_->config_.simulation.output_rate_hz; }
double GearboxSimulator::time_s() const noexcept { return impl_->time_s(); }
void GearboxSimulator::set_input_torque(double torque_n_m) noexcept { impl_->set_input_torque(torque_n_m); }
const SimulatorStats& GearboxSimulator::stats() const noexcept { return impl_->stats_; }
const GearboxConfig& GearboxSimulator::config() const noexcept { return impl_->config_; }
const FaultConfig& GearboxSimulator::faults() const noexcept { return impl_->faults_; }

LoadZone GearboxSimulator::load_zone(int planet) const {
  if (planet < 1 || planet > impl_->model_.planets()) throw std::out_of_range("load_zone: no such planet");
  return impl_->zones_[static_cast<std::size_t>(planet - 1)];
}

PlanetaryFrequencies GearboxSimulator::frequencies() const {
  return planetary_frequencies(impl_->config_.teeth, impl_->config_.bearing.geometry,
                               impl_->stats_.static_speed_rad_s / (2 * std::numbers::pi));
}

SpallState GearboxSimulator::spall_state(std::size_t index) const {
  const auto& spalls = impl_->model_.spalls();
  if (index >= spalls.size()) throw std::out_of_range("spall_state: no such spall");
  const auto& s = spalls[index];
  SpallState out;
  out.active = s.active;
  if (!s.active) return out;
  const double t = static_cast<double>(impl_->step_index_) * impl_->dt_ - impl_->t_origin_;
  out.depth_m = std::min(spall_depth_at(impl_->faults_.spalls[index], t), impl_->config_.bearing.geometry.element_diameter_m / 2);
  out.relief_m = s.kind == FaultKind::ball ? std::max(s.outer_drop_m, s.inner_drop_m) : s.drop_m;
  return out;
}

double GearboxSimulator::total_energy_j() const noexcept { return impl_->model_.energy(impl_->y_.data()); }
double GearboxSimulator::external_work_j() const noexcept { return impl_->y_.back(); }

}  // namespace torsion::model
