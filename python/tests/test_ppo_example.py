"""The CleanRL-style PPO example (python/examples/ppo_perimeter.py) learns: a seeded small
budget must raise the mean team return of the last episodes over the first ones by at
least MARGIN (3-vs-3 perimeter; a loss is -300, a win +300)."""
import os
import sys

import pytest

torch = pytest.importorskip("torch", reason="python3-torch is needed for the PPO example")

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "examples"))
import ppo_perimeter  # noqa: E402

MARGIN = 100.0


def test_ppo_example_improves_return():
    lines = []
    summary, _ = ppo_perimeter.train(num_envs=16, updates=30, rollout_steps=64, seed=1,
                                     log=lines.append)
    assert summary["episodes"] >= 40, summary
    assert summary["last_return"] - summary["first_return"] >= MARGIN, (summary, lines[-3:])
