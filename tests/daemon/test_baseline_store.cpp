// SPDX-License-Identifier: Apache-2.0
// Persisted baselines (daemon/pipeline/baseline_store.hpp, diag::HealthMonitor::adopt_baseline,
// the DiagAnalyzer's restore, torsiond --reteach): saved → restored without teach-in and judging
// alike; refused (and taught afresh) when the config differs or the file is damaged; atomic writes.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "daemon/app/state_dir.hpp"
#include "daemon/pipeline/baseline_store.hpp"
#include "daemon/pipeline/window_analyzer.hpp"
#include "tests/support/paper_channel.hpp"

namespace fs = std::filesystem;
using namespace torsion;
using daemon::pipeline::LoadedBaseline;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "torsion-baseline-XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

diag::WindowResult window(std::uint64_t seq, double inner_db) {
  diag::WindowResult w;
  w.sequence = seq;
  w.diagnosis.state = diag::DiagnosisState::healthy;
  w.diagnosis.scores_db = {inner_db, 1.0 + 0.1 * static_cast<double>(seq % 3), 0.5};
  return w;
}

daemon::pipeline::ChannelSpec persisted_channel(const std::string& dir) {
  auto c = test::paper_carrier_channel("carrier", 0);
  c.diagnosis.use_baseline = true;
  c.diagnosis.baseline_windows = 5;
  c.diagnosis.hysteresis_windows = 2;
  c.machine_doc = {{"shaft_speed_hz", 4.377}};
  c.chain_doc = {{"envelope", {{"band", "auto"}}}};
  c.state_dir = dir;
  return c;
}

diag::HealthMonitor taught_monitor(const daemon::pipeline::ChannelSpec& c) {
  diag::HealthMonitor m(c.diagnosis, c.chain.classifier);
  for (std::uint64_t i = 0; i < 5; ++i) m.update(window(i, 2.0 + 0.3 * static_cast<double>(i)));
  return m;
}

std::unique_ptr<daemon::pipeline::WindowAnalyzer> analyzer(const daemon::pipeline::ChannelSpec& c) {
  daemon::pipeline::AnalyzerSetup s;
  s.spec = &c;
  s.window_samples = 4096;
  s.sample_rate_hz = 20000.0;
  return daemon::pipeline::make_diag_analyzer(s);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(BaselineStore, SavedBaselineIsRestoredWithoutTeachInAndJudgesAlike) {
  TempDir dir;
  const auto spec = persisted_channel(dir.path.string());
  diag::HealthMonitor first = taught_monitor(spec);
  ASSERT_FALSE(first.teaching());
  daemon::pipeline::save_baseline(spec.state_dir, spec, first.baseline());

  const LoadedBaseline got = daemon::pipeline::load_baseline(spec.state_dir, spec);
  ASSERT_EQ(got.outcome, LoadedBaseline::Outcome::loaded) << got.message;
  diag::HealthMonitor second(spec.diagnosis, spec.chain.classifier);
  ASSERT_TRUE(second.adopt_baseline(got.baseline));
  EXPECT_FALSE(second.teaching());
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) {
    EXPECT_DOUBLE_EQ(second.thresholds()[i], first.thresholds()[i]);
  }
  // The same windows after teach-in: both reach the same verdict (a strong inner-race score).
  for (std::uint64_t i = 10; i < 14; ++i) {
    first.update(window(i, 30.0));
    second.update(window(i, 30.0));
  }
  EXPECT_EQ(first.state(), diag::DiagnosisState::inner_race);
  EXPECT_EQ(second.state(), first.state());
}

TEST(BaselineStore, AnalyzerLoadsTheSavedBaselineAndSkipsTeachIn) {
  TempDir dir;
  const auto spec = persisted_channel(dir.path.string());
  EXPECT_EQ(analyzer(spec)->baseline_info().state, "teaching");  // no file yet
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_monitor(spec).baseline());
  const auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "loaded");
  EXPECT_EQ(info.note, "");
  const auto doc = nlohmann::json::parse(read(dir.path / "baseline-carrier.json"));
  EXPECT_EQ(doc["version"], daemon::pipeline::kBaselineVersion);
  EXPECT_EQ(doc["channel"], "carrier");
  EXPECT_EQ(doc["taught_under"]["chain"], spec.chain_doc);
  EXPECT_EQ(doc["baseline"]["windows"], 5);
}

