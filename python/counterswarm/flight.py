"""The flight API: the world of drones with AirSim's verbs (docs/python.md, docs/world.md).

Differences from AirSim's Python client, on purpose:

* frames are ENU (x east, y north, z UP), yaw CCW from +x in radians (docs/frames.md);
  AirSim's are NED with yaw in degrees;
* the simulation is stepped explicitly: a verb sets the drone's command and returns at
  once (duration / timeout None), or — with ``duration`` (velocity, attitude, rate, motor
  verbs) or ``timeout`` (goal verbs: move_to_position, move_to_z, rotate_to_yaw, takeoff,
  land) — steps the whole world until the duration passed, or the command finished or
  the timeout passed, like AirSim's ``...Async(...).join()``;
* drones are named by index or by their settings name (``drone=0`` or ``drone="drone0"``).
"""
from __future__ import annotations

import math
from typing import Any, List, Optional, Sequence

import numpy as np

from . import _core

__all__ = ["World", "Drone", "WorldSnapshot"]


class World:
    """A world of drones: ``World(settings=None, map=None, seed=None, num_threads=0)``.

    ``settings``: a settings file path, TOML text or a dict (docs/world.md; None = the
    blocks map with one generic quad ``drone0`` at the origin, resting on the ground);
    ``map``: a map name (``"blocks"``, ``"empty"``) overriding ``settings.map.name``;
    ``seed``: the world seed (random spawns) overriding ``settings.seed``.
    Unknown keys raise KeyError, bad values ValueError, naming the key.
    """

    def __init__(self, settings: Any = None, map: Optional[str] = None, seed: Optional[int] = None,
                 num_threads: int = 0):
        self._w = _core.World(settings, map, seed, num_threads)

    # --- World ---------------------------------------------------------------------------
    @property
    def num_drones(self) -> int:
        return self._w.num_drones

    @property
    def drone_names(self) -> List[str]:
        return self._w.drone_names()

    @property
    def tick(self) -> int:
        """Control ticks simulated so far."""
        return self._w.tick

    @property
    def time_s(self) -> float:
        return self._w.time_s

    @property
    def tick_s(self) -> float:
        """Seconds per control tick."""
        return self._w.tick_s

    def step(self, ticks: int = 1) -> None:
        """Advances every drone by ``ticks`` control ticks (GIL released)."""
        self._w.step(int(ticks))

    def step_for(self, seconds: float) -> None:
        """Advances the world by ``seconds`` (rounded to whole ticks)."""
        self._w.step(self._w.ticks_of(float(seconds)))

    def reset(self) -> None:
        """Returns the world to its state at construction (AirSim's ``reset``)."""
        self._w.reset()

    def snapshot(self) -> "WorldSnapshot":
        """Captures every mutable part of the world (an opaque :class:`WorldSnapshot`)."""
        return WorldSnapshot(self, self._w.snapshot())

    def restore(self, snapshot: "WorldSnapshot") -> None:
        """Returns the world exactly to ``snapshot`` (same state hash). Only snapshots of
        this world are accepted (another world's drones, airframes and map may differ):
        ValueError otherwise."""
        if not isinstance(snapshot, WorldSnapshot) or snapshot._world is not self:
            raise ValueError("restore() takes a snapshot taken by this world's snapshot()")
        self._w.restore(snapshot._snap)

    def state_hash(self) -> int:
        return self._w.state_hash()

    def events(self) -> List[dict]:
        """Events of the last step (crash, out_of_bounds, landed, contact)."""
        return self._w.events()

    def spawn_in_regions(self, regions: Sequence[dict], min_separation_m: float = 1.0,
                         drones: Sequence[int] = ()) -> None:
        """Places drones (all when empty) at random poses: drone k of the list in
        ``regions[k % len(regions)]``; a region is ``{"min": [x, y, z], "max": [x, y, z],
        "yaw": [lo, hi]}`` (z at or below the ground: resting on it)."""
        self._w.spawn_in_regions(list(regions), float(min_separation_m), list(drones))

    def drone(self, drone: Any = 0) -> "Drone":
        """A handle whose verbs act on one drone."""
        return Drone(self, self._w.drone_index(drone))

    # --- Sensing ---------------------------------------------------------------------------
    def get_state(self, drone: Any = 0) -> dict:
        """Ground truth (AirSim's ``getMultirotorState``): position, velocity (m, m/s, ENU),
        orientation (quaternion w, x, y, z), euler_rpy, angular_velocity (body FLU, rad/s),
        motors, rotor_rpm, landed, crashed, collision (AirSim's CollisionInfo)."""
        return self._w.get_state(drone)

    def get_camera_images(self, drone: Any = 0, camera: Optional[dict] = None):
        """Renders the drone's camera: ``(depth, segmentation)``, depth float32 (H, W) planar
        metres (+inf = no hit), segmentation uint16 (H, W): 0 sky, 1 ground, 2 + i box i,
        32768 + j drone j (uint16, not AirSim's uint8, so boxes and drones never share an
        id). ``camera``: a ``[vehicles.camera]`` table (width, height, fov_deg, ...) replacing
        the drone's settings."""
        return self._w.camera(drone, camera)

    def command_done(self, drone: Any = 0) -> bool:
        return self._w.command_done(drone)

    # --- Verbs -----------------------------------------------------------------------------
    def _run(self, duration: Optional[float]) -> None:
        if duration is not None and duration > 0:
            self._w.step(self._w.ticks_of(float(duration)))
        elif duration is not None and not (duration == 0):
            raise ValueError(f"duration must be >= 0 seconds, got {duration}")

    def _wait(self, drone: Any, timeout: Optional[float]) -> bool:
        if timeout is None:
            return self._w.command_done(drone)
        ticks = self._w.ticks_of(float(timeout))
        chunk = max(1, self._w.ticks_of(0.05))
        done = 0
        while done < ticks and not self._w.command_done(drone):
            n = min(chunk, ticks - done)
            self._w.step(n)
            done += n
        return self._w.command_done(drone)

    def _yaw(self, drone: Any) -> float:
        return float(self._w.get_state(drone)["euler_rpy"][2])

    def move_by_velocity(self, vx: float, vy: float, vz: float, duration: Optional[float] = None,
                         yaw: Optional[float] = None, yaw_rate: Optional[float] = None,
                         drone: Any = 0) -> None:
        """World velocity (m/s, ENU); heading held at ``yaw`` (rad; default: the current
        heading) or turning at ``yaw_rate`` (rad/s)."""
        if yaw_rate is not None:
            self._w.set_velocity_yaw_rate(drone, [vx, vy, vz], float(yaw_rate))
        else:
            self._w.set_velocity_headless(drone, [vx, vy, vz],
                                          self._yaw(drone) if yaw is None else float(yaw))
        self._run(duration)

    def move_by_velocity_z(self, vx: float, vy: float, z: float, duration: Optional[float] = None,
                           yaw: Optional[float] = None, drone: Any = 0,
                           z_gain: float = 2.0, max_vz: float = 3.0) -> None:
        """Horizontal velocity (m/s) at altitude ``z`` (m): the vertical velocity is
        ``clip(z_gain * (z - z_now), ±max_vz)``, recomputed every tick while ``duration``
        runs (without a duration, once)."""
        yaw = self._yaw(drone) if yaw is None else float(yaw)

        def set_once():
            dz = z - float(self._w.get_state(drone)["position"][2])
            vz = max(-max_vz, min(max_vz, z_gain * dz))
            self._w.set_velocity_headless(drone, [vx, vy, vz], yaw)

        set_once()
        if duration:
            for _ in range(self._w.ticks_of(float(duration))):
                self._w.step(1)
                set_once()

    def move_by_roll_pitch_yaw_throttle(self, roll: float, pitch: float, yaw: float, throttle: float,
                                        duration: Optional[float] = None, drone: Any = 0) -> None:
        """Attitude (rad) + collective throttle in [0, 1]."""
        self._w.set_attitude_throttle(drone, float(roll), float(pitch), float(yaw), float(throttle))
        self._run(duration)

    def move_by_angle_rates_throttle(self, roll_rate: float, pitch_rate: float, yaw_rate: float,
                                     throttle: float, duration: Optional[float] = None,
                                     drone: Any = 0) -> None:
        """Body rates (rad/s, FLU) + collective throttle in [0, 1]."""
        self._w.set_rates_throttle(drone, float(roll_rate), float(pitch_rate), float(yaw_rate),
                                   float(throttle))
        self._run(duration)

    def move_by_motor_pwms(self, front_right: float, rear_left: float, front_left: float,
                           rear_right: float, duration: Optional[float] = None,
                           drone: Any = 0) -> None:
        """Motor signals in [0, 1] in the rotor order of docs/frames.md (AirSim's order)."""
        self._w.set_motors(drone, float(front_right), float(rear_left), float(front_left),
                           float(rear_right))
        self._run(duration)

    def move_to_position(self, x: float, y: float, z: float, velocity: float = 0.0,
                         timeout: Optional[float] = None, yaw: Optional[float] = None,
                         drone: Any = 0) -> bool:
        """Flies to (x, y, z) at most ``velocity`` m/s (<= 0: the cascade's default), heading
        kept or turned to ``yaw``. Returns whether the command finished."""
        self._w.move_to(drone, [x, y, z], float(velocity), None if yaw is None else float(yaw))
        return self._wait(drone, timeout)

    def move_to_z(self, z: float, timeout: Optional[float] = None, drone: Any = 0) -> bool:
        """Climbs / descends to altitude ``z`` (m), holding xy."""
        self._w.set_altitude(drone, float(z))
        return self._wait(drone, timeout)

    def rotate_to_yaw(self, yaw: float, timeout: Optional[float] = None, drone: Any = 0) -> bool:
        """Turns to heading ``yaw`` (rad, ENU: 0 east, + CCW), holding position."""
        self._w.rotate_to_yaw(drone, float(yaw))
        return self._wait(drone, timeout)

    def hover(self, drone: Any = 0) -> None:
        """Holds the current position and heading."""
        self._w.hover(drone)

    def takeoff(self, timeout: Optional[float] = None, drone: Any = 0) -> bool:
        """Climbs to the cascade's take-off height above the take-off point."""
        self._w.takeoff(drone)
        return self._wait(drone, timeout)

    def land(self, timeout: Optional[float] = None, drone: Any = 0) -> bool:
        """Descends until landed, then motors off."""
        self._w.land(drone)
        return self._wait(drone, timeout)

    def place(self, position: Sequence[float], yaw: float = 0.0, airborne: bool = True,
              drone: Any = 0) -> None:
        """Teleports a drone (hovering at ``position`` or resting below it)."""
        self._w.place(drone, list(position), float(yaw), bool(airborne))

    def __repr__(self) -> str:
        return f"counterswarm.World({self.num_drones} drones, t={self.time_s:.3f} s)"


