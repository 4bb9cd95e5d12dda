// SPDX-License-Identifier: Apache-2.0
#include "stdout_writer.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <csignal>

namespace torsion::tools::sub {

bool write_all(int fd, std::string_view text, const std::atomic<bool>& stop) {
  while (!text.empty()) {
    if (stop.load()) return false;
    pollfd p{fd, POLLOUT, 0};
    const int pr = ::poll(&p, 1, 100);
    if (pr < 0 && errno != EINTR) return false;
    if (pr <= 0) continue;
    if ((p.revents & (POLLERR | POLLNVAL)) != 0) return false;
    const ssize_t n = ::write(fd, text.data(), std::min<std::size_t>(text.size(), PIPE_BUF));
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

void install_stop_handlers(void (*handler)(int)) {
  struct sigaction sa{};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: see the header
  for (int sig : {SIGINT, SIGTERM, SIGPIPE}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace torsion::tools::sub
