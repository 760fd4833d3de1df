#!/usr/bin/env python3
"""Python binding overhead (docs/python.md "Measured"; not a timed test).

1. Batched step of N perimeter envs (default 1024, 10 v 10) through
   ``counterswarm.VectorEnv.step`` (zero-copy views, action checks, team-reward sum), vs the
   same ``BatchedEnv::Step`` loop timed inside C++ (``_core.bench_batched_step``); same
   envs, seed and thread count, alternating, best of ``--repeats``.
2. Single-env step overhead: ``counterswarm.Env.step`` of the flight and perimeter envs
   minus the C++ step time of the same env (a 1-env C++ batch), in microseconds.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/bench_step.py
"""
import argparse
import json
import time

import numpy as np

import counterswarm as cs
from counterswarm import _core


def py_batched(name, config, n, steps, seed, threads):
    env = cs.make_vec(name, n, config, seed=seed, num_threads=threads)
    env.reset()
    rng = np.random.default_rng(seed)
    acts = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
    env.step(acts)
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(acts)
    dt = time.perf_counter() - t0
    env.close()
    return dt


def py_single(name, config, steps, seed):
    env = cs.make(name, config, seed=seed)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    acts = rng.uniform(-1, 1, (64,) + env.action_space.shape).astype(np.float32)
    t0 = time.perf_counter()
    for i in range(steps):
        _, _, term, trunc, _ = env.step(acts[i % 64])
        if term or trunc:
            env.reset()
    return (time.perf_counter() - t0) / steps


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--num-envs", type=int, default=1024)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--single-steps", type=int, default=20000)
    a = p.parse_args()
    cfg = None  # perimeter defaults: 10 v 10
    best_py, best_cpp = float("inf"), float("inf")
    for _ in range(a.repeats):
        best_cpp = min(best_cpp, _core.bench_batched_step("perimeter", cfg, a.num_envs, a.steps, 1, a.threads))
        best_py = min(best_py, py_batched("perimeter", cfg, a.num_envs, a.steps, 1, a.threads))
    out = {"batched": {"env": "perimeter 10v10", "num_envs": a.num_envs, "threads": a.threads,
                       "steps": a.steps, "python_ms_per_step": 1e3 * best_py / a.steps,
                       "cpp_ms_per_step": 1e3 * best_cpp / a.steps,
                       "python_over_cpp": best_py / best_cpp}}
    single = {}
    for name, c in (("flight", None), ("perimeter", None)):
        cpp = min(_core.bench_batched_step(name, c, 1, a.single_steps, 1, 1) for _ in range(3)) / a.single_steps
        py = min(py_single(name, c, a.single_steps, 1) for _ in range(3))
        single[name] = {"python_us_per_step": 1e6 * py, "cpp_us_per_step": 1e6 * cpp,
                        "overhead_us": 1e6 * (py - cpp)}
    out["single"] = single
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
