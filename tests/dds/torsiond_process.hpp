// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsiond as a child process on configs/torsiond.json, on the test's own DDS domain and partition
// (dds_test_util.hpp), and torsion-sub as its dashboard: the end-to-end tests' harness.
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "dds_test_util.hpp"

namespace torsion::daemon::dds::test {

// torsion-sub's JSON lines (stderr dropped).
inline std::vector<nlohmann::json> run_sub(const std::string& args) {
  const std::string cmd = std::string(TORSION_SUB_EXE) + " " + args + " 2>/dev/null";
  std::vector<nlohmann::json> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::string text;
  char buf[65536];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  pclose(p);
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// torsiond with configs/torsiond.json changed by `edit`, started at construction; its log (stderr)
// goes to log_path().
class Daemon {
 public:
  template <class Edit>
  explicit Daemon(Edit edit, const char* log_level = "warn") : config_(unique_config()), log_level_(log_level) {
    torsion::config::Problems problems;
    doc_ = torsion::config::load_document(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json", problems);
    EXPECT_TRUE(problems.empty()) << problems.format("configs/torsiond.json");
    doc_["plugin_dir"] = TORSION_PLUGIN_BUILD_DIR;
    doc_["dds"]["domain_id"] = config_.domain_id;
    doc_["dds"]["partition"] = config_.partition;
    doc_["status_period_s"] = 0.5;
    const std::string stem = std::string(TORSION_BINARY_DIR) + "/tests/dds/e2e-" + std::to_string(getpid()) + "-" +
                             std::to_string(config_.domain_id);
    path_ = stem + ".json";
    log_path_ = stem + ".log";
    rewrite(edit);
    start();
  }
  ~Daemon() {
    if (pid_ > 0 && exit_status_ < 0) (void)stop();
    std::remove(path_.c_str());
    std::remove(log_path_.c_str());
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Changes the config file (read at the next start or SIGHUP).
  template <class Edit>
  void rewrite(Edit edit) {
    edit(doc_);
    std::ofstream(path_) << doc_.dump(2);
  }

  void start() {
    exit_status_ = -1;
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600);
      if (fd >= 0) ::dup2(fd, STDERR_FILENO);
      execl(TORSIOND_EXE, TORSIOND_EXE, "--config", path_.c_str(), "--log-level", log_level_, static_cast<char*>(nullptr));
      _exit(127);
    }
  }

  [[nodiscard]] bool started() const { return pid_ > 0; }
  [[nodiscard]] const nlohmann::json& config() const { return doc_; }
  [[nodiscard]] const std::string& config_path() const { return path_; }
  [[nodiscard]] std::string log_text() const {
    std::ifstream in(log_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // torsion-sub's arguments that select this daemon's domain and partition.
  [[nodiscard]] std::string where() const {
    return " --domain " + std::to_string(config_.domain_id) + " --partition " + config_.partition;
  }
  // SIGINT and wait: the wait status.
  int stop() {
    kill(pid_, SIGINT);
    int wstatus = 0;
    waitpid(pid_, &wstatus, 0);
    exit_status_ = wstatus;
    return wstatus;
  }

 private:
  DdsConfig config_;
  const char* log_level_;
  nlohmann::json doc_;
  std::string path_;
  std::string log_path_;
  pid_t pid_ = -1;
  int exit_status_ = -1;
};

}  // namespace torsion::daemon::dds::test
