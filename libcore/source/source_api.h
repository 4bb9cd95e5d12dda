/* SPDX-License-Identifier: Apache-2.0 */
#pragma once
/*
 * torsion source plugin ABI, version 1.
 *
 * A source is a shared module `libtorsion-source-<name>.so` that torsiond loads by name at run time
 * from its plugin directory. The module exports exactly one C symbol:
 *
 *     const torsion_source_api* torsion_source_entry(uint32_t host_abi_version);
 *
 * The host passes the ABI version it was built against (TORSION_SOURCE_ABI_VERSION). The module
 * returns its function table if it implements that version, or NULL if it does not (the host then
 * reports "ABI version mismatch" and never calls the module again). The host also checks
 * `api->abi_version == host_abi_version` and `api->struct_size >= sizeof(torsion_source_api)` of
 * that version before it uses any function pointer; every pointer marked "required" must be non-NULL.
 *
 * Rules that hold for every function (the C++ wrapper in source/plugin.hpp enforces them for you):
 *  - No C++ exception, longjmp or signal may cross this boundary. A plugin catches everything and
 *    returns TORSION_SOURCE_E_INTERNAL with a message in last_error().
 *  - Strings passed in by the host are valid only for the duration of the call. Strings returned by
 *    the plugin (names, last_error) stay valid until the next call on the same handle, or, for the
 *    api table and channel names, until destroy().
 *  - The host never calls two functions on the same handle concurrently. create/channel_info/start/
 *    read/stats/stop run on the host's acquisition thread for that source (create and destroy may run
 *    on the control thread; the host orders them with a happens-before). Different handles of the same
 *    module may be used from different threads at the same time, so module globals must be
 *    thread-safe (best: have none).
 *  - A plugin may run its own threads (e.g. the simulator's generator thread) between start() and
 *    stop(); it must join them in stop() or destroy().
 *  - read() is the hot path: it must not block longer than its timeout and should not allocate or log.
 *
 * Lifecycle (states of one handle; any call not listed for a state returns TORSION_SOURCE_E_STATE):
 *
 *   create() ──► CONFIGURED ──start()──► RUNNING ──stop()──► STOPPED ──destroy()
 *                    │  ▲                  │                  │
 *                    │  └──────────────────┼──────────────────┘ start() again is allowed from STOPPED
 *                    └──destroy()          └─ read() returns END_OF_STREAM ─► FINISHED (stop() still required)
 *
 *   CONFIGURED: options validated, resources allocated, channels known (channel_count/channel_info,
 *               stats allowed). No acquisition yet; devices may be opened to validate them.
 *   RUNNING:    read() delivers samples. stats() allowed.
 *   FINISHED:   a finite source (replay, a count file) has delivered its last sample; read() keeps
 *               returning TORSION_SOURCE_END_OF_STREAM with *count = 0.
 *   STOPPED:    acquisition halted, own threads joined; stats() still allowed; counters keep values.
 *   destroy() is valid in every state (it stops first if needed) and frees the handle.
 */

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bump on any incompatible change to a struct or a function signature below. */
#define TORSION_SOURCE_ABI_VERSION 1u
#define TORSION_SOURCE_ENTRY_SYMBOL "torsion_source_entry"

#if defined(__GNUC__)
#define TORSION_SOURCE_EXPORT __attribute__((visibility("default")))
#else
#define TORSION_SOURCE_EXPORT
#endif

/* ---- return codes (every function returning int32_t returns one of these) ---------------------- */
typedef enum torsion_source_status {
  TORSION_SOURCE_OK = 0,              /* success; for read(): *count >= 1 samples written            */
  TORSION_SOURCE_TIMEOUT = 1,         /* read(): no sample within timeout_ms, *count = 0 (not an error) */
  TORSION_SOURCE_END_OF_STREAM = 2,   /* read(): finite source exhausted; *count may be > 0 on the
                                         last call that delivers data, 0 afterwards                  */
  TORSION_SOURCE_E_ARGUMENT = -1,     /* NULL pointer, zero capacity, channel index out of range     */
  TORSION_SOURCE_E_STATE = -2,        /* call not allowed in the handle's current state              */
  TORSION_SOURCE_E_CONFIG = -3,       /* create(): options invalid; every problem went to on_error   */
  TORSION_SOURCE_E_IO = -4,           /* device/file/socket failure; last_error() says which and why.
                                         After E_IO from read() the host stops and may restart later. */
  TORSION_SOURCE_E_INTERNAL = -5,     /* a bug or an exception caught inside the plugin              */
  TORSION_SOURCE_E_UNSUPPORTED = -6   /* optional feature not provided by this plugin               */
} torsion_source_status;