TEST(BaselineStore, ChangedChainConfigIsRefusedNamingFileAndDifference) {
  TempDir dir;
  auto spec = persisted_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_monitor(spec).baseline());
  spec.chain_doc["envelope"]["band"] = "kurtogram";
  const LoadedBaseline got = daemon::pipeline::load_baseline(spec.state_dir, spec);
  EXPECT_EQ(got.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(got.message.find((dir.path / "baseline-carrier.json").string()), std::string::npos) << got.message;
  EXPECT_NE(got.message.find("chain differs (envelope)"), std::string::npos) << got.message;
  const auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_EQ(info.note, got.message);
}

TEST(BaselineStore, ChangedMachineOrBaselineWindowsOrChannelIsRefused) {
  TempDir dir;
  auto spec = persisted_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_monitor(spec).baseline());
  auto machine = spec;
  machine.machine_doc["shaft_speed_hz"] = 5.0;
  EXPECT_NE(daemon::pipeline::load_baseline(spec.state_dir, machine).message.find("machine differs (shaft_speed_hz)"),
            std::string::npos);
  auto windows = spec;
  windows.diagnosis.baseline_windows = 6;
  EXPECT_NE(daemon::pipeline::load_baseline(spec.state_dir, windows).message.find("baseline_windows differs"),
            std::string::npos);
  // Another channel's file copied over this one's.
  fs::copy_file(dir.path / "baseline-carrier.json", dir.path / "baseline-other.json");
  auto other = spec;
  other.name = "other";
  EXPECT_NE(daemon::pipeline::load_baseline(spec.state_dir, other).message.find("taught for channel \"carrier\""),
            std::string::npos);
}

TEST(BaselineStore, TruncatedOrCorruptFileIsRefusedAndTaughtAfresh) {
  TempDir dir;
  const auto spec = persisted_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_monitor(spec).baseline());
  const fs::path file = dir.path / "baseline-carrier.json";
  const std::string text = read(file);
  std::ofstream(file, std::ios::trunc) << text.substr(0, text.size() / 2);
  LoadedBaseline got = daemon::pipeline::load_baseline(spec.state_dir, spec);
  EXPECT_EQ(got.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(got.message.find("damaged or truncated"), std::string::npos) << got.message;
  EXPECT_EQ(analyzer(spec)->baseline_info().state, "teaching");

  auto doc = nlohmann::json::parse(text);
  doc["baseline"]["faults"]["ball"]["mean_db"] = "loud";
  std::ofstream(file, std::ios::trunc) << doc.dump();
  got = daemon::pipeline::load_baseline(spec.state_dir, spec);
  EXPECT_EQ(got.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(got.message.find("malformed"), std::string::npos) << got.message;

  doc = nlohmann::json::parse(text);
  doc["baseline"]["faults"]["ball"]["m2"] = -1.0;  // parses, but no monitor may take it
  std::ofstream(file, std::ios::trunc) << doc.dump();
  const auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_NE(info.note.find("do not fit"), std::string::npos) << info.note;
}

TEST(BaselineStore, FailedWriteLeavesNoPartialFileAndKeepsTheOldOne) {
  TempDir dir;
  const fs::path target = dir.path / "blocked";
  fs::create_directories(target / "inside");  // rename onto a non-empty directory fails
  EXPECT_THROW(daemon::pipeline::write_file_atomic(target.string(), "new"), std::runtime_error);
  for (const auto& e : fs::directory_iterator(dir.path)) EXPECT_EQ(e.path().filename(), "blocked");

  const fs::path good = dir.path / "kept";
  daemon::pipeline::write_file_atomic(good.string(), "old");
  EXPECT_THROW(daemon::pipeline::write_file_atomic((dir.path / "missing" / "x").string(), "new"), std::runtime_error);
  EXPECT_EQ(read(good), "old");
}

TEST(BaselineStore, ReteachRemovesTheBaselineAndTheChannelTeachesInAfresh) {
  TempDir dir;
  const auto spec = persisted_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_monitor(spec).baseline());
  auto doc = nlohmann::json::parse(read(fs::path(TORSION_SOURCE_DIR) / "configs" / "torsiond.json"));
  doc["state_dir"] = dir.path.string();
  doc["channels"][0]["name"] = "carrier";
  const fs::path cfg = dir.path / "torsiond.json";
  std::ofstream(cfg) << doc.dump(2);

  std::ostringstream out, err;
  EXPECT_EQ(daemon::app::run_reteach("nosuch", cfg.string(), out, err), 2);
  EXPECT_NE(err.str().find("no channel named \"nosuch\""), std::string::npos) << err.str();
  EXPECT_TRUE(fs::exists(dir.path / "baseline-carrier.json"));

  EXPECT_EQ(daemon::app::run_reteach("carrier", cfg.string(), out, err), 0) << err.str();
  EXPECT_NE(out.str().find("no running torsiond"), std::string::npos) << out.str();
  EXPECT_FALSE(fs::exists(dir.path / "baseline-carrier.json"));
  const auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_NE(info.note.find("re-teach requested"), std::string::npos) << info.note;
  EXPECT_FALSE(fs::exists(dir.path / "reteach-carrier"));  // consumed: the next start loads what it teaches
}

