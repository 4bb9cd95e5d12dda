// SPDX-License-Identifier: Apache-2.0
#pragma once
// Test helpers: run torsiond as a child process (stdout/stderr captured in files), wait with a
// deadline, and a unix datagram socket that stands in for systemd's NOTIFY_SOCKET.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace torsion::test {

// A fresh directory under $TMPDIR (or /tmp), removed with its files on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void write_file(const std::string& path, const std::string& text);
std::string read_file(const std::string& path);

class Child {
 public:
  // Starts argv[0] with the current environment plus `env` ("NAME=value"; "NAME=" removes NAME).
  // stdout and stderr go to files in `dir`.
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env, const TempDir& dir);
  ~Child();  // SIGKILL + reap if still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  void signal(int sig) const;
  // The exit status once it exited within `timeout` (128+N when killed by signal N), else nullopt.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  [[nodiscard]] bool running();
  [[nodiscard]] std::string out() const { return read_file(out_path_); }
  [[nodiscard]] std::string err() const { return read_file(err_path_); }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string out_path_;
  std::string err_path_;
};

struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs to completion (at most `timeout`; then the child is killed and status is -1).
RunResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env = {},
              std::chrono::milliseconds timeout = std::chrono::milliseconds(20000));

class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path);
  ~NotifySocket();
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  // The next datagram, or nullopt after `timeout`.
  std::optional<std::string> receive(std::chrono::milliseconds timeout);
  // Receives until a datagram contains `needle` (each line of the message is an assignment, e.g.
  // "READY=1"); every datagram seen is appended to `seen`. False on timeout.
  bool wait_for(const std::string& needle, std::chrono::milliseconds timeout, std::vector<std::string>* seen = nullptr);

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace torsion::test