/* ---- samples ----------------------------------------------------------------------------------- */
/* What a channel's values mean (declared once per channel by channel_info). */
typedef enum torsion_channel_kind {
  TORSION_CHANNEL_ENCODER_LATCH = 0, /* value = 32-bit free-running counter value latched at each
                                        encoder edge (exact integer in a double, 0 .. 2^32-1, wraps);
                                        the host forms n_i = latch_i - latch_(i-1) mod 2^32        */
  TORSION_CHANNEL_ENCODER_TICKS = 1, /* value = n_i, counter clock ticks between two consecutive
                                        edges (difference form, exact integer, 0 .. 2^32-1)       */
  TORSION_CHANNEL_IAS = 2            /* value = instantaneous angular speed in rad/s, uniform in time
                                        (or in angle, when the source resampled)                  */
} torsion_channel_kind;

/* Per-sample flags (bit set). */
#define TORSION_SAMPLE_GAP_BEFORE  0x1u /* the source knows samples were lost just before this one
                                           (sequence jump, device overrun); the host counts a gap    */
#define TORSION_SAMPLE_LINE_ERROR  0x2u /* the device flagged this edge as suspect (glitch filter)   */
#define TORSION_SAMPLE_SATURATED   0x4u /* value clipped / counter overflow between two edges        */
#define TORSION_SAMPLE_SYNTHETIC   0x8u /* produced by a simulator, not measured                     */

/* One sample. 32 bytes, naturally aligned, identical on every Linux ABI torsion targets. */
typedef struct torsion_sample {
  uint64_t timestamp_ns; /* acquisition time, CLOCK_MONOTONIC domain of this host, or the source's
                            own monotonic clock (declared by channel_info.clock)                    */
  uint64_t sequence;     /* per-channel sample index from the source, +1 per sample; a jump means loss
                            (for encoder channels: the edge index, so a jump counts lost edges)      */
  double value;          /* tick counter value or IAS in rad/s (see torsion_channel_kind)            */
  uint32_t channel;      /* channel index 0 .. channel_count-1                                       */
  uint32_t flags;        /* TORSION_SAMPLE_* bits                                                    */
} torsion_sample;

typedef enum torsion_clock {
  TORSION_CLOCK_MONOTONIC = 0, /* timestamps from CLOCK_MONOTONIC of this host                     */
  TORSION_CLOCK_SOURCE = 1     /* timestamps from the source's own clock, starting anywhere         */
} torsion_clock;

typedef struct torsion_channel_info {
  uint32_t struct_size;        /* set by the host to sizeof(torsion_channel_info) before the call   */
  uint32_t kind;               /* torsion_channel_kind                                              */
  uint32_t clock;              /* torsion_clock                                                     */
  uint32_t reserved0;
  const char* name;            /* short, stable, e.g. "carrier"; valid until destroy()              */
  double nominal_rate_hz;      /* expected samples per second (edges/s for ticks); 0 = unknown      */
  double counter_clock_hz;     /* ENCODER_*: counter clock f_counter; else 0 (the channel config's
                                  "encoder" block is authoritative; the host warns on a mismatch)  */
  uint32_t lines_per_rev;      /* ENCODER_*: encoder lines R; else 0                               */
  uint32_t reserved1;
} torsion_channel_info;

/* ---- statistics -------------------------------------------------------------------------------- */
#define TORSION_SOURCE_MAX_COUNTERS 16u

typedef struct torsion_source_counter {
  const char* name;  /* static string, snake_case reason, e.g. "sequence_gap", "device_overrun"   */
  uint64_t value;    /* monotonically non-decreasing over the handle's life                        */
} torsion_source_counter;

/* What a counter counts: the host reports losses as drops and the rest as plain counters. */
typedef enum torsion_counter_kind {
  TORSION_COUNTER_UNSPECIFIED = 0, /* the plugin did not say (it predates counter_kinds): a drop     */
  TORSION_COUNTER_LOSS = 1,        /* samples or frames lost; sums into samples_lost                 */
  TORSION_COUNTER_ERROR = 2,       /* recoverable errors (error frames, bad records); sums into errors */
  TORSION_COUNTER_INFO = 3         /* information, e.g. frames seen or samples generated             */
} torsion_counter_kind;

typedef struct torsion_source_stats {
  uint32_t struct_size;     /* set by the host to sizeof(torsion_source_stats) before the call   */
  uint32_t counter_count;   /* filled by the plugin: entries used in counters[]                   */
  uint64_t samples_out;     /* samples handed to the host by read()                               */
  uint64_t samples_lost;    /* samples the plugin knows it lost (sum over loss reasons)           */
  uint64_t errors;          /* recoverable errors (sum over error reasons)                        */
  torsion_source_counter counters[TORSION_SOURCE_MAX_COUNTERS]; /* per reason, plugin-defined names */
  /* Appended within version 1: torsion_counter_kind of each counters[] entry. The host zeroes the
   * struct; a plugin fills this only when struct_size covers it, and a plugin that predates it
   * leaves zeros (UNSPECIFIED). The smallest struct_size a plugin accepts is
   * offsetof(torsion_source_stats, counter_kinds), so old hosts and old plugins keep working.     */
  uint8_t counter_kinds[TORSION_SOURCE_MAX_COUNTERS];
} torsion_source_stats;

