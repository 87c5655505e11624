"""The GIL is released while C++ registers: Python runs beside a registration, threads share a reference.

What two threads gain in time is for a benchmark to measure, not for a test."""
import threading
import time

import numpy as np

import robicp


def test_python_runs_while_a_registration_does(outdoor):
    """Whatever the cores: the main thread's Python goes on while another thread is inside register."""
    pipeline = robicp.Pipeline.default()
    inside = threading.Event()
    done = threading.Event()

    def register():
        inside.set()
        pipeline.register(*outdoor)
        done.set()

    ticks = 0
    t = threading.Thread(target=register)
    t.start()
    inside.wait()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # A registration of the outdoor pair takes > 50 ms: with the GIL held the loop would not run at all.
    assert ticks > 10


def test_threads_share_a_prepared_reference(outdoor):
    pipeline = robicp.Pipeline.paper("Var. Trim.")
    prepared = pipeline.prepare_reference(outdoor[0])
    starts = [np.eye(4) for _ in range(4)]
    for i, T in enumerate(starts):
        T[:3, 3] = [0.05 * i, 0, 0]
    expected = [pipeline.register(prepared, outdoor[1], T).transform for T in starts]
    got = [None] * 4

    def work(i):
        got[i] = pipeline.register(prepared, outdoor[1], starts[i]).transform

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(e, g)
