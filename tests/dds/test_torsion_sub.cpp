// SPDX-License-Identifier: Apache-2.0
// torsion-sub as a process: JSON lines on a pipe, --count, --timeout (exit 3), --channel, bad input.
#include <fcntl.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/dds/entity.hpp"
#include "dds_test_util.hpp"

namespace {

namespace dds = torsion::daemon::dds;
using std::chrono::seconds;

struct SubRun {
  int exit_code = -1;
  std::vector<nlohmann::json> lines;
  double elapsed_s = 0.0;
};

SubRun run_sub(const dds::DdsConfig& config, const std::string& args) {
  const std::string cmd = std::string(TORSION_SUB_EXE) + " --domain " + std::to_string(config.domain_id) +
                          " --partition '" + config.partition + "' " + args + " 2>/dev/null";
  SubRun r;
  const auto t0 = std::chrono::steady_clock::now();
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  const int status = pclose(p);
  r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) r.lines.push_back(nlohmann::json::parse(line));
  return r;
}

// Publishes indicators for the given channels (transient-local, so torsion-sub started later
// still receives them), keeping the writer alive for the test.
struct IndicatorSource {
  IndicatorSource(const dds::DdsConfig& config, const std::vector<std::string>& channels, int windows)
      : domain(config),
        participant(domain),
        topic(dds::make_topic<dds::FaultIndicators>(participant, config)),
        publisher(dds::make_publisher(participant, config.partition)),
        writer(publisher.handle(), topic, dds::topic_qos(dds::TopicKind::kIndicators, config)) {
    torsion_topics_FamilyIndicator families[2];
    for (int w = 1; w <= windows; ++w) {
      for (const auto& c : channels) {
        dds::FaultIndicators s;
        dds::test::fill_indicators(s, c, static_cast<std::uint64_t>(w), families);
        EXPECT_TRUE(writer.write(&s));
      }
    }
  }
  dds::Domain domain;
  dds::Participant participant;
  dds::Topic topic;
  dds::Entity publisher;
  dds::Writer writer;
};

TEST(TorsionSub, TimeoutBeforeCountExitsThree) {
  const auto config = dds::test::unique_config();
  const SubRun r = run_sub(config, "--topic indicators --count 1 --timeout 0.5");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_TRUE(r.lines.empty());
  EXPECT_GE(r.elapsed_s, 0.45);
  EXPECT_LT(r.elapsed_s, 10.0);
}

TEST(TorsionSub, TimeoutWithoutCountAndNoSampleExitsThree) {
  const auto config = dds::test::unique_config();
  EXPECT_EQ(run_sub(config, "--topic alarms --timeout 0.3").exit_code, 3);
}

TEST(TorsionSub, CountReachedExitsZeroWithJsonLines) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"carrier"}, 3);
  const SubRun r = run_sub(config, "--topic indicators --count 3 --timeout 20");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& j = r.lines[i];
    EXPECT_EQ(j["topic"], "indicators");
    EXPECT_EQ(j["channel"], "carrier");
    EXPECT_EQ(j["window_index"], i + 1);
    EXPECT_EQ(j["diagnosis"]["state"], "inner_race");
    EXPECT_GT(j["received_ns"].get<std::int64_t>(), 0);
    EXPECT_GT(j["source_ns"].get<std::int64_t>(), 0);
  }
}

TEST(TorsionSub, StopsAtCountEvenWhenMoreAreAvailable) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"carrier"}, 5);
  const SubRun r = run_sub(config, "--count 2 --timeout 20");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.lines.size(), 2U);
}

TEST(TorsionSub, ChannelFilterKeepsOnlyThatChannel) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"a", "b"}, 2);
  const SubRun r = run_sub(config, "--channel b --count 2 --timeout 20");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 2U);
  for (const auto& j : r.lines) EXPECT_EQ(j["channel"], "b");
  EXPECT_EQ(run_sub(config, "--channel nope --count 1 --timeout 0.5").exit_code, 3);
}

TEST(TorsionSub, OtherPartitionTimesOut) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"a"}, 1);
  auto other = config;
  other.partition += "-x";
  EXPECT_EQ(run_sub(other, "--count 1 --timeout 0.5").exit_code, 3);
}

