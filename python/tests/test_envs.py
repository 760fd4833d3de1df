"""Gymnasium-style Env and VectorEnv contracts, for every registered env."""
import numpy as np
import pytest

import counterswarm as cs

ENVS = cs.env_names()
SMALL = {"perimeter": {"num_defenders": 3, "num_attackers": 3}}


def test_registry_lists_every_env():
    assert {"perimeter", "flight", "dogfight"} <= set(ENVS)
    for name in ENVS:
        spec = cs.env_spec(name)
        assert spec["name"] == name and spec["obs"] and spec["action"]["dim"] > 0
        assert "observation per agent" in spec["card"]


def rollout(env, seed, steps, act_seed):
    """Observations, rewards and flags of `steps` random steps (resetting at episode ends)."""
    env.action_space.seed(act_seed)
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        out.append((obs, r, term, trunc))
        if term or trunc:
            obs, _ = env.reset()
            out.append(obs)
    return out


def flat(x):
    if isinstance(x, dict):
        return np.concatenate([np.ravel(v) for v in x.values()])
    if isinstance(x, tuple):
        return np.concatenate([flat(x[0]), np.array([x[1], x[2], x[3]], np.float64)])
    return np.asarray(x)


@pytest.mark.parametrize("name", ENVS)
def test_reset_step_types_shapes_and_spaces_contain_every_observation(name):
    env = cs.make(name, SMALL.get(name), seed=1)
    assert env.render_mode is None and isinstance(env.metadata, dict)
    obs, info = env.reset(seed=7)
    assert isinstance(info, dict)
    assert env.observation_space.contains(obs), name
    env.action_space.seed(0)
    for t in range(150):
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs, reward, terminated, truncated, info = env.step(a)
        assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
        for k, space in env.observation_space.items():
            assert obs[k].dtype == np.float32 and obs[k].shape == space.shape, (name, k)
        assert env.observation_space.contains(obs), (name, t, {k: (v.min(), v.max()) for k, v in obs.items()})
        if terminated or truncated:
            assert "episode" in info
            obs, _ = env.reset()
            assert env.observation_space.contains(obs)
    env.close()


@pytest.mark.parametrize("name", ENVS)
def test_same_seed_same_rollout_and_reset_seed_twice_identical(name):
    env = cs.make(name, SMALL.get(name))
    a = rollout(env, 11, 80, 5)
    b = rollout(env, 11, 80, 5)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(flat(x), flat(y))
    o1, _ = env.reset(seed=3)
    h1 = env.state_hash()
    o2, _ = env.reset(seed=3)
    assert env.state_hash() == h1
    for k in o1:
        np.testing.assert_array_equal(o1[k], o2[k])
    o3, _ = env.reset(seed=4)
    assert env.state_hash() != h1, "another seed must give another start"


def test_terminated_and_truncated_semantics():
    # Perimeter, defenders standing still: the attackers reach the region -> terminated
    # (a loss), never truncated, reward -100 each on the last tick.
    env = cs.make("perimeter", SMALL["perimeter"], seed=0)
    env.reset(seed=1)
    zero = np.zeros(env.action_space.shape, np.float32)
    for t in range(1000):
        obs, r, term, trunc, info = env.step(zero)
        if term or trunc:
            break
    assert term and not trunc and info["episode"]["loss"]
    assert r < -100 * 3 + 1
    with pytest.raises(RuntimeError, match="reset"):
        env.step(zero)
    # The time limit: a perimeter whose attackers never arrive is truncated at max_ticks.
    env = cs.make("perimeter", {**SMALL["perimeter"], "max_ticks": 20}, seed=0)
    env.reset(seed=1)
    for t in range(20):
        obs, r, term, trunc, info = env.step(zero)
    assert trunc and not term and info["episode"]["length"] == 20


