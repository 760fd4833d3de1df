"""Shared fixtures: the package (built by CMake; PYTHONPATH=<build>/python) and a small
PPO checkpoint trained by the C++ binary (COUNTERSWARM_BINARY, set by ctest)."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def _binary():
    b = os.environ.get("COUNTERSWARM_BINARY")
    if b:
        return b
    try:
        from counterswarm import _paths  # build tree
        return _paths.BINARY
    except ImportError:
        return os.path.join(REPO, "build", "release", "counterswarm")


@pytest.fixture(scope="session")
def binary():
    b = _binary()
    if not os.path.exists(b):
        pytest.fail(f"counterswarm binary not found at {b} (set COUNTERSWARM_BINARY)")
    return b


def train_tiny(binary, out, env, extra=()):
    """A tiny PPO run of the C++ trainer (a few seconds): its run directory."""
    cmd = [binary, "train", "--env", env, "--steps", "1024", "--seed", "3", "--quiet",
           "--out", str(out), "--set", "ppo.num_envs=8", "--set", "ppo.rollout_steps=64",
           "--set", "ppo.minibatch_size=256", "--set", "ppo.epochs=1",
           "--set", "run.log_interval_env_steps=512",
           "--set", "run.checkpoint_interval_env_steps=1024",
           "--set", "run.metrics_window_env_steps=512", *extra]
    env_vars = dict(os.environ, COUNTERSWARM_DATA_DIR=os.environ.get(
        "COUNTERSWARM_DATA_DIR", os.path.join(REPO, "data")))
    r = subprocess.run(cmd, capture_output=True, text=True, env=env_vars, timeout=300)
    if r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return out


@pytest.fixture(scope="session")
def flight_run(binary, tmp_path_factory):
    return train_tiny(binary, tmp_path_factory.mktemp("flight") / "run", "flight")


@pytest.fixture(scope="session")
def perimeter_run(binary, tmp_path_factory):
    return train_tiny(binary, tmp_path_factory.mktemp("perimeter") / "run", "perimeter",
                      ["--set", "model.embedding=mean", "--set", "env.num_defenders=3",
                       "--set", "env.num_attackers=3",
                       # interdictions happen near the start positions, so the returns
                       # depend on the actions (the test must be able to fail)
                       "--set", "env.interdiction_radius_m=1.5"])


@pytest.fixture(scope="session")
def dogfight_run(binary, tmp_path_factory):
    """A one-generation dogfight league of 1000 SAC steps (about a second)."""
    out = tmp_path_factory.mktemp("dogfight") / "run"
    cmd = [binary, "dogfight", "train", "--config", os.path.join(REPO, "configs", "dogfight-quick.toml"),
           "--set", "league.generations=1", "--set", "league.steps_per_generation=1000",
           "--set", "sac.learning_starts=200", "--set", "sac.num_envs=2", "--quiet",
           "--out", str(out)]
    env_vars = dict(os.environ, COUNTERSWARM_DATA_DIR=os.environ.get(
        "COUNTERSWARM_DATA_DIR", os.path.join(REPO, "data")))
    r = subprocess.run(cmd, capture_output=True, text=True, env=env_vars, timeout=300)
    if r.returncode != 0:
        pytest.fail(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return out
