"""counterswarm: the C++ counter-drone toolkit from Python (docs/python.md).

    import counterswarm as cs
    env = cs.make("flight")                     # Gymnasium-style Env
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    venv = cs.make_vec("perimeter", num_envs=1024, seed=1)   # batched C++ core
    penv = cs.parallel_env("perimeter")         # PettingZoo-style ParallelEnv
    world = cs.World(map="empty", seed=1)       # the flight API (AirSim's verbs)
    policy = cs.Policy.load("runs/flight-s1")   # a C++-trained PPO actor

Names: :func:`make`, :func:`make_vec`, :func:`parallel_env`, :class:`Env`,
:class:`VectorEnv`, :class:`ParallelEnv`, :func:`env_names`, :func:`env_spec`,
:func:`resolve_config`, :class:`World`, :class:`Drone`, :class:`Policy`, :mod:`spaces`,
:mod:`comms` (radio models and the formation trial over NumPy arrays).
"""
import os as _os

try:
    from . import _paths as _paths  # written by the build (build tree only)

    if not _os.environ.get("COUNTERSWARM_DATA_DIR") and _os.path.isdir(_paths.DATA_DIR):
        _os.environ["COUNTERSWARM_DATA_DIR"] = _paths.DATA_DIR
except ImportError:  # an installed wheel: <site-packages>/share/counterswarm
    _wheel_data = _os.path.join(_os.path.dirname(_os.path.dirname(_os.path.abspath(__file__))),
                                "share", "counterswarm")
    if not _os.environ.get("COUNTERSWARM_DATA_DIR") and _os.path.isdir(_wheel_data):
        _os.environ["COUNTERSWARM_DATA_DIR"] = _wheel_data

from . import _core  # noqa: E402
from . import comms  # noqa: E402
from . import spaces  # noqa: E402
from .envs import (AUTORESET_MODE, Env, ParallelEnv, VectorEnv, env_names, env_spec,  # noqa: E402
                   make, make_vec, parallel_env, resolve_config)
from .flight import Drone, World, WorldSnapshot  # noqa: E402
from .policy import Policy  # noqa: E402

__version__ = "0.1.0"

__all__ = ["make", "make_vec", "parallel_env", "Env", "VectorEnv", "ParallelEnv", "env_names",
           "env_spec", "resolve_config", "AUTORESET_MODE", "World", "Drone", "WorldSnapshot", "Policy", "spaces", "comms",
           "__version__"]
