"""Policies trained by the C++ trainer, loaded and run from Python."""
import numpy as np
import pytest

import counterswarm as cs

pytest.importorskip("counterswarm._policy", reason="built without libtorch (COUNTERSWARM_WITH_TORCH=OFF)")


def python_rollout(policy, episodes, seed):
    """The C++ eval's protocol from Python: env k of a vector env seeded `seed` plays its
    first episode with deterministic actions; returns each env's team return and length."""
    venv = cs.make_vec(policy.env_name, episodes, policy.env_config, seed=seed, copy=True)
    obs, _ = venv.reset()
    A = venv.agents_per_env
    ret = np.zeros(episodes)
    length = np.zeros(episodes, int)
    done = np.zeros(episodes, bool)
    while not done.all():
        lead = (episodes, A)
        rows = {k: v.reshape(lead + venv.single_observation_space[k].shape[1 if A > 1 else 0:])
                for k, v in obs.items()}
        act = policy.act(rows)
        assert act.shape == lead + (policy.action_dim,)
        obs, rew, term, trunc, infos = venv.step(act.reshape(venv.action_space.shape))
        live = ~done
        ret[live] += infos["rewards"].sum(axis=1)[live]
        length[live] += 1
        done |= term | trunc
    return ret, length


@pytest.mark.parametrize("run", ["flight_run", "perimeter_run"])
def test_loaded_policy_matches_cpp_eval(run, request):
    path = request.getfixturevalue(run)
    policy = cs.Policy.load(path)
    assert policy.env_name in cs.env_names()
    cpp = policy.evaluate(8, seed=5)
    ret, length = python_rollout(policy, 8, 5)
    assert [e["length"] for e in cpp] == length.tolist()
    np.testing.assert_allclose(ret, [e["team_reward"] for e in cpp], rtol=1e-5, atol=1e-4)
    if policy.env_name == "perimeter":
        assert len(set(np.round(ret, 3))) > 1, "returns must depend on the actions"


def test_policy_act_shapes_and_sampling(flight_run):
    policy = cs.Policy.load(flight_run / "checkpoints" / "latest.ckpt")
    env = cs.make("flight", policy.env_config, seed=0)
    obs, _ = env.reset(seed=1)
    a = policy.act(obs)
    assert a.shape == (4,) and a.dtype == np.float32
    b = policy.act({k: v[None] for k, v in obs.items()})
    np.testing.assert_array_equal(b[0], a)
    s1 = policy.act(obs, deterministic=False, seed=3)
    s2 = policy.act(obs, deterministic=False, seed=3)
    np.testing.assert_array_equal(s1, s2)
    assert not np.array_equal(s1, a)
    env.step(a)


def test_policy_bad_input(tmp_path, flight_run):
    with pytest.raises(ValueError, match="nope.ckpt"):
        cs.Policy.load(tmp_path / "nope.ckpt")
    bad = tmp_path / "bad.ckpt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="bad.ckpt"):
        cs.Policy.load(bad)
    policy = cs.Policy.load(flight_run)
    with pytest.raises(KeyError, match="goal_error"):
        policy.act({"velocity": np.zeros(3, np.float32)})


def test_sac_dogfight_policy(dogfight_run):
    policy = cs.Policy.load(dogfight_run)  # the newest generation's policy.ckpt
    assert policy.kind == "sac" and policy.env_name == "dogfight" and policy.action_dim == 4
    env = cs.make(policy.env_name, policy.env_config, seed=0)
    obs, _ = env.reset(seed=2)  # fields (2 agents, 8)
    a = policy.act(obs)
    assert a.shape == (2, 4) and a.dtype == np.float32 and (np.abs(a) <= 1).all()
    for i in range(2):  # one agent's rows alone give the same actions
        np.testing.assert_array_equal(policy.act({k: v[i] for k, v in obs.items()}), a[i])
    s1 = policy.act(obs, deterministic=False, seed=4)
    np.testing.assert_array_equal(s1, policy.act(obs, deterministic=False, seed=4))
    assert not np.array_equal(s1, a)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(policy.act(obs))
        if term or trunc:
            break
    with pytest.raises(RuntimeError, match="dogfight eval"):
        policy.evaluate(2)
    # The same actor played in C++ (observations flattened by the league's ArenaObservation)
    # and from Python (Policy.act on the env's dict): same returns, ticks and final state.
    (r0, r1), ticks, h = policy._p.rollout("dogfight", policy.env_config, 6, 120)
    env = cs.make("dogfight", policy.env_config)
    obs, _ = env.reset(seed=6)
    ret = np.zeros(2)
    for t in range(ticks):
        obs, r, term, trunc, info = env.step(policy.act(obs))
        ret += info["rewards"]
    assert env.state_hash() == h
    np.testing.assert_allclose(ret, [r0, r1], rtol=1e-6, atol=1e-6)
    with pytest.raises(ValueError, match="shape"):
        policy.act({"self": np.zeros(7, np.float32), "opponent": np.zeros(8, np.float32)})
