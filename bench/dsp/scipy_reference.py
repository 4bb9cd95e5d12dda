#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Plain scipy/numpy implementation of the dsp kernels bench_dsp measures, for the speed ratio.

Same window (65,536 samples, IAS-like: mean speed, gear lines, impulses through a resonance),
same steps and parameters: moments, Yule-Walker LP of order 100 (FFT autocorrelation,
scipy.linalg.solve_toeplitz) and its residual (scipy.signal.lfilter), MED 30 taps x 30 iterations
(Endo & Randall: np.convolve / np.correlate, Cholesky solve), the 1/3-binary kurtogram to level 7
(band IFFTs of the masked spectrum, scipy.fft, padded to next_fast_len as the library pads), the band squared-envelope spectrum and a Hann
amplitude spectrum. Prints JSON with the median seconds of each stage, wall and process CPU
(compare CPU with bench_dsp's CPU column when the machine is shared).

Usage: /usr/bin/python3 bench/dsp/scipy_reference.py [--repeats N]
"""
import argparse
import json
import time

import numpy as np
import scipy.fft
import scipy.linalg
import scipy.signal
import scipy.stats

N = 65536
ORDER = 100
MED_L = 30
MED_IT = 30
LEVELS = 7


def window():
    rng = np.random.default_rng(1)
    t = np.arange(N, dtype=float)
    e = np.zeros(N)
    e[17::731] = 0.3
    r, w = np.exp(-0.04), 2 * np.pi * 0.31
    y = scipy.signal.lfilter([1.0], [1.0, -2 * r * np.cos(w), r * r], e)
    x = (27.5 + 0.8 * np.cos(2 * np.pi * 0.0198 * t) + 0.3 * np.cos(2 * np.pi * 0.0396 * t + 1)
         + 0.2 * np.cos(2 * np.pi * 0.127 * t + 2) + y + rng.normal(0, 0.01, N))
    return x.astype(np.float32)


def moments(x):
    return np.mean(x), np.sqrt(np.mean(x.astype(float) ** 2)), scipy.stats.kurtosis(x, fisher=False)


def lp_fit(x, p):
    xc = x - x.mean()
    r = scipy.signal.correlate(xc, xc, mode="full", method="fft")[len(xc) - 1:len(xc) + p] / len(xc)
    a = scipy.linalg.solve_toeplitz(r[:p], -r[1:p + 1])
    return np.concatenate(([1.0], a))


def lp_filter(x, a):
    return scipy.signal.lfilter(a, [1.0], x - x.mean())[len(a) - 1:]


def med(x, L, iterations):
    x = x - x.mean()
    M = len(x) - L + 1
    c = scipy.signal.correlate(x, x, mode="full", method="fft")[len(x) - 1:len(x) - 1 + L]
    R = scipy.linalg.toeplitz(c)
    cho = scipy.linalg.cho_factor(R)
    f = np.zeros(L)
    f[L // 2] = 1.0
    for _ in range(iterations):
        y = np.convolve(x, f, mode="valid")                 # length M
        b = np.correlate(x, y ** 3, mode="valid")            # b_j = sum_i y[i]^3 x[i+j], j < L
        f = scipy.linalg.cho_solve(cho, b)[::-1]             # R g = b; convolution taps f = g reversed
        f /= np.linalg.norm(f)
    return np.convolve(x, f, mode="valid")[:M]


def kurtogram(x, levels):
    x = x - x.mean()
    length = len(x)
    n = scipy.fft.next_fast_len(length, real=True)
    t = length // 32
    w = np.ones(length)
    ramp = 0.5 - 0.5 * np.cos(np.pi * (np.arange(t) + 0.5) / t)
    w[:t], w[length - t:] = ramp, ramp[::-1]
    X = scipy.fft.rfft(x * w, n)
    best = (-np.inf, None)
    rows = [1]
    for k in range(1, levels + 1):
        rows.append(2 ** k)
        if k < levels:
            rows.append(3 * 2 ** (k - 1))
    for bands in rows:
        edges = np.round(np.arange(bands + 1) * (n // 2) / bands).astype(int)
        m = int(np.max(np.diff(edges)))
        for b in range(bands):
            c = scipy.fft.ifft(X[edges[b]:edges[b + 1]], m)
            lo, hi = int(np.ceil(m * t / n)), int(np.floor(m * (length - t) / n))
            p = np.abs(c[lo:hi]) ** 2
            sk = np.mean(p ** 2) / np.mean(p) ** 2 - 2
            if sk > best[0]:
                best = (sk, (edges[b] / n, edges[b + 1] / n))
    return best


def ses(x, band):
    x = x - x.mean()
    length = len(x)
    n = scipy.fft.next_fast_len(length)
    X = scipy.fft.fft(x, n)
    f = np.arange(n) / n
    X[(f < band[0]) | (f > band[1])] = 0
    z = scipy.fft.ifft(2 * X)[:length]
    e = np.abs(z) ** 2
    return 2 * np.abs(scipy.fft.rfft(e - e.mean(), n)) / length, e


def amplitude(x):
    w = scipy.signal.get_window("hann", len(x), fftbins=False)
    n = scipy.fft.next_fast_len(len(x), real=True)
    return 2 * np.abs(scipy.fft.rfft((x - x.mean()) * w, n)) / w.sum()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    x = window()
    keys = ("moments", "lp_fit", "lp_filter", "med", "kurtogram", "ses", "spectra")
    wall = {k: [] for k in keys + ("chain",)}
    cpu = {k: [] for k in keys + ("chain",)}
    for _ in range(args.repeats):
        marks = []

        def mark():
            marks.append((time.perf_counter(), time.process_time()))

        mark()
        moments(x)
        mark()
        a = lp_fit(x, ORDER)
        mark()
        e = lp_filter(x, a)
        moments(e)
        mark()
        y = med(e, MED_L, MED_IT)
        mark()
        _, band = kurtogram(y, LEVELS)
        mark()
        _, sq = ses(y, band)
        mark()
        amplitude(x)
        amplitude(sq)
        mark()
        for i, k in enumerate(keys):
            wall[k].append(marks[i + 1][0] - marks[i][0])
            cpu[k].append(marks[i + 1][1] - marks[i][1])
        wall["chain"].append(marks[-1][0] - marks[0][0])
        cpu["chain"].append(marks[-1][1] - marks[0][1])
    out = {"window": N, "repeats": args.repeats,
           "median_s": float(np.median(wall["chain"])),
           "median_cpu_s": float(np.median(cpu["chain"])),
           "stages_median_s": {k: float(np.median(wall[k])) for k in keys},
           "stages_median_cpu_s": {k: float(np.median(cpu[k])) for k in keys},
           "scipy": scipy.__version__, "numpy": np.__version__}
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
