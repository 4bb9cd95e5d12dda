// SPDX-License-Identifier: Apache-2.0
#pragma once
// Every thread torsiond runs, in one table (the PX4 habit): if a thread is not listed here, the
// daemon does not start it. Names are what `ps -L`, `top -H` and the journal show (Linux limits a
// thread name to 15 characters; `<source>`/`<channel>` are truncated to fit). All threads run
// SCHED_OTHER with the default 8 MiB stack: the unit sets RestrictRealtime=yes, and the hot loops
// allocate nothing and keep their buffers on the heap, allocated before start().
//
// | name           | count          | started by          | does                                                   |
// |----------------|----------------|---------------------|--------------------------------------------------------|
// | torsiond       | 1              | kernel (main)       | signals (signalfd), sd_notify, watchdog, status log, reload |
// | acq/<source>   | 1 per source   | pipeline::Pipeline  | plugin read loop → per-channel SPSC rings              |
// | ana/<channel>  | 1 per channel  | pipeline::Pipeline  | window scheduler → diag::Chain → result ring           |
// | dds-pub        | 1              | dds::Publisher      | drains the result ring, writes topics, Status per period |
// | history        | 0 or 1         | history::HistoryWriter | history queues → history.sqlite, data aging (docs/history.md) |
// | (Cyclone DDS)  | ~5             | dds_create_participant | recv, recvUC, tev, gc, dq.builtins: the DDS stack's own |
//
// Only the rings (and the history queues, also SPSC rings) cross threads; the main thread reads counters (atomics) and nothing else.

#include <string_view>

namespace torsion::daemon::app {

struct ThreadRow {
  std::string_view name;     // prefix; the owner appends the source or channel name
  std::string_view count;
  std::string_view owner;
  std::string_view role;
};

inline constexpr ThreadRow kThreadTable[] = {
    {"torsiond", "1", "daemon/app", "signals, sd_notify, watchdog, status log, reload"},
    {"acq/", "1 per source", "daemon/pipeline", "plugin read loop into per-channel SPSC rings"},
    {"ana/", "1 per channel", "daemon/pipeline", "window scheduler, diagnostic chain, result ring"},
    {"dds-pub", "1", "daemon/dds", "result ring to DDS topics; Status every status period"},
    {"history", "0 or 1", "daemon/history", "history queues to history.sqlite; data aging"},
    {"(cyclone)", "~5", "Cyclone DDS", "the DDS stack's own receive, event and GC threads"},
};

}  // namespace torsion::daemon::app
