"""The GIL is released while the kernels run: two threads refining at once finish faster than the same
two workloads in turn.

Why this is robust on a noisy 2-core machine: if the module held the GIL, the two threads would run one
after the other and "at once" could never beat "in turn" (ratio >= 1, plus switching). Released, the ideal
is 0.5 on two free cores. Other processes only slow a run down, so the fastest of several interleaved runs
of each mode is the least disturbed measurement of it; and the bound 0.8 (a speed-up of 1.25) still holds
when the second core is partly busy. Each workload is ~15 refinements of 4011 matches (seed/float, tens
of ms each), far above thread start-up costs. The timing test needs the two cores mostly free during at
least one of its rounds (CI runs the Python tests alone, after ctest); on a machine saturated by other
work for the whole test no speed-up can show. The second test does not depend on the load: it checks that
another Python thread runs while one call is inside the pipeline, which is impossible if the GIL is held."""

from __future__ import annotations

import threading
import time

import numpy as np

import lmhls
from conftest import SAMPLE_MATCHES

ROUNDS = 5
CALLS = 15


def workload(m: np.ndarray) -> None:
    for _ in range(CALLS):
        lmhls.refine_fundamental(m[:, :2], m[:, 2:], arch="seed", precision="float")


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def test_two_threads_refine_at_once_faster_than_in_turn():
    m = np.tile(np.loadtxt(SAMPLE_MATCHES / "matches_573.txt"), (7, 1))

    def in_turn():
        workload(m)
        workload(m)

    def at_once():
        threads = [threading.Thread(target=workload, args=(m,)) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    workload(m)  # warm-up: first-touch allocations, caches
    turn, once = [], []
    for _ in range(ROUNDS):
        turn.append(timed(in_turn))
        once.append(timed(at_once))
    ratio = min(once) / min(turn)
    print(f"in turn best {min(turn):.3f} s, at once best {min(once):.3f} s, ratio {ratio:.2f}")
    assert ratio < 0.8, f"two threads at once took {ratio:.2f} of the time in turn: is the GIL held?"


def test_other_python_threads_run_during_a_call(sample_pair):
    """A Python thread keeps recording timestamps while the main thread is inside refine_images (about a
    second of SIFT, matching and LM). Holding the GIL, the C++ call would block that thread for its whole
    duration; the middle 40 % of the call (far longer than the interpreter's 5 ms switch interval, which
    bounds how long the thread may run around the call's edges) must contain its timestamps."""
    stamps: list[float] = []
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            stamps.append(time.perf_counter())

    spinner = threading.Thread(target=spin)
    spinner.start()
    try:
        t0 = time.perf_counter()
        lmhls.refine_images(*sample_pair)
        t1 = time.perf_counter()
    finally:
        stop.set()
        spinner.join()
    lo, hi = t0 + 0.3 * (t1 - t0), t1 - 0.3 * (t1 - t0)
    inside = sum(lo < s < hi for s in stamps)
    assert inside > 100, f"only {inside} timestamps of the other thread during the call: is the GIL held?"
