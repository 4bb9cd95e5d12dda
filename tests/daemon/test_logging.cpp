// SPDX-License-Identifier: Apache-2.0
// Journal detection: JOURNAL_STREAM must name stderr's device:inode (systemd's rule), so a child
// that inherited the variable but not the stream keeps logging to stderr.
#include "daemon/app/logging.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

namespace app = torsion::daemon::app;

namespace {
class JournalStreamEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("JOURNAL_STREAM")) saved_ = v;
  }
  void TearDown() override {
    if (saved_.empty()) ::unsetenv("JOURNAL_STREAM");
    else ::setenv("JOURNAL_STREAM", saved_.c_str(), 1);
  }
  std::string saved_;
};
}  // namespace

TEST_F(JournalStreamEnv, UnsetMeansStderr) {
  ::unsetenv("JOURNAL_STREAM");
  EXPECT_FALSE(app::stderr_is_journal());
}

TEST_F(JournalStreamEnv, MatchingDeviceAndInodeMeansJournal) {
  struct stat st {};
  ASSERT_EQ(fstat(STDERR_FILENO, &st), 0);
  const std::string value = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  ::setenv("JOURNAL_STREAM", value.c_str(), 1);
  EXPECT_TRUE(app::stderr_is_journal());
}

TEST_F(JournalStreamEnv, InheritedButRedirectedMeansStderr) {
  struct stat st {};
  ASSERT_EQ(fstat(STDERR_FILENO, &st), 0);
  const std::string other = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1);
  ::setenv("JOURNAL_STREAM", other.c_str(), 1);
  EXPECT_FALSE(app::stderr_is_journal());
  ::setenv("JOURNAL_STREAM", "garbage", 1);
  EXPECT_FALSE(app::stderr_is_journal());
}

TEST(Logging, LevelFollowsConfigAndOverrides) {
  auto logger = app::setup_logging(app::LogTarget::kStderr, app::LogLevel::kWarn);
  EXPECT_EQ(spdlog::default_logger().get(), logger.get());
  EXPECT_FALSE(logger->should_log(spdlog::level::info));
  EXPECT_TRUE(logger->should_log(spdlog::level::warn));
  app::set_log_level(app::LogLevel::kTrace);
  EXPECT_TRUE(logger->should_log(spdlog::level::trace));
  app::set_log_level(app::LogLevel::kOff);
  EXPECT_FALSE(logger->should_log(spdlog::level::critical));
}

// Issue 13, item 6: a config string with a newline, ESC or NUL was echoed raw into the log, so a
// source name could forge a log line.
TEST(Logging, Issue13ControlCharactersInMessagesAreEscaped) {
  EXPECT_EQ(app::escape_control(std::string("a\nb\tc\rd\x1b[31me\x7f") + std::string(1, '\0') + "\xc3\xa9"),
            "a\\nb\\tc\\rd\\x1b[31me\\x7f\\x00\xc3\xa9");
  std::ostringstream out;
  auto inner = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  spdlog::logger logger("t", app::escaping_sink(inner));
  logger.set_pattern("[%l] %v");
  const std::string name = std::string("rig\n[error] forged line\x1b[2J");
  logger.warn("source '{}': stalled", name);
  logger.flush();
  EXPECT_EQ(out.str(), "[warning] source 'rig\\n[error] forged line\\x1b[2J': stalled\n");
}
