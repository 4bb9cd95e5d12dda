// SPDX-License-Identifier: Apache-2.0
#pragma once
// Output that a signal can interrupt. A plain write() to a pipe nobody reads blocks for ever,
// and glibc's signal() restarts it after the handler ran, so SIGTERM was ignored while stdout
// was full. Here each write waits with poll() in short slices, checking the stop flag between
// them, and writes at most PIPE_BUF bytes once the fd is writable (a pipe that polls writable
// has room for that much, so the write itself does not block).
#include <atomic>
#include <string_view>

namespace torsion::tools::sub {

// Writes all of `text` to `fd`; false when `stop` turned true first or the fd failed (EPIPE:
// the reader went away). Never blocks longer than ~100 ms without looking at `stop`.
bool write_all(int fd, std::string_view text, const std::atomic<bool>& stop);

// Installs `handler` for SIGINT, SIGTERM and SIGPIPE without SA_RESTART, so a blocking call the
// signal interrupts returns EINTR instead of resuming.
void install_stop_handlers(void (*handler)(int));

}  // namespace torsion::tools::sub
