"""Every registered env as a Gymnasium-style ``Env``, a ``VectorEnv`` over the batched C++
core, and a PettingZoo-style ``ParallelEnv`` (docs/python.md).

Layout of one env's observation: a dict of the spec's fields (``env_spec(name)["obs"]``),
float32. For a single-agent env (flight) field ``f`` has the per-agent shape of the spec;
for an env with A > 1 agents (perimeter: the defenders; dogfight: trainee and trainer) it
has shape ``(A, *shape)`` and the action has shape ``(A, action_dim)``. The Gymnasium
reward is then the team reward (sum over the agents); the per-agent rewards are in
``info["rewards"]``. The ParallelEnv gives each agent its own rows instead.
"""
from __future__ import annotations

import os
from typing import Any, Dict as TDict, List, Optional, Tuple

import numpy as np

from . import _core
from . import spaces as _spaces

__all__ = ["Env", "VectorEnv", "ParallelEnv", "make", "make_vec", "parallel_env",
           "env_names", "env_spec", "resolve_config", "AUTORESET_MODE"]

#: The vector env's autoreset mode, in Gymnasium 1.x's terms (``AutoresetMode.SAME_STEP``):
#: the step that ends env e's episode returns the FIRST observation of its next episode;
#: the last observation of the finished one is in ``infos["final_obs"]`` (rows where
#: ``infos["_final_obs"]`` is True).
AUTORESET_MODE = "SameStep"


def env_names() -> List[str]:
    """Names of the registered envs (``counterswarm env list``)."""
    return [n for n, _ in _core.env_names()]


def _check_name(name: str) -> None:
    names = env_names()
    if name not in names:
        raise KeyError(f"unknown env '{name}' (known: {', '.join(names)})")


def env_spec(name: str, config: Any = None) -> dict:
    """The spec (env card) of env ``name`` with ``config`` (dict, TOML text or None)."""
    _check_name(name)
    return _core.env_spec(name, config)


def resolve_config(name: str, config: Any = None) -> str:
    """The fully resolved config of env ``name`` (defaults filled in), TOML text."""
    _check_name(name)
    return _core.resolve_config(name, config)


def _field_bounds(field: dict) -> Tuple[np.ndarray, np.ndarray]:
    shape = tuple(field["shape"])
    if not field["low"]:
        return (np.full(shape, -np.inf, np.float32), np.full(shape, np.inf, np.float32))
    low = np.asarray(field["low"], np.float32)
    high = np.asarray(field["high"], np.float32)
    if field["kind"] == "mask":
        return np.broadcast_to(low, shape).copy(), np.broadcast_to(high, shape).copy()
    return np.broadcast_to(low, shape).copy(), np.broadcast_to(high, shape).copy()


def _obs_space(spec: dict, lead: Tuple[int, ...]):
    fields = {}
    for f in spec["obs"]:
        lo, hi = _field_bounds(f)
        shape = lead + tuple(f["shape"])
        fields[f["name"]] = _spaces.box(np.broadcast_to(lo, shape), np.broadcast_to(hi, shape),
                                        shape, np.float32)
    return _spaces.dict_space(fields)


def _action_space(spec: dict, lead: Tuple[int, ...]):
    a = spec["action"]
    dim = a["dim"]
    lo = np.asarray(a["low"], np.float32) if a["low"] else np.full(dim, -np.inf, np.float32)
    hi = np.asarray(a["high"], np.float32) if a["high"] else np.full(dim, np.inf, np.float32)
    shape = lead + (dim,)
    return _spaces.box(np.broadcast_to(lo, shape), np.broadcast_to(hi, shape), shape, np.float32)


def _check_options(options: Optional[dict], allowed=()) -> dict:
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict or None, got {type(options).__name__}")
    for k in options:
        if k not in allowed:
            raise KeyError(f"unknown reset option '{k}' (known: {', '.join(allowed) or 'none'})")
    return options