TEST(BaselineStore, StateDirDefaultsToStateDirectoryEnvironment) {
  ::setenv("STATE_DIRECTORY", "/var/lib/torsion:/var/lib/other", 1);
  config::Problems problems;
  auto doc = nlohmann::json::parse(read(fs::path(TORSION_SOURCE_DIR) / "configs" / "torsiond.json"));
  EXPECT_EQ(daemon::app::parse_daemon_config(doc, problems).state_dir, "/var/lib/torsion");
  doc["state_dir"] = "/srv/torsion";
  EXPECT_EQ(daemon::app::parse_daemon_config(doc, problems).state_dir, "/srv/torsion");
  ::unsetenv("STATE_DIRECTORY");
  doc.erase("state_dir");
  EXPECT_EQ(daemon::app::parse_daemon_config(doc, problems).state_dir, "");
  EXPECT_TRUE(problems.empty());
}

// ---- Operating states (issue 11, item 3): one file per channel and speed band ----

namespace {

daemon::pipeline::ChannelSpec banded_channel(const std::string& dir) {
  auto c = persisted_channel(dir);
  c.diagnosis.speed_bands = {{"low", 3.4, 4.0}, {"high", 4.0, 4.8}};
  return c;
}

diag::Baseline taught_band(const daemon::pipeline::ChannelSpec& c, double speed_hz, double inner_db) {
  diag::HealthMonitor m(c.diagnosis, c.chain.classifier);
  for (std::uint64_t i = 0; i < 5; ++i) {
    auto w = window(i, inner_db + 0.1 * static_cast<double>(i));
    w.reference_speed_hz = speed_hz;
    m.update(w);
  }
  const std::size_t band = diag::band_of(c.diagnosis.speed_bands, speed_hz).value();
  EXPECT_FALSE(m.teaching(band));
  return m.baseline(band);
}

}  // namespace

