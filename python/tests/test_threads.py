"""The GIL is released while detecting: Python threads detect at once and get the same pairs.

Whether two threads are faster than one is measured by the benchmark (python/bench), not here.
"""

import threading
import time

import numpy as np
from conftest import bimodal_boxes, random_boxes

import mgcd


def test_two_threads_detect_at_once():
    inputs = [random_boxes(50000, seed=s) for s in (1, 2)]
    expected = [mgcd.detect(b, threads=1) for b in inputs]
    results = [None, None]
    barrier = threading.Barrier(2)

    def work(k):
        det = mgcd.Detector()
        barrier.wait()
        for _ in range(3):
            results[k] = det.detect(inputs[k], threads=1)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, expected):
        np.testing.assert_array_equal(got, want)


def test_one_detector_shared_by_threads():
    """Calls on one Detector are serialised: every thread gets its own input's pairs."""
    inputs = [bimodal_boxes(50, 5000, seed=s) for s in range(4)]
    expected = [mgcd.detect(b) for b in inputs]
    det = mgcd.Detector("mgcd")
    failures = []

    def work(k):
        for _ in range(5):
            got = det.detect(inputs[k])
            if not np.array_equal(got, expected[k]):
                failures.append(k)
            det.stats  # reading stats while another thread detects must not deadlock

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads) and not failures


def test_python_runs_while_a_detection_runs():
    """While one thread is inside detect(), another thread's Python code keeps running: with
    the GIL held it would be stopped for the whole call. Counted, not timed: the spinning thread
    must get a fair share of the iterations it gets alone in the same time."""
    boxes = random_boxes(1_500_000, seed=3, size=(0.001, 0.004))

    def spin(seconds):
        n, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            n += 1
        return n

    det = mgcd.Detector()
    det.detect(boxes, threads=1)  # warm
    start = time.perf_counter()
    det.detect(boxes, threads=1)
    call = time.perf_counter() - start
    alone = spin(call)

    done = threading.Event()
    counts = []

    def count_while_detecting():
        n = 0
        while not done.is_set():
            n += 1
        counts.append(n)

    t = threading.Thread(target=count_while_detecting)
    t.start()
    start = time.perf_counter()
    det.detect(boxes, threads=1)
    during = time.perf_counter() - start
    done.set()
    t.join()
    # iterations per second while detecting vs alone; a held GIL gives ~0
    assert counts[0] / during > 0.1 * alone / call, (counts[0], during, alone, call)
