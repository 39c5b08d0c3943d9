"""Four threads calling flutter_boundary against the same calls in turn (issue 43's target:
under 0.4 of the serial time on four cores, under 0.6 on two). Prints the core count, both
times (best of five) and their ratio. Run after `pip install ./python`:

    python python/benches/threads.py
"""

import os
import time
from concurrent.futures import ThreadPoolExecutor

import stallfit

# Four calls of four root angles each (the crate already spreads one call's angles over the
# cores with rayon), and four calls of one angle each (nothing for the crate to spread).
CHUNKS = {
    "4 angles a call": [[float(a) for a in range(i, 16, 4)] for i in range(4)],
    "1 angle a call": [[float(a)] for a in (2, 6, 10, 14)],
}


def serial(chunks):
    return [stallfit.flutter_boundary(c) for c in chunks]


def threaded(chunks):
    with ThreadPoolExecutor(max_workers=4) as pool:
        return list(pool.map(stallfit.flutter_boundary, chunks))


def best(f, chunks, n=5):
    times = []
    for _ in range(n):
        t = time.perf_counter()
        f(chunks)
        times.append(time.perf_counter() - t)
    return min(times)


if __name__ == "__main__":
    cores = os.cpu_count()
    for name, chunks in CHUNKS.items():
        s, t = best(serial, chunks), best(threaded, chunks)
        print(
            f"cores {cores}, {name}: serial {s * 1e3:.1f} ms, "
            f"4 threads {t * 1e3:.1f} ms, ratio {t / s:.2f}"
        )
