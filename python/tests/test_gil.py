"""The GIL is released while C++ steps: Python code runs in another thread meanwhile."""
import threading
import time

import numpy as np

import counterswarm as cs


def count_during(call):
    """Increments counted by the main thread while `call` runs in a worker thread."""
    started, done = threading.Event(), threading.Event()

    def worker():
        started.set()
        call()
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    started.wait()
    time.sleep(0.002)  # let the worker enter the C++ call
    n = 0
    t0 = time.perf_counter()
    while not done.is_set():
        n += 1
    elapsed = time.perf_counter() - t0
    t.join()
    return n, elapsed


def test_world_step_releases_the_gil():
    w = cs.World(map="empty", seed=1)
    w.takeoff()
    n, elapsed = count_during(lambda: w.step(60000))
    assert elapsed > 0.02, "the C++ call must take long enough to measure"
    assert n > 1000, f"main thread ran only {n} iterations in {elapsed:.3f} s: GIL held"


def test_vector_env_step_releases_the_gil():
    v = cs.make_vec("perimeter", 2048, seed=1)
    v.reset()
    a = np.ones(v.action_space.shape, np.float32)

    def many():
        for _ in range(30):
            v._core.step(a)  # one C++ call per step; the GIL is free inside each

    n, elapsed = count_during(many)
    assert n > 1000, f"main thread ran only {n} iterations in {elapsed:.3f} s"
