// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/baseline_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace torsion::daemon::pipeline {
namespace {

using nlohmann::json;

constexpr std::array<const char*, diag::kFaultKinds> kFaultNames = {"inner_race", "outer_race", "ball"};

json taught_under(const ChannelSpec& spec, std::size_t band) {
  json under = {{"machine", spec.machine_doc}, {"chain", spec.chain_doc},
                {"baseline_windows", spec.diagnosis.baseline_windows}};
  const auto& bands = spec.diagnosis.speed_bands;
  if (band < bands.size())  // absent without bands: as version 1 wrote it
    under["band"] = {{"name", bands[band].name}, {"min_hz", bands[band].min_hz}, {"max_hz", bands[band].max_hz}};
  return under;
}

std::string config_hash(const json& under) {
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64: stable, no dependency
  for (const unsigned char c : under.dump()) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

// What differs between the config a baseline was taught under and the running one, or "".
std::string differences(const json& was, const json& now) {
  std::string out;
  for (const char* key : {"machine", "chain", "baseline_windows", "band"}) {
    const json a = was.contains(key) ? was.at(key) : json();
    const json b = now.contains(key) ? now.at(key) : json();
    if (a == b) continue;
    std::string keys;
    if (a.is_object() && b.is_object()) {
      for (const auto& [k, v] : b.items())
        if (!a.contains(k) || a.at(k) != v) keys += (keys.empty() ? "" : ", ") + k;
      for (const auto& [k, v] : a.items())
        if (!b.contains(k)) keys += (keys.empty() ? "" : ", ") + k;
    }
    out += (out.empty() ? "" : "; ") + std::string(key) + " differs" + (keys.empty() ? "" : " (" + keys + ")");
  }
  return out;
}

// Parses the document's baseline; throws std::exception (json type/out_of_range) when malformed.
diag::Baseline read_baseline(const json& doc) {
  diag::Baseline b;
  const json& base = doc.at("baseline");
  b.windows = base.at("windows").get<int>();
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) {
    const json& f = base.at("faults").at(kFaultNames[i]);
    b.mean[i] = f.at("mean_db").get<double>();
    b.m2[i] = f.at("m2").get<double>();
  }
  return b;
}

LoadedBaseline refused(const std::string& path, const std::string& why) {
  LoadedBaseline r;
  r.outcome = LoadedBaseline::Outcome::refused;
  r.message = "baseline " + path + " refused: " + why;
  return r;
}

}  // namespace

std::string baseline_path(const std::string& state_dir, const std::string& channel) {
  return state_dir + "/baseline-" + channel + ".json";
}

std::string baseline_path(const std::string& state_dir, const std::string& channel, const std::string& band) {
  return band.empty() ? baseline_path(state_dir, channel) : state_dir + "/baseline-" + channel + "." + band + ".json";
}

std::string baseline_path(const std::string& state_dir, const ChannelSpec& spec, std::size_t band) {
  const auto& bands = spec.diagnosis.speed_bands;
  return baseline_path(state_dir, spec.name, bands.empty() ? std::string() : bands.at(band).name);
}

std::string pre_band_note(const std::string& state_dir, const ChannelSpec& spec) {
  const std::string path = baseline_path(state_dir, spec.name);
  if (spec.diagnosis.speed_bands.empty() || ::access(path.c_str(), F_OK) != 0) return "";
  return "baseline " + path + " not used: taught over every speed, and the channel now has speed bands (each "
         "teaches in its own)";
}

json baseline_to_json(const ChannelSpec& spec, const diag::Baseline& b, std::size_t band) {
  json faults = json::object();
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) {
    const double sd = b.windows >= 2 ? std::sqrt(b.m2[i] / (b.windows - 1)) : 0.0;
    faults[kFaultNames[i]] = {{"mean_db", b.mean[i]}, {"m2", b.m2[i]}, {"std_db", sd}};
  }
  const json under = taught_under(spec, band);
  return {{"format", "torsion-baseline"}, {"version", kBaselineVersion}, {"channel", spec.name},
          {"taught_under", under}, {"config_hash", config_hash(under)},
          {"baseline", {{"windows", b.windows}, {"faults", faults}}}, {"saved_at", utc_now()}};
}

LoadedBaseline load_baseline(const std::string& state_dir, const ChannelSpec& spec, std::size_t band) noexcept {
  std::string path;
  try {
    path = baseline_path(state_dir, spec, band);
    if (::access(path.c_str(), F_OK) != 0 && errno == ENOENT) return LoadedBaseline{};
    std::ifstream in(path, std::ios::binary);
    if (!in) return refused(path, std::string("cannot open: ") + std::strerror(errno));
    std::stringstream text;
    text << in.rdbuf();
    const json doc = json::parse(text.str(), nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return refused(path, "not a JSON object (damaged or truncated)");
    if (doc.value("format", "") != "torsion-baseline") return refused(path, "\"format\" is not \"torsion-baseline\"");
    const json version = doc.value("version", json());
    const bool pre_band = version == kPreBandBaselineVersion;
    if (version != kBaselineVersion && !pre_band)
      return refused(path, "version " + version.dump() + ", this torsiond reads " + std::to_string(kBaselineVersion) +
                               " (and " + std::to_string(kPreBandBaselineVersion) + " for a channel without bands)");
    if (doc.value("channel", "") != spec.name)
      return refused(path, "taught for channel " + doc.value("channel", json()).dump() + ", not \"" + spec.name + "\"");
    const std::string diff = differences(doc.value("taught_under", json::object()), taught_under(spec, band));
    if (!diff.empty()) return refused(path, "taught under other config: " + diff);
    LoadedBaseline r;
    r.outcome = LoadedBaseline::Outcome::loaded;
    r.baseline = read_baseline(doc);
    if (pre_band) r.message = "pre-band format (version 1), read as the channel's baseline";
    return r;
  } catch (const std::exception& e) {
    return refused(path, std::string("malformed: ") + e.what());
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) fail("cannot create", tmp);
  const auto give_up = [&](const char* what, const std::string& p) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = saved;
    fail(what, p);
  };
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) give_up("cannot write", tmp);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) give_up("cannot fsync", tmp);
  if (::rename(tmp.c_str(), path.c_str()) != 0) give_up("cannot rename onto", path);
  ::close(fd);
  // The rename is durable only once the directory is on disk too.
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

void save_baseline(const std::string& state_dir, const ChannelSpec& spec, const diag::Baseline& b, std::size_t band) {
  write_file_atomic(baseline_path(state_dir, spec, band), baseline_to_json(spec, b, band).dump(2) + "\n");
}

}  // namespace torsion::daemon::pipeline
