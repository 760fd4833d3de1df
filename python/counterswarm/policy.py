"""Policies trained by the C++ trainers, acting from Python without Python's torch.

``Policy.load(path)`` reads a PPO checkpoint (``counterswarm train --env NAME`` or
``counterswarm perimeter train``: ``RUN/checkpoints/*.ckpt``) through the C++ loader
(rl/ppo/policy.h, the fused CPU network by default), or a SAC checkpoint of ``counterswarm
dogfight train`` (``RUN/generations/g<N>/policy.ckpt``) through the league's frozen actor
(rl/league/player.h); ``act(obs)`` maps observations laid out as the env returns them to
actions.
"""
from __future__ import annotations

import os
from typing import Any, Dict, List, Optional

import numpy as np

__all__ = ["Policy"]


def _policy_module():
    try:
        from . import _policy  # type: ignore
    except ImportError as e:  # built without libtorch (COUNTERSWARM_WITH_TORCH=OFF)
        raise RuntimeError("counterswarm was built without libtorch: Policy is not available "
                           f"({e})") from None
    return _policy


def _resolve_path(p: str) -> str:
    if not os.path.isdir(p):
        return p
    c = os.path.join(p, "checkpoints", "latest.ckpt")
    if os.path.exists(c):  # a `train` / `perimeter train` run
        return c
    gens = os.path.join(p, "generations")  # a `dogfight train` league: the newest generation
    if os.path.isdir(gens):
        best = None
        for g in os.listdir(gens):
            f = os.path.join(gens, g, "policy.ckpt")
            if g.startswith("g") and g[1:].isdigit() and os.path.exists(f):
                if best is None or int(g[1:]) > best[0]:
                    best = (int(g[1:]), f)
        if best:
            return best[1]
    raise ValueError(f"run directory '{p}' has no checkpoints/latest.ckpt or "
                     "generations/g<N>/policy.ckpt")