def test_bad_input_raises_python_exceptions():
    with pytest.raises(KeyError, match="unknown env 'nope'"):
        cs.make("nope")
    with pytest.raises(KeyError, match="unknown key"):
        cs.make("perimeter", {"num_defender": 3})
    with pytest.raises(KeyError, match="unknown key"):
        cs.make("perimeter", {"observation.max_fo": 3})
    with pytest.raises(ValueError):
        cs.make("perimeter", {"num_defenders": -3})
    with pytest.raises(ValueError, match="options"):
        cs.make("flight").reset(options=[1])
    env = cs.make("flight", seed=0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3,\), expected \(4,\)"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match="dtype int64"):
        env.step(np.zeros(4, np.int64))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0, np.nan, 0, 0], np.float32))
    env.step(np.zeros(4, np.float64))  # float64 is converted
    env.close()
    assert env.closed
    with pytest.raises(RuntimeError, match="closed"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(RuntimeError, match="closed"):
        env.reset()
    v = cs.make_vec("perimeter", 2, SMALL["perimeter"])
    v.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected \(2, 3, 2\)"):
        v.step(np.zeros((2, 2), np.float32))
    bad = np.zeros((2, 3, 2), np.float32)
    bad[1, 2, 0] = np.inf
    with pytest.raises(ValueError, match="finite"):
        v.step(bad)
    v.close()
    with pytest.raises(RuntimeError, match="closed"):
        v.step(np.zeros((2, 3, 2), np.float32))


@pytest.mark.parametrize("name", ["perimeter", "flight"])
def test_vector_env_equals_single_envs(name):
    """Env e of make_vec(seed=s) is make(...).reset(seed=s, options={'stream': e}), through
    auto-resets (same-step mode: the final obs is in infos['final_obs'])."""
    E = 3
    cfg = SMALL.get(name)
    venv = cs.make_vec(name, E, cfg, seed=5, copy=True)
    singles = [cs.make(name, cfg) for _ in range(E)]
    vobs, _ = venv.reset(seed=5)
    sobs = [s.reset(seed=5, options={"stream": e})[0] for e, s in enumerate(singles)]
    rng = np.random.default_rng(0)
    ends = 0
    for t in range(400):
        acts = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        vobs, vr, vterm, vtrunc, infos = venv.step(acts)
        assert vr.shape == (E,) and vterm.dtype == bool and vtrunc.shape == (E,)
        for e, s in enumerate(singles):
            o, r, term, trunc, info = s.step(acts[e])
            assert (term, trunc) == (bool(vterm[e]), bool(vtrunc[e]))
            assert np.float32(r) == pytest.approx(vr[e], rel=1e-6, abs=1e-6)
            if term or trunc:
                ends += 1
                assert infos["_final_obs"][e]
                for k in o:
                    np.testing.assert_array_equal(infos["final_obs"][k][e], o[k])
                assert infos["episode"]["l"][e] == info["episode"]["length"]
                o, _ = s.reset()
            for k in o:
                np.testing.assert_array_equal(vobs[k][e], o[k], err_msg=f"{name} t={t} env {e} {k}")
    assert ends > 0, "the rollout must cross an auto-reset"
    assert venv.observation_space.contains(vobs)


def test_vector_env_views_alias_the_cpp_buffers():
    venv = cs.make_vec("perimeter", 4, SMALL["perimeter"], seed=1)  # copy=False
    obs0, _ = venv.reset()
    rows = obs0["self"]
    assert not rows.flags.owndata and not rows.flags.writeable or rows.base is not None
    before = rows.copy()
    acts = np.ones(venv.action_space.shape, np.float32)
    obs1, rew1, term1, trunc1, _ = venv.step(acts)
    # Same memory every step: the array returned by reset now holds the new observation.
    assert np.shares_memory(obs0["self"], obs1["self"])
    assert obs0["self"] is obs1["self"] or obs0["self"].__array_interface__["data"][0] == \
        obs1["self"].__array_interface__["data"][0]
    assert not np.array_equal(before, obs0["self"]), "the view must see the C++ write"
    obs2, rew2, *_ = venv.step(acts)
    assert np.shares_memory(rew1, rew2)
    # The view is the C++ buffer: it equals an explicit copy of the core's buffer.
    np.testing.assert_array_equal(venv._core.obs(0).reshape(obs2["self"].shape), obs2["self"])
    # copy=True returns fresh arrays.
    cvenv = cs.make_vec("perimeter", 4, SMALL["perimeter"], seed=1, copy=True)
    c0, _ = cvenv.reset()
    c1, *_ = cvenv.step(acts)
    assert not np.shares_memory(c0["self"], c1["self"])
    np.testing.assert_array_equal(c0["self"], before)
    # The views keep the C++ object alive after the env is dropped.
    keep = obs2["self"]
    del venv, obs0, obs1, obs2
    import gc
    gc.collect()
    assert np.isfinite(keep).all()


def test_vector_env_seeding_and_threads():
    a = cs.make_vec("perimeter", 8, SMALL["perimeter"], seed=2, num_threads=1, copy=True)
    b = cs.make_vec("perimeter", 8, SMALL["perimeter"], seed=2, num_threads=2, copy=True)
    a.reset(seed=9)
    b.reset(seed=9)
    rng = np.random.default_rng(1)
    for _ in range(50):
        acts = rng.uniform(-1, 1, a.action_space.shape).astype(np.float32)
        oa = a.step(acts)[0]
        ob = b.step(acts)[0]
    assert a.state_hash() == b.state_hash()
    np.testing.assert_array_equal(oa["foes"], ob["foes"])
    h = a.state_hash()
    a.reset(seed=9)
    b.reset(seed=10)
    assert a.state_hash() != b.state_hash()
    with pytest.raises(ValueError, match="list"):
        a.reset(seed=[1, 2])
