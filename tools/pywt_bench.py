#!/usr/bin/env python3
# PyWavelets beside `meshwave bench --stage wavelet`: db3, periodization, 3 float32 channels of
# N x N, down to 8 x 8; median of 10 runs after a warm-up. Usage: pywt_bench.py [N] (default 1024).
import time, numpy as np, pywt, statistics, sys
n = int(sys.argv[1]) if len(sys.argv) > 1 else 1024
x = np.random.default_rng(1).standard_normal((3, n, n)).astype(np.float32)
levels = int(np.log2(n // 8))
f, i = [], []
for r in range(11):
    t = time.perf_counter(); c = [pywt.wavedec2(x[k], 'db3', mode='periodization', level=levels) for k in range(3)]; t1 = time.perf_counter()
    y = [pywt.waverec2(c[k], 'db3', mode='periodization') for k in range(3)]; t2 = time.perf_counter()
    if r: f.append((t1 - t) * 1e3); i.append((t2 - t1) * 1e3)
print(f"pywt {pywt.__version__} {n}^2 x3 db3 levels {levels}: forward {statistics.median(f):.1f} ms inverse {statistics.median(i):.1f} ms")
