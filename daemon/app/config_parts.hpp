// SPDX-License-Identifier: Apache-2.0
#pragma once
// The sub-sections of the daemon config that other parts own, composed here.
//
// Each section is the owning part's typed struct when its parser is in the build
// (TORSIOND_HAVE_<PART>_CONFIG=1, set by daemon/app/CMakeLists.txt), else the raw JSON object.
// read_<section>() reads key `key` of `parent` through the owner's parse function, so every
// problem comes out with its pointer (e.g. /channels/0/window/hop), or — raw — checks only that
// it is an object.

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"

#ifndef TORSIOND_HAVE_ENCODER_CONFIG
#define TORSIOND_HAVE_ENCODER_CONFIG 0
#endif
#ifndef TORSIOND_HAVE_IO_CONFIG
#define TORSIOND_HAVE_IO_CONFIG 0
#endif
#ifndef TORSIOND_HAVE_DIAG_CONFIG
#define TORSIOND_HAVE_DIAG_CONFIG 0
#endif
#ifndef TORSIOND_HAVE_DDS_CONFIG
#define TORSIOND_HAVE_DDS_CONFIG 0
#endif

#if TORSIOND_HAVE_ENCODER_CONFIG
#include "encoder/encoder_config.hpp"
#endif
#if TORSIOND_HAVE_IO_CONFIG
#include "io/ring_config.hpp"
#include "io/window_scheduler.hpp"
#endif
#if TORSIOND_HAVE_DIAG_CONFIG
#include "diag/chain_params.hpp"
#include "diag/health_monitor.hpp"
#include "diag/machine_config.hpp"
#endif
#if TORSIOND_HAVE_DDS_CONFIG
#include "daemon/dds/dds_config.hpp"
#endif

namespace torsion::daemon::app {

#if TORSIOND_HAVE_ENCODER_CONFIG
using EncoderSection = torsion::encoder::EncoderConfig;
#else
using EncoderSection = nlohmann::json;
#endif
#if TORSIOND_HAVE_IO_CONFIG
using RingSection = torsion::io::RingConfig;
using WindowSection = torsion::io::WindowConfig;
#else
using RingSection = nlohmann::json;
using WindowSection = nlohmann::json;
#endif
#if TORSIOND_HAVE_DIAG_CONFIG
using MachineSection = torsion::diag::MachineConfig;
using ChainSection = torsion::diag::ChainParams;
using DiagnosisSection = torsion::diag::HealthMonitorParams;
#else
using MachineSection = nlohmann::json;
using ChainSection = nlohmann::json;
using DiagnosisSection = nlohmann::json;
#endif
#if TORSIOND_HAVE_DDS_CONFIG
using DdsSection = torsion::daemon::dds::DdsConfig;
#else
using DdsSection = nlohmann::json;
#endif

// Which sections are typed in this build, for the start-up log and --version.
struct ConfigPartsPresent {
  bool encoder = TORSIOND_HAVE_ENCODER_CONFIG != 0;
  bool io = TORSIOND_HAVE_IO_CONFIG != 0;
  bool diag = TORSIOND_HAVE_DIAG_CONFIG != 0;
  bool dds = TORSIOND_HAVE_DDS_CONFIG != 0;
};

void read_encoder(config::ObjectReader& parent, const char* key, EncoderSection& out);
void read_ring(config::ObjectReader& parent, const char* key, RingSection& out);
void read_window(config::ObjectReader& parent, const char* key, WindowSection& out);
void read_machine(config::ObjectReader& parent, const char* key, MachineSection& out);
void read_chain(config::ObjectReader& parent, const char* key, ChainSection& out);
void read_diagnosis(config::ObjectReader& parent, const char* key, DiagnosisSection& out);
void read_dds(config::ObjectReader& parent, const char* key, DdsSection& out);

}  // namespace torsion::daemon::app