TEST(BaselineStore, EachSpeedBandHasItsOwnFileRefusedForAnotherBand) {
  TempDir dir;
  const auto spec = banded_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_band(spec, 3.6, 2.0), 0);
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_band(spec, 4.4, 9.0), 1);
  ASSERT_TRUE(fs::exists(dir.path / "baseline-carrier.low.json"));
  ASSERT_TRUE(fs::exists(dir.path / "baseline-carrier.high.json"));
  EXPECT_FALSE(fs::exists(dir.path / "baseline-carrier.json"));
  const auto doc = nlohmann::json::parse(read(dir.path / "baseline-carrier.high.json"));
  EXPECT_EQ(doc["version"], 2);
  EXPECT_EQ(doc["taught_under"]["band"]["name"], "high");
  EXPECT_DOUBLE_EQ(doc["taught_under"]["band"]["min_hz"].get<double>(), 4.0);
  const LoadedBaseline low = daemon::pipeline::load_baseline(spec.state_dir, spec, 0);
  const LoadedBaseline high = daemon::pipeline::load_baseline(spec.state_dir, spec, 1);
  ASSERT_EQ(low.outcome, LoadedBaseline::Outcome::loaded) << low.message;
  ASSERT_EQ(high.outcome, LoadedBaseline::Outcome::loaded) << high.message;
  EXPECT_NEAR(low.baseline.mean[0], 2.2, 1e-12);
  EXPECT_NEAR(high.baseline.mean[0], 9.2, 1e-12);
  auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "loaded");
  EXPECT_EQ(info.note, "low loaded, high loaded");

  // A band whose edges moved does not keep its baseline; the other band does.
  auto moved = spec;
  moved.diagnosis.speed_bands[1].max_hz = 5.0;
  const LoadedBaseline refused = daemon::pipeline::load_baseline(spec.state_dir, moved, 1);
  EXPECT_EQ(refused.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(refused.message.find("band differs (max_hz)"), std::string::npos) << refused.message;
  info = analyzer(moved)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_NE(info.note.find("low loaded, high teaching"), std::string::npos) << info.note;
  // One band's file under another band's name.
  fs::copy_file(dir.path / "baseline-carrier.low.json", dir.path / "baseline-carrier.high.json",
                fs::copy_options::overwrite_existing);
  const LoadedBaseline swapped = daemon::pipeline::load_baseline(spec.state_dir, spec, 1);
  EXPECT_EQ(swapped.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(swapped.message.find("band differs (max_hz, min_hz, name)"), std::string::npos) << swapped.message;
}

TEST(BaselineStore, PreBandFileIsReadWithoutBandsAndSetAsideWithThem) {
  TempDir dir;
  const auto plain = persisted_channel(dir.path.string());
  auto v1 = daemon::pipeline::baseline_to_json(plain, taught_monitor(plain).baseline());
  v1["version"] = 1;  // as a torsiond before speed bands wrote it: no "band" in taught_under
  ASSERT_FALSE(v1["taught_under"].contains("band"));
  std::ofstream(dir.path / "baseline-carrier.json") << v1.dump(2);
  const LoadedBaseline got = daemon::pipeline::load_baseline(plain.state_dir, plain);
  ASSERT_EQ(got.outcome, LoadedBaseline::Outcome::loaded) << got.message;
  EXPECT_NE(got.message.find("pre-band format (version 1)"), std::string::npos) << got.message;
  EXPECT_EQ(analyzer(plain)->baseline_info().state, "loaded");

  // With bands the whole-speed-range baseline fits none of them: each band teaches in, and says why.
  const auto banded = banded_channel(dir.path.string());
  EXPECT_NE(daemon::pipeline::pre_band_note(banded.state_dir, banded).find("taught over every speed"),
            std::string::npos);
  const auto info = analyzer(banded)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_NE(info.note.find("baseline-carrier.json not used"), std::string::npos) << info.note;
  EXPECT_TRUE(fs::exists(dir.path / "baseline-carrier.json"));  // kept for a config without bands

  v1["version"] = 3;  // a newer torsiond's
  std::ofstream(dir.path / "baseline-carrier.json", std::ios::trunc) << v1.dump(2);
  const LoadedBaseline newer = daemon::pipeline::load_baseline(plain.state_dir, plain);
  EXPECT_EQ(newer.outcome, LoadedBaseline::Outcome::refused);
  EXPECT_NE(newer.message.find("version 3, this torsiond reads 2"), std::string::npos) << newer.message;
}

TEST(BaselineStore, ReteachRemovesEveryBandsBaseline) {
  TempDir dir;
  const auto spec = banded_channel(dir.path.string());
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_band(spec, 3.6, 2.0), 0);
  daemon::pipeline::save_baseline(spec.state_dir, spec, taught_band(spec, 4.4, 9.0), 1);
  auto doc = nlohmann::json::parse(read(fs::path(TORSION_SOURCE_DIR) / "configs" / "torsiond.json"));
  doc["state_dir"] = dir.path.string();
  doc["channels"][0]["diagnosis"]["speed_bands"] = {{{"name", "low"}, {"min_hz", 3.4}, {"max_hz", 4.0}},
                                                    {{"name", "high"}, {"min_hz", 4.0}, {"max_hz", 4.8}}};
  const fs::path cfg = dir.path / "torsiond.json";
  std::ofstream(cfg) << doc.dump(2);
  std::ostringstream out, err;
  ASSERT_EQ(daemon::app::run_reteach("carrier", cfg.string(), out, err), 0) << err.str();
  EXPECT_FALSE(fs::exists(dir.path / "baseline-carrier.low.json"));
  EXPECT_FALSE(fs::exists(dir.path / "baseline-carrier.high.json"));
  const auto info = analyzer(spec)->baseline_info();
  EXPECT_EQ(info.state, "teaching");
  EXPECT_NE(info.note.find("low teaching, high teaching; re-teach requested"), std::string::npos) << info.note;
}
