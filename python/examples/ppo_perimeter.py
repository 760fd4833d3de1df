#!/usr/bin/env python3
"""A short CleanRL-style PPO in PyTorch over counterswarm's vector env (perimeter defense).

Parameter sharing, as in the thesis: every defender of every env is one row of the batch,
acting on its own observation (the spec's fields concatenated: self, mates, mate_mask,
foes, foe_mask) with one shared Gaussian MLP actor and an MLP critic, learning from its
own per-agent reward (``infos["rewards"]``, scaled by 0.01) plus a potential-based shaping
term γΦ(s') − Φ(s), Φ = −Σ distances to the live attackers (without it this small budget
learns nothing: measured, docs/python.md). Truncated episodes bootstrap V(final_obs) (the
vector env's same-step autoreset hands it back in ``infos["final_obs"]``). The return
reported is the env's own team return (no shaping).

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/ppo_perimeter.py \
        --num-envs 16 --updates 30 --seed 1

prints one JSON line per update and a summary with the mean team return of the first and
last finished episodes. python/tests/test_ppo_example.py runs a seeded small budget and
asserts that the return improves (docs/python.md).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

# One BLAS / OpenMP thread unless the user says otherwise, set before NumPy and torch load
# OpenBLAS: torch.set_num_threads does not reach OpenBLAS's own pool, and on a busy 2-core
# machine its threads' hand-offs made this example 14x slower (23 s vs 1.7 s for 5
# updates, measured 2026-12-16).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import torch
import torch.nn as nn

import counterswarm as cs


def flatten_obs(obs: dict, names) -> np.ndarray:
    """(E, A, *shape) fields -> (E * A, features) float32 rows."""
    E, A = obs[names[0]].shape[:2]
    return np.concatenate([obs[n].reshape(E * A, int(np.prod(obs[n].shape[2:]))) for n in names],
                          axis=1)


def potential(obs: dict, k: float) -> np.ndarray:
    """Φ(s) = −k · Σ over the live, sensed attackers of their distance (obs units,
    m / scale_m) to the observing defender, per row. Potential-based shaping F = γΦ(s') −
    Φ(s) leaves the optimal policy unchanged (Ng, Harada & Russell 1999) and gives a dense
    signal: closing in on attackers pays, and an interdiction (its term leaves the sum)
    pays at once."""
    foes, mask = obs["foes"], obs["foe_mask"]  # (E, A, slots, 3), (E, A, slots)
    E, A = mask.shape[:2]
    d = np.linalg.norm(foes[..., :2], axis=-1) * (mask > 0)
    return (-k * d.sum(axis=-1)).astype(np.float32).reshape(E * A)


def layer(i: int, o: int, std: float = np.sqrt(2)) -> nn.Linear:
    lin = nn.Linear(i, o)
    nn.init.orthogonal_(lin.weight, std)
    nn.init.constant_(lin.bias, 0.0)
    return lin


class Agent(nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, hidden: int = 64):
        super().__init__()
        self.critic = nn.Sequential(layer(obs_dim, hidden), nn.Tanh(), layer(hidden, hidden),
                                    nn.Tanh(), layer(hidden, 1, 1.0))
        self.actor = nn.Sequential(layer(obs_dim, hidden), nn.Tanh(), layer(hidden, hidden),
                                   nn.Tanh(), layer(hidden, act_dim, 0.01))
        self.log_std = nn.Parameter(torch.full((act_dim,), -0.5))

    def value(self, x):
        return self.critic(x).squeeze(-1)

    def dist(self, x):
        return torch.distributions.Normal(self.actor(x), self.log_std.exp())


def train(num_envs=16, updates=30, rollout_steps=64, seed=1, config=None, lr=3e-4, epochs=10,
          minibatches=8, gamma=0.99, gae_lambda=0.95, clip=0.2, ent_coef=0.0, vf_coef=0.5,
          threads=1, reward_scale=0.01, shaping=1.0, log=print):
    torch.manual_seed(seed)
    np.random.seed(seed)
    torch.set_num_threads(threads)
    config = config if config is not None else {"num_defenders": 3, "num_attackers": 3}
    env = cs.make_vec("perimeter", num_envs, config, seed=seed)
    names = list(env.single_observation_space.keys())
    A = env.agents_per_env
    rows = num_envs * A
    act_dim = env.single_action_space.shape[-1]
    obs, _ = env.reset(seed=seed)
    x = flatten_obs(obs, names)
    agent = Agent(x.shape[1], act_dim)
    opt = torch.optim.Adam(agent.parameters(), lr=lr, eps=1e-5)

    T = rollout_steps
    b_obs = torch.zeros(T, rows, x.shape[1])
    b_act = torch.zeros(T, rows, act_dim)
    b_logp = torch.zeros(T, rows)
    b_rew = torch.zeros(T, rows)
    b_done = torch.zeros(T, rows)
    b_val = torch.zeros(T, rows)
    b_boot = torch.zeros(T, rows)  # gamma * V(final_obs) added at truncations
    returns_log = []
    t0 = time.time()
    next_obs = torch.from_numpy(x)
    phi = potential(obs, shaping)
    for update in range(updates):
        for t in range(T):
            with torch.no_grad():
                d = agent.dist(next_obs)
                a = d.sample()
                b_logp[t] = d.log_prob(a).sum(-1)
                b_val[t] = agent.value(next_obs)
            b_obs[t] = next_obs
            b_act[t] = a
            obs, rew, term, trunc, infos = env.step(a.numpy().reshape(num_envs, A, act_dim))
            b_rew[t] = torch.from_numpy(np.asarray(infos["rewards"], np.float32).reshape(rows)) * reward_scale
            done = np.repeat(term | trunc, A).astype(np.float32)
            # Shaping γΦ(s') − Φ(s), with s' the episode's own last observation at its end
            # (infos["final_obs"]): Φ(terminal) = 0 would pay −Φ > 0 for ending an episode
            # far from the attackers, i.e. for losing early.
            phi_next = potential(obs, shaping)
            phi_end = phi_next
            if done.any():
                phi_end = np.where(done > 0, potential(infos["final_obs"], shaping), phi_next)
            b_rew[t] += torch.from_numpy(gamma * phi_end - phi)
            phi = phi_next
            b_done[t] = torch.from_numpy(done)
            b_boot[t] = 0
            if trunc.any():
                fin = torch.from_numpy(flatten_obs(infos["final_obs"], names))
                with torch.no_grad():
                    v_fin = agent.value(fin)
                mask = torch.from_numpy(np.repeat(trunc, A))
                b_boot[t][mask] = gamma * v_fin[mask]
            if "episode" in infos:
                returns_log.extend(infos["episode"]["r"][infos["_episode"]].tolist())
            next_obs = torch.from_numpy(flatten_obs(obs, names))
        with torch.no_grad():
            next_val = agent.value(next_obs)
            adv = torch.zeros(T, rows)
            last = torch.zeros(rows)
            for t in reversed(range(T)):
                nv = next_val if t == T - 1 else b_val[t + 1]
                nonterm = 1.0 - b_done[t]
                delta = b_rew[t] + b_boot[t] + gamma * nv * nonterm - b_val[t]
                last = delta + gamma * gae_lambda * nonterm * last
                adv[t] = last
            ret = adv + b_val
        fo, fa, fl = b_obs.reshape(-1, x.shape[1]), b_act.reshape(-1, act_dim), b_logp.reshape(-1)
        fadv, fret = adv.reshape(-1), ret.reshape(-1)
        n = fo.shape[0]
        mb = n // minibatches
        for _ in range(epochs):
            perm = torch.randperm(n)
            for i in range(0, n, mb):
                idx = perm[i:i + mb]
                d = agent.dist(fo[idx])
                logp = d.log_prob(fa[idx]).sum(-1)
                ratio = (logp - fl[idx]).exp()
                a_mb = fadv[idx]
                a_mb = (a_mb - a_mb.mean()) / (a_mb.std() + 1e-8)
                pg = torch.max(-a_mb * ratio, -a_mb * ratio.clamp(1 - clip, 1 + clip)).mean()
                vl = 0.5 * ((agent.value(fo[idx]) - fret[idx]) ** 2).mean()
                loss = pg + vf_coef * vl - ent_coef * d.entropy().sum(-1).mean()
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), 0.5)
                opt.step()
        recent = returns_log[-50:]
        log(json.dumps({"update": update + 1, "env_steps": (update + 1) * T * num_envs,
                        "episodes": len(returns_log),
                        "mean_return_last50": float(np.mean(recent)) if recent else None,
                        "seconds": round(time.time() - t0, 2)}))
    env.close()
    k = max(1, min(50, len(returns_log) // 4))
    return {"episodes": len(returns_log),
            "first_return": float(np.mean(returns_log[:k])) if returns_log else None,
            "last_return": float(np.mean(returns_log[-k:])) if returns_log else None,
            "window": k, "seconds": round(time.time() - t0, 2)}, agent


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--num-envs", type=int, default=16)
    p.add_argument("--updates", type=int, default=30)
    p.add_argument("--rollout-steps", type=int, default=64)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--defenders", type=int, default=3)
    p.add_argument("--attackers", type=int, default=3)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--shaping", type=float, default=1.0)
    a = p.parse_args(argv)
    summary, _ = train(a.num_envs, a.updates, a.rollout_steps, a.seed, lr=a.lr, threads=a.threads, shaping=a.shaping,
                       config={"num_defenders": a.defenders, "num_attackers": a.attackers})
    print(json.dumps({"summary": summary}))


if __name__ == "__main__":
    sys.exit(main())