def _check_seed(seed: Any) -> Optional[int]:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an int >= 0 or None, got {seed!r}")
    if seed < 0 or seed > 2**63 - 1:
        raise ValueError(f"seed must be in [0, 2**63 - 1], got {seed}")
    return int(seed)


def _as_actions(action: Any, shape: Tuple[int, ...]) -> np.ndarray:
    """float32 C-contiguous actions of exactly `shape`; ValueError naming what was wrong."""
    a = np.asarray(action)
    if a.dtype != np.float32:
        if a.dtype.kind == "f" and a.dtype != np.float32:
            # float64 (Python floats, torch.double) is converted; anything else is refused.
            a = a.astype(np.float32)
        else:
            raise ValueError(f"action must be float32 (or float64) of shape {shape}, got dtype {a.dtype}")
    if a.shape != shape:
        raise ValueError(f"action has shape {a.shape}, expected {shape}")
    return np.ascontiguousarray(a)


def _default_seed() -> int:
    return int.from_bytes(os.urandom(8), "little") >> 1


class Env:
    """One env of the registry with Gymnasium's ``Env`` API.

    ``reset(seed=None, options=None) -> (obs, info)``;
    ``step(action) -> (obs, reward, terminated, truncated, info)``.
    ``reset(seed=s)`` restarts the env's random stream as the C++ ``Rng(s, stream)`` with
    ``stream = options.get("stream", 0)``, so env ``k`` of ``make_vec(name, seed=s)`` is
    ``make(name).reset(seed=s, options={"stream": k})``. ``step`` after the episode ended
    raises RuntimeError (call ``reset()``); a closed env raises RuntimeError too.
    """

    metadata = {"render_modes": [], "render_fps": None}
    render_mode = None
    #: Gymnasium's registration spec (``gymnasium.envs.registration.EnvSpec``); None here:
    #: the env's own spec (fields, bounds, card) is ``spec_dict``.
    spec = None

    def __init__(self, name: str, config: Any = None, seed: Optional[int] = None,
                 render_mode: Optional[str] = None):
        _check_name(name)
        if render_mode is not None:
            raise ValueError(f"render_mode must be None (no renderer), got {render_mode!r}")
        self._seed = _check_seed(seed) if seed is not None else _default_seed()
        self._env = _core.SingleEnv(name, config, self._seed)
        self.spec_dict = self._env.spec
        self.name = name
        self.agents_per_env = self.spec_dict["agents_per_env"]
        self._multi = self.agents_per_env > 1
        lead = (self.agents_per_env,) if self._multi else ()
        self._lead = lead
        self.observation_space = _obs_space(self.spec_dict, lead)
        self.action_space = _action_space(self.spec_dict, lead)
        self._action_shape = lead + (self.spec_dict["action"]["dim"],)
        self.metadata = dict(Env.metadata, name=name, dt_s=self.spec_dict["dt_s"],
                             max_ticks=self.spec_dict["max_ticks"])
        self._np_random = None

    @property
    def unwrapped(self) -> "Env":
        return self

    @property
    def closed(self) -> bool:
        """Whether close() was called."""
        return self._env.closed

    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self._np_random = np.random.default_rng(self._seed)
        return self._np_random

    def _obs(self, raw: dict) -> dict:
        if self._multi:
            return raw
        return {k: v.reshape(v.shape[1:]) for k, v in raw.items()}

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode; returns ``(obs, info)``."""
        opts = _check_options(options, ("stream",))
        seed = _check_seed(seed)
        stream = int(opts.get("stream", 0))
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
        elif "stream" in opts:
            raise ValueError("options['stream'] needs a seed")
        raw = self._env.reset(seed, stream)
        return self._obs(raw), {}

    def step(self, action: Any):
        """One tick; returns ``(obs, reward, terminated, truncated, info)``."""
        if self._env.closed:
            raise RuntimeError(f"env '{self.name}' is closed")
        a = _as_actions(action, self._action_shape)
        raw, rewards, terminated, truncated, stats = self._env.step(a)
        info: TDict[str, Any] = {"rewards": rewards}
        if stats is not None:
            info["episode"] = stats
        reward = float(rewards.sum()) if self._multi else float(rewards[0])
        return self._obs(raw), reward, bool(terminated), bool(truncated), info

    def render(self):
        """No renderer (render_mode is always None): returns None."""
        return None

    def close(self) -> None:
        """Frees the C++ env; later calls raise RuntimeError."""
        self._env.close()

    def state_hash(self) -> int:
        """Hash of the full simulated state (determinism checks)."""
        return self._env.state_hash()

    def resolved_config(self) -> str:
        """The env's fully resolved config, TOML text."""
        return self._env.resolved_config()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self) -> str:
        return f"counterswarm.Env({self.name!r})"