/* ---- host services ----------------------------------------------------------------------------- */
typedef enum torsion_log_level {
  TORSION_LOG_TRACE = 0, TORSION_LOG_DEBUG = 1, TORSION_LOG_INFO = 2,
  TORSION_LOG_WARN = 3, TORSION_LOG_ERROR = 4
} torsion_log_level;

/* Called once per configuration problem: json_pointer is relative to the plugin's options object
   ("" = the options object itself, "/seed" = its key "seed"); the host prefixes the pointer of the
   options in the daemon config (e.g. "/sources/0/options"). Both strings are only valid during the
   call. Only called from inside create(). */
typedef void (*torsion_source_error_fn)(void* user, const char* json_pointer, const char* message);
/* Thread-safe, may be called from any plugin thread at any time between create() and the return of
   destroy(); not from read()'s per-sample path. */
typedef void (*torsion_source_log_fn)(void* user, int32_t level, const char* message);

typedef struct torsion_source_host {
  uint32_t struct_size;          /* sizeof(torsion_source_host) of the host                       */
  uint32_t reserved;
  void* user;                    /* passed back to the callbacks                                  */
  torsion_source_error_fn on_error; /* required */
  torsion_source_log_fn log;        /* may be NULL: plugin stays silent                           */
  const char* source_name;       /* the config's "name" of this source, for the plugin's messages */
  const char* data_dir;          /* installed data (configs/), for default paths; may be NULL     */
} torsion_source_host;

typedef struct torsion_source_handle torsion_source_handle; /* opaque, owned by the plugin */

/* ---- the function table ------------------------------------------------------------------------ */
typedef struct torsion_source_api {
  uint32_t abi_version;  /* TORSION_SOURCE_ABI_VERSION the plugin was built against                */
  uint32_t struct_size;  /* sizeof(torsion_source_api) of the plugin                               */
  const char* name;        /* plugin name, equals <name> in the file name                          */
  const char* version;     /* plugin's own version string (informational)                          */
  const char* description; /* one line                                                             */

  /* required. Parses and validates options_json (a JSON object, UTF-8, NUL-terminated; "{}" when the
     config has none). On success stores a new handle in *out (state CONFIGURED) and returns OK.
     On invalid options calls host->on_error once per problem, stores NULL, returns E_CONFIG.
     May return E_IO (device missing), E_INTERNAL. `host` and its callbacks outlive the handle. */
  int32_t (*create)(const char* options_json, const torsion_source_host* host,
                    torsion_source_handle** out);

  /* required. Number of channels (>= 1) this handle delivers; fixed from create() to destroy(). */
  uint32_t (*channel_count)(const torsion_source_handle* h);

  /* required. Describes channel `index`. OK, or E_ARGUMENT for a bad index / NULL out. */
  int32_t (*channel_info)(const torsion_source_handle* h, uint32_t index, torsion_channel_info* out);

  /* required. CONFIGURED|STOPPED → RUNNING. Opens devices, starts the plugin's threads.
     Returns OK, E_STATE (already running), E_IO, E_INTERNAL (state unchanged on failure). */
  int32_t (*start)(torsion_source_handle* h);

  /* required. Copies up to `capacity` samples into `out` (caller-owned), writes how many to *count.
     Waits at most timeout_ms (0 = poll) for the first sample; never waits for a full buffer.
     Returns OK (*count >= 1), TIMEOUT (*count == 0), END_OF_STREAM (finite source is done; *count may
     be > 0 with the final samples), E_STATE (not RUNNING/FINISHED), E_ARGUMENT, E_IO, E_INTERNAL.
     Samples of one channel are delivered in sequence order. */
  int32_t (*read)(torsion_source_handle* h, torsion_sample* out, size_t capacity, size_t* count,
                  uint32_t timeout_ms);

  /* required. RUNNING|FINISHED → STOPPED: halts acquisition and joins the plugin's threads; samples
     not yet read are discarded (and counted by the host as discarded_at_stop if it asks). Returns OK
     or E_STATE (not running). Must return within about one second. */
  int32_t (*stop)(torsion_source_handle* h);

  /* required. Fills *out (out->struct_size set by host). Allowed in every state. OK or E_ARGUMENT. */
  int32_t (*stats)(const torsion_source_handle* h, torsion_source_stats* out);

  /* required. Frees the handle (stopping first if needed). NULL is a no-op. Never fails. */
  void (*destroy)(torsion_source_handle* h);

  /* required. Human-readable reason of the last failed call on this handle ("" if none). */
  const char* (*last_error)(const torsion_source_handle* h);
} torsion_source_api;

/* The one exported symbol (see top of file). */
typedef const torsion_source_api* (*torsion_source_entry_fn)(uint32_t host_abi_version);

#ifdef __cplusplus
}  /* extern "C" */
#endif
