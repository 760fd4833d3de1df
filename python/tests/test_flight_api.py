"""The flight API (AirSim's verbs on counterswarm's world)."""
import numpy as np
import pytest

import counterswarm as cs


def test_takeoff_then_hover_holds_altitude():
    w = cs.World(map="empty", seed=1)
    assert w.num_drones == 1 and w.drone_names == ["drone0"]
    s = w.get_state()
    assert s["landed"] and set(s) >= {"position", "velocity", "orientation", "angular_velocity",
                                       "rotor_rpm", "collision"}
    assert w.takeoff(timeout=10.0), "takeoff must finish within 10 s"
    w.move_to_z(3.0, timeout=10.0)
    w.hover()
    w.step_for(1.0)
    z0 = w.get_state()["position"][2]
    assert z0 == pytest.approx(3.0, abs=0.2)
    zs = []
    for _ in range(50):
        w.step_for(0.1)
        zs.append(w.get_state()["position"][2])
    assert max(abs(z - z0) for z in zs) < 0.05, "hover must hold altitude within 5 cm for 5 s"
    st = w.get_state()
    assert np.linalg.norm(st["velocity"]) < 0.05 and not st["crashed"]
    assert (st["rotor_rpm"] > 0).all()


def test_verbs_move_the_drone():
    w = cs.World(map="empty", seed=1)
    d = w.drone("drone0")
    d.takeoff(timeout=10.0)
    p0 = d.get_state()["position"]
    d.move_by_velocity(1.0, 0.0, 0.0, duration=2.0)
    p1 = d.get_state()["position"]
    assert p1[0] - p0[0] > 1.0 and abs(p1[2] - p0[2]) < 0.5
    d.move_by_velocity_z(0.0, 1.0, 4.0, duration=4.0)
    p2 = d.get_state()["position"]
    assert p2[1] - p1[1] > 2.0 and p2[2] == pytest.approx(4.0, abs=0.3)
    assert d.move_to_position(2.0, 2.0, 3.0, velocity=2.0, timeout=15.0)
    np.testing.assert_allclose(d.get_state()["position"], [2, 2, 3], atol=0.3)
    assert d.rotate_to_yaw(1.0, timeout=10.0)
    assert d.get_state()["euler_rpy"][2] == pytest.approx(1.0, abs=0.05)
    d.move_by_angle_rates_throttle(0.0, 0.0, 0.5, 0.6, duration=0.2)
    d.move_by_roll_pitch_yaw_throttle(0.0, 0.0, 1.0, 0.6, duration=0.2)
    d.move_by_motor_pwms(0.6, 0.6, 0.6, 0.6, duration=0.1)
    d.hover()
    w.step_for(2.0)
    assert d.land(timeout=30.0)
    assert d.get_state()["landed"]


def test_snapshot_restore_reset_and_camera():
    w = cs.World(seed=2)  # blocks map
    w.takeoff(timeout=5.0)
    snap = w.snapshot()
    h = w.state_hash()
    w.move_by_velocity(2.0, 1.0, 0.5, duration=1.0)
    after = w.state_hash()
    assert after != h
    w.restore(snap)
    assert w.state_hash() == h
    w.move_by_velocity(2.0, 1.0, 0.5, duration=1.0)
    assert w.state_hash() == after, "restore + the same commands must replay exactly"
    w.reset()
    assert w.tick == 0 and w.get_state()["landed"]
    with pytest.raises(ValueError, match="this world"):
        cs.World(map="empty").restore(snap)
    depth, seg = w.get_camera_images(camera={"width": 32, "height": 24})
    assert depth.shape == (24, 32) and depth.dtype == np.float32
    assert seg.shape == (24, 32) and seg.dtype == np.uint16
    assert (seg == 1).any(), "the camera must see the ground"
    w.spawn_in_regions([{"min": [-5, -5, 2], "max": [5, 5, 4], "yaw": [0.0, 1.0]}])
    p = w.get_state()["position"]
    assert -5 <= p[0] <= 5 and 2 <= p[2] <= 4


def test_flight_api_bad_input():
    with pytest.raises(KeyError, match="unknown key"):
        cs.World({"sed": 3})
    with pytest.raises(ValueError):
        cs.World(map="moon")
    w = cs.World(map="empty")
    with pytest.raises(KeyError, match="unknown drone 'x'"):
        w.get_state("x")
    with pytest.raises(IndexError):
        w.get_state(3)
    with pytest.raises(ValueError):
        w.move_by_velocity(float("nan"), 0, 0)
    with pytest.raises(ValueError):
        w.move_by_motor_pwms(2.0, 0, 0, 0)
    with pytest.raises(ValueError, match="duration"):
        w.move_by_velocity(0, 0, 0, duration=-1.0)


def test_settings_with_two_named_drones():
    settings = {"map": {"name": "empty"},
                "vehicles": [{"name": "a", "start_m": [0.0, 0.0, 0.0]},
                             {"name": "b", "start_m": [4.0, 0.0, 0.0], "start_yaw_deg": 90.0}]}
    w = cs.World(settings, seed=3)
    assert w.drone_names == ["a", "b"]
    w.takeoff(drone="a")
    w.takeoff(drone="b")
    w.step_for(5.0)
    a, b = w.drone("a").get_state(), w.drone("b").get_state()
    assert a["position"][2] > 1.0 and b["position"][2] > 1.0
    assert b["position"][0] == pytest.approx(4.0, abs=0.2)
    assert b["euler_rpy"][2] == pytest.approx(np.pi / 2, abs=0.05)
    text = 'seed = 3\n[map]\nname = "empty"\n'
    assert cs.World(text).num_drones == 1