class VectorEnv:
    """``num_envs`` envs stepped together by the C++ batched core (Gymnasium ``VectorEnv``).

    Observations are a dict of field arrays ``(num_envs, *single_shape)``; rewards
    ``(num_envs,)`` float32 (the team reward of each env; per-agent rewards in
    ``infos["rewards"]``, shape ``(num_envs, agents)``); terminations / truncations
    ``(num_envs,)`` bool. Autoreset: ``AUTORESET_MODE`` (same step; see the module).

    ``copy=False`` (default): the arrays returned by ``reset``/``step`` (obs, rewards,
    terminations, truncations, ``infos["rewards"]``, ``infos["final_obs"]``) are zero-copy
    NumPy views of the C++ buffers, valid until the next ``step``/``reset`` overwrites them
    (the same arrays every step; copy what you keep; rows of ``final_obs`` are meaningful
    only where ``infos["_final_obs"]``). ``copy=True``: fresh copies.
    ``num_threads`` > 1 steps the envs on a C++ thread pool (results identical).
    The GIL is released while C++ steps.
    """

    metadata = {"render_modes": [], "autoreset_mode": AUTORESET_MODE}
    render_mode = None
    spec = None  # see Env.spec

    def __init__(self, name: str, num_envs: int, config: Any = None, seed: int = 0,
                 num_threads: int = 1, copy: bool = False):
        _check_name(name)
        self._core = _core.BatchedEnv(name, config, int(num_envs), _check_seed(seed), int(num_threads))
        self.name = name
        self.num_envs = int(num_envs)
        self.copy = bool(copy)
        self.spec_dict = self._core.spec
        A = self.agents_per_env = self.spec_dict["agents_per_env"]
        self._multi = A > 1
        lead = (A,) if self._multi else ()
        self.single_observation_space = _obs_space(self.spec_dict, lead)
        self.single_action_space = _action_space(self.spec_dict, lead)
        self.observation_space = _obs_space(self.spec_dict, (self.num_envs,) + lead)
        self.action_space = _action_space(self.spec_dict, (self.num_envs,) + lead)
        self._action_shape = (self.num_envs,) + lead + (self.spec_dict["action"]["dim"],)
        self.metadata = dict(VectorEnv.metadata, name=name)
        names = [f["name"] for f in self.spec_dict["obs"]]
        E = self.num_envs
        # The views (fixed for the object's life; the C++ buffers never move).
        self._obs_views = {}
        self._final_views = {}
        for i, n in enumerate(names):
            v, fv = self._core.obs(i), self._core.final_obs(i)
            if not self._multi:
                v, fv = v.reshape((E,) + v.shape[2:]), fv.reshape((E,) + fv.shape[2:])
            self._obs_views[n], self._final_views[n] = v, fv
        self._reward_view = self._core.rewards()
        self._term_view = self._core.terminated()
        self._trunc_view = self._core.truncated()
        self._team_reward = np.zeros(E, np.float32)
        self._done = np.zeros(E, bool)
        self._ep_return = np.zeros(E, np.float64)
        self._ep_length = np.zeros(E, np.int64)

    def _out(self, d: dict) -> dict:
        return {k: v.copy() for k, v in d.items()} if self.copy else dict(d)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Resets every env; ``seed=s``: env e restarts its stream as ``Rng(s, e)``.
        Returns ``(obs, infos)``."""
        _check_options(options)
        if isinstance(seed, (list, tuple)):
            raise ValueError("seed must be one int (env e gets stream Rng(seed, e)), not a list")
        self._core.reset(_check_seed(seed))
        self._ep_return[:] = 0
        self._ep_length[:] = 0
        return self._out(self._obs_views), {}

    def step(self, actions: Any):
        """Steps every env; returns ``(obs, rewards, terminations, truncations, infos)``."""
        if self._core.closed:
            raise RuntimeError(f"vector env '{self.name}' is closed")
        a = _as_actions(actions, self._action_shape)
        self._core.step(a)
        np.sum(self._reward_view, axis=1, out=self._team_reward)
        term, trunc = self._term_view, self._trunc_view
        np.logical_or(term, trunc, out=self._done)
        self._ep_return += self._team_reward
        self._ep_length += 1
        infos: TDict[str, Any] = {"rewards": self._reward_view.copy() if self.copy else self._reward_view}
        if self._done.any():
            done = self._done.copy()
            infos["final_obs"] = self._out(self._final_views)
            infos["_final_obs"] = done
            infos["episode"] = {"r": np.where(done, self._ep_return, 0.0),
                                "l": np.where(done, self._ep_length, 0)}
            infos["_episode"] = done
            self._ep_return[done] = 0
            self._ep_length[done] = 0
        rewards = self._team_reward.copy() if self.copy else self._team_reward
        return (self._out(self._obs_views), rewards,
                term.copy() if self.copy else term, trunc.copy() if self.copy else trunc, infos)

    def take_finished_episodes(self) -> List[dict]:
        """Statistics of the episodes finished since the last call (C++ ``EpisodeStats``:
        team_reward, length, win, loss, env, and the env's extras)."""
        return self._core.take_finished_episodes()

    def state_hash(self) -> int:
        return self._core.state_hash()

    def render(self):
        return None

    def close(self) -> None:
        """Frees the C++ envs (views stay readable; step/reset raise RuntimeError)."""
        self._core.close()

    @property
    def unwrapped(self) -> "VectorEnv":
        return self

    @property
    def closed(self) -> bool:
        """Whether close() was called."""
        return self._core.closed

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self) -> str:
        return f"counterswarm.VectorEnv({self.name!r}, num_envs={self.num_envs})"


