#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The diagnostic chain written plainly with numpy/scipy, as a user would script it, for the
10x comparison of issue 4: LP (Yule-Walker, order 100, scipy.linalg.solve_toeplitz + lfilter),
MED (Wiggins, 30 taps x 30 iterations, scipy.signal.lfilter + scipy.linalg.solve_toeplitz),
a binary kurtogram (levels 1..7, FFT masking), the squared envelope (scipy.signal.hilbert of the
band) and its spectrum, and the fault-family lines. Same synthetic 65,536-sample window shape as
bench_chain.cpp. Prints JSON with median_s and per-stage medians.

Usage: python3 bench/diag/scipy_chain.py [RUNS]   (Debian: apt install python3-scipy)
"""
import json
import sys
import time

import numpy as np
import scipy.fft as sfft
import scipy.linalg as sl
import scipy.signal as ss

FS = 20000.0
N = 65536


def synthetic(seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(N) / FS
    fc = 27.5 / (2 * np.pi)
    x = 27.5 + 0.2 * rng.standard_normal(N)
    for h in (1, 2, 3):
        x += 2.0 / h * np.cos(2 * np.pi * h * 99 * fc * t + 0.7 * h)
    bpfi = 50.79 * fc / 4.377
    wn, z = 2 * np.pi * 5000, 0.05
    ring = int(np.ceil(8 / (z * wn) * FS))
    tt = np.arange(ring) / FS
    h = np.exp(-z * wn * tt) * np.sin(wn * np.sqrt(1 - z * z) * tt)
    for t0 in np.arange(0.25 / bpfi, N / FS, 1 / bpfi):
        k = int(np.ceil(t0 * FS))
        seg = h[: max(0, min(ring, N - k))]
        x[k : k + len(seg)] += seg
    return x.astype(np.float32)


def lp_residual(x, p=100):
    x = x - x.mean()
    n = len(x)
    r = ss.correlate(x, x, mode="full", method="fft")[n - 1 : n + p] / n
    a = sl.solve_toeplitz(r[:p], -r[1 : p + 1])
    return ss.lfilter(np.r_[1.0, a], [1.0], x)[p:]


def med(x, L=30, iters=30):
    n = len(x)
    r = ss.correlate(x, x, mode="full", method="fft")[n - 1 : n - 1 + L]
    f = np.zeros(L)
    f[L // 2] = 1
    for _ in range(iters):
        y = ss.lfilter(f, [1.0], x)[L - 1 :]
        y3 = y ** 3
        b = np.array([np.dot(y3, x[L - 1 - k : n - k]) for k in range(L)])
        b *= np.sum(y ** 2) / np.sum(y ** 4)
        f = sl.solve_toeplitz(r, b)
        f /= np.linalg.norm(f)
    return ss.lfilter(f, [1.0], x)[L - 1 :]


def kurtogram(x, levels=7):
    n = sfft.next_fast_len(len(x))  # a fast FFT size, as a careful user would pick
    X = sfft.fft(x, n)
    fr = sfft.fftfreq(n)
    best = (-np.inf, 0.0, 0.5)
    for lv in range(1, levels + 1):
        nb = 2 ** lv
        for i in range(nb):
            lo, hi = 0.5 * i / nb, 0.5 * (i + 1) / nb
            z = sfft.ifft(np.where((fr >= lo) & (fr < hi), 2 * X, 0))
            e = np.abs(z) ** 2
            sk = np.mean(e ** 2) / np.mean(e) ** 2 - 2
            if sk > best[0]:
                best = (sk, lo, hi)
    return best[1], best[2]


def envelope_spectrum(x, lo, hi):
    b = ss.butter(4, [max(lo, 1e-4) * 2, min(hi, 0.4999) * 2], btype="band", output="sos")
    z = ss.hilbert(ss.sosfiltfilt(b, x))
    e = np.abs(z) ** 2
    return np.abs(np.fft.rfft(e - e.mean())) / len(e)


def families(S):
    fc = 27.5 / (2 * np.pi)
    bin_hz = FS / (2 * (len(S) - 1))
    out = []
    for f0 in (50.79 * fc / 4.377, 38.09 * fc / 4.377, 76.18 * fc / 4.377):
        lines = [S[int(round(h * f0 / bin_hz))] for h in range(1, 9)]
        floor = np.median(S[int(0.5 * f0 / bin_hz) : int(9 * f0 / bin_hz)])
        out.append(20 * np.log10(np.mean(lines) / floor))
    return out


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    x = synthetic()
    stages = {"lp": [], "med": [], "band": [], "envelope": [], "families": []}
    total, cpu = [], []
    for _ in range(runs):
        c0 = time.process_time()
        t0 = time.perf_counter()
        e = lp_residual(x)
        t1 = time.perf_counter()
        y = med(e)
        t2 = time.perf_counter()
        lo, hi = kurtogram(y)
        t3 = time.perf_counter()
        S = envelope_spectrum(y, lo, hi)
        t4 = time.perf_counter()
        fam = families(S)
        t5 = time.perf_counter()
        for k, a, b in (("lp", t0, t1), ("med", t1, t2), ("band", t2, t3), ("envelope", t3, t4), ("families", t4, t5)):
            stages[k].append(b - a)
        total.append(t5 - t0)
        cpu.append(time.process_time() - c0)
    print(json.dumps({
        "window_samples": N, "runs": runs, "median_s": float(np.median(total)),
        "median_cpu_s": float(np.median(cpu)),
        "stages_median_s": {k: float(np.median(v)) for k, v in stages.items()},
        "kurtosis_lp": float(np.mean((e - e.mean()) ** 4) / np.var(e) ** 2),
        "kurtosis_med": float(np.mean((y - y.mean()) ** 4) / np.var(y) ** 2),
        "family_snr_db": [float(v) for v in fam],
        "samples_per_s_50pct_overlap": N / 2 / float(np.median(total)),
    }, indent=1))


if __name__ == "__main__":
    main()
