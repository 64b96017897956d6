"""The GIL is released while the kernels run: two threads refining at once finish faster than the same
two workloads in turn.

Why this is robust on a noisy 2-core machine: if the module held the GIL, the two threads would run one
after the other and "at once" could never beat "in turn" (ratio >= 1, plus switching). Released, the ideal
is 0.5 on two free cores. Other processes only slow a run down, so the fastest of several interleaved runs
of each mode is the least disturbed measurement of it. The bound is 0.97: a held GIL gives 1.0 or more, so
any measurable speed-up proves the release. (Tighter bounds failed on noise: 0.8 failed at 0.81 with the
control at 0.52, since the workers share the memory bus and the per-call array checks run under the GIL;
0.9 failed at 0.92 with the control at 0.90, on a machine whose second core was busy with a fuzzing run.) Each workload is 15 refinements of 4011 matches (seed/float, several
ms each), far above thread start-up costs.

A machine saturated by other work gives no speed-up to anything (Linux's autogroup shares the CPU per
session, not per thread). So the same rounds also time a control that is known to run in parallel,
hashlib's SHA-256 over 16 MB (CPython releases the GIL for it): when even the control does not reach
CONTROL_BOUND of 0.75 (a speed-up of 1.33), the machine has no second core to give and the test is
skipped, saying so, rather than passed or failed on noise. CI runs the Python tests alone, after ctest, where the control passes.

The second test does not depend on the load at all: it checks that another Python thread runs while one
call is inside the pipeline, which is impossible if the GIL is held."""

from __future__ import annotations

import hashlib
import threading
import time

import numpy as np
import pytest

import lmhls
from conftest import SAMPLE_MATCHES

ROUNDS = 5
CALLS = 15
BOUND = 0.97
CONTROL_BOUND = 0.75


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def best_ratio(workload, rounds=ROUNDS) -> float:
    """min(two threads at once) / min(the two workloads in turn), over interleaved rounds."""

    def in_turn():
        workload()
        workload()

    def at_once():
        threads = [threading.Thread(target=workload) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    workload()  # warm-up: first-touch allocations, caches
    turn, once = [], []
    for _ in range(rounds):
        turn.append(timed(in_turn))
        once.append(timed(at_once))
    return min(once) / min(turn)


def test_two_threads_refine_at_once_faster_than_in_turn():
    m = np.tile(np.loadtxt(SAMPLE_MATCHES / "matches_573.txt"), (7, 1))

    def refine():
        for _ in range(CALLS):
            lmhls.refine_fundamental(m[:, :2], m[:, 2:], arch="seed", precision="float")

    data = bytes(16 << 20)

    def control():
        for _ in range(4):
            hashlib.sha256(data).digest()

    ratio = best_ratio(refine)
    control_ratio = best_ratio(control)
    print(f"lmhls at once / in turn {ratio:.2f}; control (sha256) {control_ratio:.2f}")
    if control_ratio >= CONTROL_BOUND:
        pytest.skip(f"no free second core: even the GIL-free control ran at {control_ratio:.2f} of the time in turn")
    assert ratio < BOUND, f"two threads at once took {ratio:.2f} of the time in turn (control {control_ratio:.2f}): is the GIL held?"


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
