// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a channel does with its samples, as its config section gives it: the encoder that turns
// tick counts into IAS (eq. 40), the ring, the windows, the machine, the chain and the health
// monitor. The daemon document's ChannelConfig and the pipeline's ChannelSpec both carry it, so
// that the one is handed to the other as a whole.

#include <nlohmann/json.hpp>

#include "diag/chain_params.hpp"
#include "diag/health_monitor.hpp"
#include "diag/machine_config.hpp"
#include "encoder/encoder_config.hpp"
#include "io/ring_config.hpp"
#include "io/window_scheduler.hpp"

namespace torsion::daemon::app {

struct ChannelProcessing {
  encoder::EncoderConfig encoder;
  io::RingConfig ring;
  io::WindowConfig window;
  diag::MachineConfig machine;
  diag::ChainParams chain;
  diag::HealthMonitorParams diagnosis;
  // The machine and chain sections as the document gave them (null when absent): what a persisted
  // baseline was taught under (daemon/pipeline/baseline_store.hpp).
  nlohmann::json machine_doc;
  nlohmann::json chain_doc;
};

}  // namespace torsion::daemon::app