class WorldSnapshot:
    """Everything that changes in a :class:`World` (``World.snapshot()``); restore it with
    ``World.restore(s)``, as many times as wanted."""

    __slots__ = ("_world", "_snap", "tick")

    def __init__(self, world: World, snap: Any):
        self._world = world
        self._snap = snap
        self.tick = world.tick

    def __repr__(self) -> str:
        return f"counterswarm.WorldSnapshot(tick={self.tick})"


class Drone:
    """One drone of a :class:`World`: the world's verbs with ``drone`` bound."""

    _VERBS = ("get_state", "get_camera_images", "command_done", "move_by_velocity",
              "move_by_velocity_z", "move_by_roll_pitch_yaw_throttle",
              "move_by_angle_rates_throttle", "move_by_motor_pwms", "move_to_position",
              "move_to_z", "rotate_to_yaw", "hover", "takeoff", "land", "place")

    def __init__(self, world: World, index: int):
        self.world = world
        self.index = index
        self.name = world.drone_names[index]

    def __getattr__(self, verb: str):
        if verb in Drone._VERBS:
            fn = getattr(self.world, verb)
            return lambda *a, **k: fn(*a, drone=self.index, **k)
        raise AttributeError(verb)

    def __dir__(self):
        return list(super().__dir__()) + list(Drone._VERBS)

    def __repr__(self) -> str:
        return f"counterswarm.Drone({self.name!r})"