TEST(TorsionSub, StatsPrintsOneSummary) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"a", "b"}, 2);
  const SubRun r = run_sub(config, "--stats --count 4 --timeout 20");
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 1U);
  const auto& j = r.lines[0];
  EXPECT_EQ(j["samples"], 4);
  EXPECT_EQ(j["latency_ms"]["from_window_end"]["n"], 4);
  EXPECT_GT(j["latency_ms"]["from_window_end"]["p99"].get<double>(), 0.0);
  EXPECT_EQ(j["per_instance"]["a"]["samples"], 2);
  EXPECT_EQ(j["per_instance"]["b"]["samples"], 2);
}

TEST(TorsionSub, ReadsTheDdsSectionOfADaemonConfig) {
  const auto config = dds::test::unique_config();
  IndicatorSource source(config, {"a"}, 1);
  const std::string path = "/tmp/torsion-sub-test-" + std::to_string(getpid()) + ".json";
  {
    std::ofstream out(path);
    out << nlohmann::json{{"log_level", "info"},
                          {"dds", {{"domain_id", config.domain_id}, {"partition", config.partition}}}}.dump();
  }
  const std::string cmd = std::string(TORSION_SUB_EXE) + " --config " + path + " --count 1 --timeout 20 >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  std::remove(path.c_str());
}

TEST(TorsionSub, BadArgumentsExitTwo) {
  const auto config = dds::test::unique_config();
  EXPECT_EQ(run_sub(config, "--topic nonsense").exit_code, 2);
  EXPECT_EQ(run_sub(config, "--timeout -1").exit_code, 2);
  // Issue 13, item 6: NaN passed the check and waited for ever.
  for (const char* t : {"nan", "-nan", "inf", "1e400", "abc"}) {
    const auto r = run_sub(config, std::string("--timeout ") + t);
    EXPECT_EQ(r.exit_code, 2) << t;
  }
  EXPECT_EQ(run_sub(config, "--network /no/such/profile.xml").exit_code, 2);
  EXPECT_EQ(run_sub(config, "--config /no/such/torsiond.json").exit_code, 2);
}

// Issue 13, item 5d: torsion-sub blocked writing to a full pipe that nobody reads ignored
// SIGTERM (glibc's signal() restarts the write). It must stop within a second.
TEST(TorsionSub, SigtermWhileStdoutIsFullExitsPromptly) {
  auto config = dds::test::unique_config();
  config.domain_id = 213;  // no other test uses it (unique_config() draws from 100..199)
  std::vector<std::string> channels;
  for (int i = 0; i < 40; ++i) channels.push_back("ch" + std::to_string(i));
  IndicatorSource source(config, channels, 3);
  int fds[2];
  ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  ASSERT_GT(::fcntl(fds[1], F_SETPIPE_SZ, 4096), 0);  // one page: a few lines fill it
  const std::string domain = std::to_string(config.domain_id);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::execl(TORSION_SUB_EXE, TORSION_SUB_EXE, "--domain", domain.c_str(), "--partition", config.partition.c_str(),
            "--json", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  // Full: something arrived and nothing more for 500 ms, though 120 samples (~1 kB each) wait to
  // be printed: torsion-sub is blocked on the pipe (in write() before the fix, in poll() after).
  int queued = 0, before = -1;
  const bool full = dds::test::eventually(
      [&] {
        if (::ioctl(fds[0], FIONREAD, &queued) != 0 || queued == 0) return false;
        if (queued != before) {
          before = queued;
          std::this_thread::sleep_for(std::chrono::milliseconds(500));
          return false;
        }
        return true;
      },
      std::chrono::seconds(20));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  const bool exited = dds::test::eventually([&] { return ::waitpid(pid, &status, WNOHANG) == pid; },
                                            std::chrono::milliseconds(1000));
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ::close(fds[0]);
  ASSERT_TRUE(full) << "torsion-sub never filled the pipe (" << queued << " bytes)";
  EXPECT_TRUE(exited) << "torsion-sub ignored SIGTERM for 1 s while blocked on a full stdout";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

}  // namespace
