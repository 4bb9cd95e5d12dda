// SPDX-License-Identifier: Apache-2.0
#include "sim_guard.hpp"

#include <sys/statvfs.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sim_output.hpp"

namespace torsion::sim {

namespace {
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}
}  // namespace

std::uint64_t estimated_signal_bytes(const std::string& path, std::uint64_t samples) {
  constexpr std::uint64_t kWavHeader = 44, kCsvRow = 34;  // "%.8f,%.10f\n" up to t = 1e7 s
  return output_format(path) == OutputFormat::wav ? kWavHeader + 4 * samples : kCsvRow * samples;
}

std::uint64_t estimated_edge_bytes(double edges) {
  constexpr double kRow = 30;  // a 12-digit index, line, 10-digit latch, ticks
  const double bytes = edges * kRow;
  return bytes >= 1.8e19 ? UINT64_MAX : static_cast<std::uint64_t>(bytes);
}

std::string human_bytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB"};
  double v = static_cast<double>(bytes);
  std::size_t u = 0;
  while (v >= 1000.0 && u + 1 < std::size(units)) {
    v /= 1000.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

void require_free_space(const std::string& option, const std::string& path, std::uint64_t bytes) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  struct statvfs fs{};
  if (::statvfs(dir.c_str(), &fs) != 0) return;  // a missing directory fails at open, with its own message
  const std::uint64_t free_bytes = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
  if (bytes <= free_bytes) return;
  throw std::invalid_argument(option + " '" + path + "' would need about " + human_bytes(bytes) + " but " +
                              dir.string() + " has only " + human_bytes(free_bytes) +
                              " free: shorten --seconds, lower --rate-hz or write elsewhere");
}

void install_stop_handlers() {
  struct sigaction sa{};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM}) ::sigaction(sig, &sa, nullptr);
}

const std::atomic<bool>& stop_flag() { return g_stop; }
int stop_signal() { return static_cast<int>(g_signal); }

}  // namespace torsion::sim
