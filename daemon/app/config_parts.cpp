// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/config_parts.hpp"

namespace torsion::daemon::app {

namespace {

// A section whose owner's parser is not in this build: keep the object for later, refuse
// anything else. Its keys are not checked here.
[[maybe_unused]] void read_raw(config::ObjectReader& parent, const char* key, nlohmann::json& out) {
  const nlohmann::json* v = parent.raw(key);
  if (v == nullptr) {
    out = nlohmann::json::object();
    return;
  }
  if (!v->is_object()) {
    parent.report(key, "expected an object, got " + config::describe_value(*v));
    return;
  }
  out = *v;
}

// The owner's parse function reads a nested reader and calls finish() itself.
template <class T, class Parse>
[[maybe_unused]] void read_typed(config::ObjectReader& parent, const char* key, T& out, Parse parse) {
  config::ObjectReader r = parent.object(key);
  if (!r.valid()) return;  // not an object: already reported
  parse(r, out);
}

}  // namespace

void read_encoder(config::ObjectReader& parent, const char* key, EncoderSection& out) {
#if TORSIOND_HAVE_ENCODER_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, EncoderSection& o) {
    torsion::encoder::parse_encoder_config(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_ring(config::ObjectReader& parent, const char* key, RingSection& out) {
#if TORSIOND_HAVE_IO_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, RingSection& o) {
    torsion::io::parse_ring_config(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_window(config::ObjectReader& parent, const char* key, WindowSection& out) {
#if TORSIOND_HAVE_IO_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, WindowSection& o) {
    torsion::io::parse_window_config(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_machine(config::ObjectReader& parent, const char* key, MachineSection& out) {
#if TORSIOND_HAVE_DIAG_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, MachineSection& o) {
    torsion::diag::parse_machine_config(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_chain(config::ObjectReader& parent, const char* key, ChainSection& out) {
#if TORSIOND_HAVE_DIAG_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, ChainSection& o) {
    torsion::diag::parse_chain_params(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_diagnosis(config::ObjectReader& parent, const char* key, DiagnosisSection& out) {
#if TORSIOND_HAVE_DIAG_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, DiagnosisSection& o) {
    torsion::diag::parse_health_params(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

void read_dds(config::ObjectReader& parent, const char* key, DdsSection& out) {
#if TORSIOND_HAVE_DDS_CONFIG
  read_typed(parent, key, out, [](config::ObjectReader& r, DdsSection& o) {
    torsion::daemon::dds::parse_dds_config(r, o);
  });
#else
  read_raw(parent, key, out);
#endif
}

}  // namespace torsion::daemon::app