class Policy:
    """The actor of a checkpoint of the C++ trainers: PPO (``train``, ``perimeter train``:
    its embedding, mean head and σ) or SAC (``dogfight train``: the squashed Gaussian
    actor, actions tanh(μ) in [−1, 1])."""

    def __init__(self, core: Any, kind: str = "ppo", env_name: str = "", env_config: str = ""):
        self._p = core
        self.kind = kind
        self._env_name = env_name
        self._env_config = env_config
        if kind == "sac":
            from .envs import env_spec
            spec = env_spec(env_name, env_config or None)
            self._fields = [(f["name"], tuple(f["shape"])) for f in spec["obs"]]

    @classmethod
    def load(cls, path: "str | os.PathLike[str]", env: Optional[str] = None,
             config: Any = None) -> "Policy":
        """Loads checkpoint ``path``: a ``.ckpt`` file, or a run directory (a ``train`` run:
        ``checkpoints/latest.ckpt``, what ``counterswarm eval RUN`` loads; a ``dogfight
        train`` league: its newest ``generations/g<N>/policy.ckpt``). A PPO checkpoint names
        its env; a SAC checkpoint does not: ``env`` (default ``"dogfight"``) and ``config``
        say which env's observation layout it acts on. ValueError naming the file when it is
        missing, corrupt or of another kind."""
        p = _resolve_path(os.fspath(path))
        mod = _policy_module()
        kind = mod.checkpoint_kind(p)
        if kind == "sac":
            from .envs import env_spec
            name = env or "dogfight"
            spec = env_spec(name, config)
            obs_dim = sum(int(np.prod(f["shape"])) for f in spec["obs"])
            core = mod.SacPolicy(p, obs_dim, spec["action"]["dim"])
            cfg = config if isinstance(config, str) else ("" if config is None else None)
            if cfg is None:
                from .envs import resolve_config
                cfg = resolve_config(name, config)
            return cls(core, "sac", name, cfg)
        return cls(mod.Policy(p), "ppo")

    @property
    def env_name(self) -> str:
        """The registry name of the env it acts on (PPO: the env it was trained on)."""
        return self._p.env_name if self.kind == "ppo" else self._env_name

    @property
    def env_config(self) -> str:
        """That env's config (TOML text): ``counterswarm.make(p.env_name, p.env_config)``
        builds the env it acts on."""
        return self._p.env_config if self.kind == "ppo" else self._env_config

    @property
    def action_dim(self) -> int:
        return self._p.action_dim

    @property
    def embedding_kind(self) -> str:
        """PPO: "concat", "mean" or "attention"; SAC: "mlp"."""
        return self._p.embedding_kind if self.kind == "ppo" else "mlp"

    @property
    def backend(self) -> str:
        return self._p.backend if self.kind == "ppo" else "fused"

    @property
    def action_std(self) -> np.ndarray:
        """PPO's σ per action dimension (SAC's σ depends on the observation: RuntimeError)."""
        if self.kind != "ppo":
            raise RuntimeError("a SAC actor's sigma depends on the observation")
        return np.asarray(self._p.action_std, np.float32)

    @property
    def field_names(self) -> List[str]:
        if self.kind == "ppo":
            return list(self._p.field_names)
        return [n for n, _ in self._fields]

    def _act_sac(self, obs: Dict[str, Any], deterministic: bool, seed: int) -> np.ndarray:
        parts, lead = [], None
        for name, shape in self._fields:
            if name not in obs:
                raise KeyError(f"observation field '{name}' missing (got: {', '.join(obs)})")
            a = np.asarray(obs[name], np.float32)
            k = a.ndim - len(shape)
            if k < 0 or tuple(a.shape[k:]) != shape:
                raise ValueError(f"observation field '{name}' has shape {a.shape}, expected "
                                 f"(..., {', '.join(map(str, shape))})")
            if lead is None:
                lead = a.shape[:k]
            elif a.shape[:k] != lead:
                raise ValueError(f"observation field '{name}' has leading shape {a.shape[:k]}, "
                                 f"the other fields {lead}")
            parts.append(a.reshape(-1, int(np.prod(shape))))
        flat = np.ascontiguousarray(np.concatenate(parts, axis=1))
        out = self._p.act(flat, bool(deterministic), int(seed))
        return out.reshape(tuple(lead) + (self.action_dim,))

    def act(self, obs: Dict[str, Any], deterministic: bool = True, seed: int = 0) -> np.ndarray:
        """Actions for ``obs``: a dict of the env's fields, each of shape ``(*lead,
        *field_shape)`` (one agent, A agents, or a batch: whatever ``lead`` is). Returns
        float32 ``(*lead, action_dim)``: the mean when ``deterministic`` (PPO: μ; SAC:
        tanh(μ)), else a sample drawn from the C++ ``Rng(seed, 0)``."""
        if not isinstance(obs, dict):
            raise ValueError("obs must be a dict of the env's observation fields")
        if self.kind == "sac":
            return self._act_sac(obs, deterministic, seed)
        names = self.field_names
        first = np.asarray(obs[names[0]]) if names[0] in obs else None
        actions = self._p.act(obs, bool(deterministic), int(seed))
        if first is None:
            return actions
        # Leading dimensions: the first field's dims beyond its per-agent shape.
        rows = actions.shape[0]
        per = first.size // rows if rows else 0
        lead = first.shape
        for k in range(len(lead), -1, -1):
            if int(np.prod(lead[k:], dtype=np.int64)) == per:
                lead = lead[:k]
                break
        return actions.reshape(tuple(lead) + (self.action_dim,))

    def evaluate(self, episodes: int, seed: int = 0) -> List[dict]:
        """PPO: the C++ eval (``counterswarm eval``'s engine): ``episodes`` deterministic
        episodes of the trained env, env k seeded ``Rng(seed, k)``; their statistics.
        (SAC: RuntimeError; ``counterswarm dogfight eval`` plays the league's tournament.)"""
        if self.kind != "ppo":
            raise RuntimeError("evaluate() is the PPO eval; for a dogfight league use "
                               "`counterswarm dogfight eval RUN`")
        return self._p.evaluate(int(episodes), int(seed))

    def __repr__(self) -> str:
        return f"counterswarm.Policy({self.kind}, env={self.env_name!r}, embedding={self.embedding_kind!r})"
