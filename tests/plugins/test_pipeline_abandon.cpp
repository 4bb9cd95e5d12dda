// SPDX-License-Identifier: Apache-2.0
// Issue 13, item 7: an acquisition thread abandoned inside a plugin call must not write to memory
// the Pipeline has freed when the call finally returns. This binary replaces operator new/delete
// with a quarantine: while it is on, freed blocks are poisoned and kept, never reused, so a late
// write through a dangling ChannelLink* shows as a changed poison byte (an ASan-like check that
// does not need an ASan build).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

#include "pipeline_test_util.hpp"

using namespace torsion::daemon::pipeline;
using namespace torsion::daemon::pipeline::testing;
using namespace std::chrono_literals;

// LeakSanitizer (the ASan stage of scripts/test): the source this test wedges is abandoned on
// purpose, so its plugin handle is still held by a thread that never returns when the process
// exits. That one leak is the behaviour under test; any other leak in this binary still fails.
extern "C" const char* __lsan_default_suppressions() {  // NOLINT: the sanitizer runtime's hook
  return "leak:PipelineAbandon_Issue13AbandonedThreadDoesNotWriteToFreedLinks_Test\n";
}

namespace {

constexpr unsigned char kPoison = 0xA5;
constexpr std::size_t kHeader = 16;  // raw pointer and size, just before the user block

struct Block {
  unsigned char* data;
  std::size_t size;
};
std::atomic<bool> g_quarantine{false};
std::array<Block, 1 << 16> g_quarantined;
std::atomic<std::size_t> g_quarantined_count{0};

void* allocate(std::size_t n, std::size_t align) {
  align = std::max<std::size_t>(align, kHeader);
  auto* raw = static_cast<unsigned char*>(std::malloc(n + align + kHeader));
  if (raw == nullptr) throw std::bad_alloc();
  const auto base = reinterpret_cast<std::uintptr_t>(raw) + kHeader;
  auto* user = reinterpret_cast<unsigned char*>((base + align - 1) / align * align);
  std::memcpy(user - kHeader, &raw, sizeof raw);
  std::memcpy(user - kHeader + sizeof raw, &n, sizeof n);
  return user;
}

void release(void* p) noexcept {
  if (p == nullptr) return;
  auto* user = static_cast<unsigned char*>(p);
  unsigned char* raw = nullptr;
  std::size_t n = 0;
  std::memcpy(&raw, user - kHeader, sizeof raw);
  std::memcpy(&n, user - kHeader + sizeof raw, sizeof n);
  if (g_quarantine.load(std::memory_order_acquire)) {
    const std::size_t i = g_quarantined_count.fetch_add(1);
    if (i < g_quarantined.size()) {
      std::memset(user, kPoison, n);
      g_quarantined[i] = {user, n};
      return;  // kept: never handed out again
    }
  }
  std::free(raw);
}

// Bytes of quarantined blocks that are no longer the poison: writes after free.
std::size_t writes_after_free() {
  std::size_t changed = 0;
  const std::size_t n = std::min(g_quarantined_count.load(), g_quarantined.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t b = 0; b < g_quarantined[i].size; ++b)
      if (g_quarantined[i].data[b] != kPoison) ++changed;
  return changed;
}

}  // namespace

// GCC flags free() in a replaced operator delete as mismatched; it is the matching pair here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) { return allocate(n, alignof(std::max_align_t)); }
void* operator new[](std::size_t n) { return allocate(n, alignof(std::max_align_t)); }
void* operator new(std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }
#pragma GCC diagnostic pop

TEST(PipelineAbandon, Issue13AbandonedThreadDoesNotWriteToFreedLinks) {
  PipelineConfig cfg;
  cfg.plugin_dir = TORSION_TEST_PLUGIN_DIR;
  cfg.timing.stop_grace = 200ms;
  cfg.timing.read_timeout_ms = 20;
  // The second stats() call (~270 ms after start; the first is at ~20 ms) hangs 1.5 s. It was made
  // a stats period after start, so when it returns the loop writes the channel's first input-rate
  // figure to the link, a second after the Pipeline was destroyed.
  cfg.sources = {source("wedged", "test_stall", {{"stats_block_ms", 1500.0}, {"stats_block_after_ms", 150.0}})};
  cfg.channels = {channel("wedged_ch", 0, ChannelInput::ias, 1024, 512)};
  {
    Pipeline p(cfg, fake_factory());
    p.start();
    std::this_thread::sleep_for(400ms);  // the stats() call hangs from ~270 ms
    g_quarantine.store(true, std::memory_order_release);
  }  // stop(): the thread is abandoned after stop_grace; the Pipeline frees what it owns
  g_quarantine.store(false, std::memory_order_release);
  ASSERT_GT(g_quarantined_count.load(), 0u);
  std::this_thread::sleep_for(2000ms);  // the plugin call returns; the thread notices and leaves
  EXPECT_EQ(writes_after_free(), 0u) << "bytes written to freed memory by the abandoned thread";
}
