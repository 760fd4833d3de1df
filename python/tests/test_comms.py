"""Radio models and the formation trial over NumPy arrays."""
import numpy as np
import pytest

import counterswarm as cs


def test_disk_radio_links_are_the_pairs_within_range():
    rng = np.random.default_rng(0)
    p = rng.uniform(0, 30, (40, 2))
    cfg = {"model": "disk", "range_m": 10.0}
    m = cs.comms.link_matrix(cfg, p)
    d = np.linalg.norm(p[:, None] - p[None], axis=-1)
    expect = (d <= 10.0) & ~np.eye(40, dtype=bool)
    np.testing.assert_array_equal(m, expect)
    np.testing.assert_array_equal(cs.comms.delivery_probability(cfg, [0.0, 9.9, 10.1]), [1, 1, 0])


def test_random_radio_same_key_same_links_and_pdr_shape():
    rng = np.random.default_rng(1)
    p = rng.uniform(0, 50, (60, 2))
    cfg = {"model": "pister_hack"}
    a = cs.comms.links(cfg, p, round_key=7)
    b = cs.comms.links(cfg, p, round_key=7)
    c = cs.comms.links(cfg, p, round_key=8)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[1], c[1])
    pdr = cs.comms.delivery_probability(cfg, np.linspace(0, 100, 11))
    assert pdr.shape == (11,) and pdr[0] >= pdr[-1] and ((0 <= pdr) & (pdr <= 1)).all()


def test_formation_trial_converges_with_full_radio():
    r = cs.comms.formation_trial({"agents": 25, "radio": {"model": "full"}}, seed=3)
    assert r["converged"] and r["positions"].shape == (25, 2)
    r2 = cs.comms.formation_trial({"agents": 25, "radio": {"model": "full"}}, seed=3)
    assert r2["rounds"] == r["rounds"] and r2["ols_residual"] == r["ols_residual"]
    # Every agent ends near one line: small OLS residual per agent.
    assert r["ols_residual"] / 25 < 1.0


def test_comms_bad_input():
    with pytest.raises(KeyError, match="unknown key"):
        cs.comms.links({"model": "disk", "rang_m": 3}, np.zeros((2, 2)))
    with pytest.raises(ValueError):
        cs.comms.links({"model": "smoke_signals"}, np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        cs.comms.links({"model": "full"}, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="finite"):
        cs.comms.links({"model": "full"}, np.array([[0.0, np.nan], [1.0, 1.0]]))
