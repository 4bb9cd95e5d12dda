// SPDX-License-Identifier: Apache-2.0
#pragma once
// What keeps a long torsion-sim run from hurting the machine or leaving a broken file:
// a free-space check before anything is written, and SIGINT/SIGTERM turned into a clean stop
// (the run ends between blocks, the WAV header is finished, the sidecar says it was cut short).
#include <atomic>
#include <cstdint>
#include <string>

namespace torsion::sim {

// Bytes a signal file of `samples` samples takes: float32 WAV (4 a sample + a 44-byte header)
// or CSV (one "t,speed" row of at most ~34 bytes with torsion-sim's formats).
std::uint64_t estimated_signal_bytes(const std::string& path, std::uint64_t samples);

// Bytes an --edges CSV of `edges` rows takes ("index,line,latch,ticks", ~30 bytes a row).
std::uint64_t estimated_edge_bytes(double edges);

// Throws std::invalid_argument (exit 2) when `bytes` exceed the free space (statvfs, as an
// unprivileged user may use it) of the file system `path` would be written to, naming the
// option, the size needed and the space free.
void require_free_space(const std::string& option, const std::string& path, std::uint64_t bytes);

// "12.3 GB", "512 kB": sizes as a person reads them (powers of 1000).
std::string human_bytes(std::uint64_t bytes);

// SIGINT and SIGTERM set the flag (and remember which signal) instead of killing the process.
void install_stop_handlers();
const std::atomic<bool>& stop_flag();
int stop_signal();  // 0 until a signal arrived

}  // namespace torsion::sim
