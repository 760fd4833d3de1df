"""PettingZoo ParallelEnv contract (as PettingZoo's docs state it) for the multi-agent envs."""
import numpy as np
import pytest

import counterswarm as cs

MULTI = [n for n in cs.env_names() if cs.env_spec(n)["agents_per_env"] > 1]
SMALL = {"perimeter": {"num_defenders": 3, "num_attackers": 3}}


def test_multi_agent_envs_are_found():
    assert {"perimeter", "dogfight"} <= set(MULTI)


@pytest.mark.parametrize("name", MULTI)
def test_parallel_api(name):
    env = cs.parallel_env(name, SMALL.get(name), seed=0)
    assert env.agents == []
    spec = cs.env_spec(name, SMALL.get(name))
    assert len(env.possible_agents) == spec["agents_per_env"]
    assert len(set(env.possible_agents)) == len(env.possible_agents)
    obs, infos = env.reset(seed=4)
    assert env.agents == env.possible_agents and env.num_agents == env.max_num_agents
    assert set(obs) == set(env.agents) == set(infos)
    for a in env.agents:
        assert env.observation_space(a).contains(obs[a])
        env.action_space(a).seed(hash(a) % 1000)
    steps = 0
    while env.agents:
        acting = list(env.agents)
        actions = {a: env.action_space(a).sample() for a in acting}
        obs, rew, term, trunc, infos = env.step(actions)
        steps += 1
        for d in (obs, rew, term, trunc, infos):
            assert set(d) == set(acting)
        for a in acting:
            assert isinstance(rew[a], float)
            assert env.observation_space(a).contains(obs[a])
            if term[a] or trunc[a]:
                assert a not in env.agents, "a finished agent must leave `agents`"
            else:
                assert a in env.agents
        if steps > 3000:
            pytest.fail("episode did not end")
    # No agent acts after its death.
    dead = env.possible_agents[0]
    with pytest.raises(RuntimeError, match="reset"):
        env.step({dead: env.action_space(dead).sample()})
    env.reset(seed=4)
    with pytest.raises(ValueError, match="no action for live agents"):
        env.step({dead: env.action_space(dead).sample()})
    with pytest.raises(ValueError, match="unknown"):
        env.step({"ghost_7": np.zeros(spec["action"]["dim"], np.float32)})
    with pytest.raises(KeyError):
        env.observation_space("ghost_7")


def test_parallel_equals_gymnasium_env():
    """The ParallelEnv's per-agent rows are the Env's (A, ...) observation rows."""
    cfg = SMALL["perimeter"]
    p = cs.parallel_env("perimeter", cfg)
    g = cs.make("perimeter", cfg)
    pobs, _ = p.reset(seed=8)
    gobs, _ = g.reset(seed=8)
    rng = np.random.default_rng(3)
    for _ in range(30):
        joint = rng.uniform(-1, 1, g.action_space.shape).astype(np.float32)
        pobs, prew, *_ = p.step({a: joint[i] for i, a in enumerate(p.possible_agents)})
        gobs, grew, _, _, ginfo = g.step(joint)
        for i, a in enumerate(p.possible_agents):
            for k in gobs:
                np.testing.assert_array_equal(pobs[a][k], gobs[k][i])
            assert prew[a] == pytest.approx(float(ginfo["rewards"][i]))