class ParallelEnv:
    """A multi-agent env with PettingZoo's ``ParallelEnv`` API.

    ``possible_agents``: ``"<team>_<i>"`` (i counts within the team, from the spec's teams);
    ``observation_space(agent)`` / ``action_space(agent)``: one agent's Dict / Box;
    ``reset(seed=, options=) -> (observations, infos)``;
    ``step(actions) -> (observations, rewards, terminations, truncations, infos)``, all
    dicts keyed by the agents that acted. An agent whose episode ended is removed from
    ``agents`` (the envs registered today end every agent's episode together, so
    ``agents`` becomes empty); acting for an agent that is not in ``agents`` is a
    ValueError, and so is leaving a live agent out.
    """

    metadata = {"render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, name: str, config: Any = None, seed: Optional[int] = None):
        self._env = Env(name, config, seed)
        spec = self._env.spec_dict
        self.spec_dict = spec
        self.name = name
        self.metadata = dict(ParallelEnv.metadata, name=name)
        counts: TDict[int, int] = {}
        self.possible_agents = []
        for team in spec["team_of"]:
            k = counts.get(team, 0)
            counts[team] = k + 1
            self.possible_agents.append(f"{spec['teams'][team]}_{k}")
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._obs_space = _obs_space(spec, ())
        self._act_space = _action_space(spec, ())
        self._spaces_obs = {a: _obs_space(spec, ()) for a in self.possible_agents}
        self._spaces_act = {a: _action_space(spec, ()) for a in self.possible_agents}
        self.agents: List[str] = []
        self._dim = spec["action"]["dim"]
        #: Every possible agent's spaces (PettingZoo's optional dict attributes).
        self.observation_spaces = self._spaces_obs
        self.action_spaces = self._spaces_act

    @property
    def num_agents(self) -> int:
        return len(self.agents)

    @property
    def max_num_agents(self) -> int:
        return len(self.possible_agents)

    def observation_space(self, agent: str):
        """One agent's observation space (a Dict of its fields)."""
        if agent not in self._spaces_obs:
            raise KeyError(f"unknown agent '{agent}' (agents: {', '.join(self.possible_agents)})")
        return self._spaces_obs[agent]

    def action_space(self, agent: str):
        """One agent's action space (Box of action_dim)."""
        if agent not in self._spaces_act:
            raise KeyError(f"unknown agent '{agent}' (agents: {', '.join(self.possible_agents)})")
        return self._spaces_act[agent]

    def _split(self, obs: dict) -> dict:
        A = len(self.possible_agents)
        if A == 1:
            return {self.possible_agents[0]: obs}
        return {a: {k: v[i] for k, v in obs.items()} for i, a in enumerate(self.possible_agents)
                if a in self.agents}

    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None):
        obs, _ = self._env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._split(obs), {a: {} for a in self.agents}

    def step(self, actions: TDict[str, Any]):
        if not self.agents:
            raise RuntimeError("every agent's episode has ended: call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions must be a dict keyed by agent, got {type(actions).__name__}")
        for a in actions:
            if a not in self.agents:
                why = "unknown" if a not in self._index else "not alive (its episode ended)"
                raise ValueError(f"action for agent '{a}', which is {why}; live agents: "
                                 f"{', '.join(self.agents)}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for live agents {', '.join(missing)}")
        A = len(self.possible_agents)
        joint = np.zeros((A, self._dim), np.float32)
        for a, act in actions.items():
            joint[self._index[a]] = _as_actions(act, (self._dim,))
        obs, _, terminated, truncated, info = self._env.step(joint if A > 1 else joint[0])
        rewards = info["rewards"]
        acted = list(self.agents)
        obs_d = self._split(obs) if A > 1 else {acted[0]: obs}
        rew = {a: float(rewards[self._index[a]]) for a in acted}
        term = {a: terminated for a in acted}
        trunc = {a: truncated for a in acted}
        infos = {a: ({"episode": info["episode"]} if "episode" in info else {}) for a in acted}
        if terminated or truncated:
            self.agents = []
        return obs_d, rew, term, trunc, infos

    def render(self):
        return None

    def state(self) -> np.ndarray:
        raise NotImplementedError("no global state: use the agents' observations")

    def close(self) -> None:
        self._env.close()

    @property
    def unwrapped(self) -> "ParallelEnv":
        return self


def make(name: str, config: Any = None, seed: Optional[int] = None, **kwargs) -> Env:
    """``counterswarm.make("flight")``: env ``name`` as a Gymnasium-style :class:`Env`.

    ``config``: the env's TOML table as a dict (``{"observation": {"max_foes": 8}}`` or
    dotted ``{"observation.max_foes": 8}``), TOML text, or None for the defaults. An unknown
    env name or config key raises KeyError naming it; a bad value ValueError.
    """
    return Env(name, config, seed, **kwargs)


def make_vec(name: str, num_envs: int, config: Any = None, seed: int = 0, num_threads: int = 1,
             copy: bool = False) -> VectorEnv:
    """``num_envs`` envs ``name`` over the C++ batched core as a :class:`VectorEnv`."""
    return VectorEnv(name, num_envs, config, seed, num_threads, copy)


def parallel_env(name: str, config: Any = None, seed: Optional[int] = None) -> ParallelEnv:
    """Env ``name`` as a PettingZoo-style :class:`ParallelEnv` (one entry per agent)."""
    return ParallelEnv(name, config, seed)
