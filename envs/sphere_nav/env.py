"""SphereNav: a force-driven sphere crossing a walled arena with static boxes and moving cylinders to a goal.

The thesis's curriculum environment (PyBullet, 1/240 s physics, 24-ray lidar). The world is built once per
env: walls and the robot at construction, obstacles drawn from a pool at each reset, cylinders moved
kinematically once per step. See :class:`envs.sphere_nav.presets.SphereNavConfig` for every argument.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as p

from envs.perturb.actuation import ContinuousActuation
from envs.perturb.dynamics import EpisodeDynamics, draw_dynamics
from envs.perturb.rng import episode_generator
from envs.perturb.sensors import RangeSensorModel
from envs.sim.arena import IDENTITY, ObstaclePool, create_floor, create_marker, create_sphere, create_walls
from envs.sim.client import TIMESTEP, PhysicsClient
from envs.sim.lidar import PlanarLidar
from envs.sim.path_distance import PathDistance
from envs.sim.safe_path_field import SafePathField
from envs.sim.sampling import Layout, LayoutSpec, Region, sample_layout, sample_start
from envs.sim.scene_replay import SceneReplay
from envs.sim.sim_env import SimEnvMixin
from envs.sphere_nav.presets import SphereNavConfig, resolve_config, reward_terms
from envs.sphere_nav.rewards import RewardState, WeightedReward

# info["hit"]: what ended the episode by collision (0 when nothing did).
HIT_NONE, HIT_WALL, HIT_BOX, HIT_CYLINDER, HIT_GROUND = 0, 1, 2, 3, 4
ACTION_TOLERANCE = 1e-6
# Published-code force shield: force × clip((min_lidar − 0.45) / 1.15, 0.20, 1).
SHIELD_DISTANCE, SHIELD_SPAN, SHIELD_FLOOR = 0.45, 1.15, 0.20
# Obstacle sizes are drawn on this grid so pooled bodies can be reused (see ObstaclePool).
SIZE_RESOLUTION = 0.01
RENDER_SIZE = 320
# ``lidar_rate`` feature: each ray's range change per second, clipped here (m/s). A ray sliding off an edge
# jumps by metres in one step; the clip keeps those jumps from swamping the running observation statistics.
LIDAR_RATE_CLIP = 5.0


class SphereNavEnv(SimEnvMixin, gym.Env):
    """Continuous 2-D force control of a sphere; observation = the configured features, concatenated."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(
        self,
        *,
        preset: str | None = None,
        stage: int | None = None,
        render_mode: str | None = None,
        **kwargs: Any,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} is invalid; allowed: None, 'rgb_array'")
        self.config: SphereNavConfig = resolve_config(preset, stage, kwargs)
        self.preset, self.render_mode = preset, render_mode
        cfg = self.config
        self._reward = WeightedReward(reward_terms(cfg.reward, preset))
        self._spec = LayoutSpec(
            arena_size=cfg.arena_size,
            n_static=cfg.n_static,
            n_dynamic=cfg.n_dynamic,
            n_orbital=cfg.n_orbital,
            box_half_extent_range=cfg.box_half_extent_range,
            cylinder_radius_range=cfg.cylinder_radius_range,
            static_clearance=cfg.static_clearance,
            dynamic_clearance=cfg.dynamic_clearance,
            robot_radius=cfg.robot_radius,
            omega_bounds=cfg.omega_bounds,
            size_resolution=SIZE_RESOLUTION,
        )
        self.metadata = {**self.metadata, "render_fps": round(1.0 / (cfg.substeps * TIMESTEP))}
        self._dt = cfg.substeps * TIMESTEP
        self._goal = cfg.goal_xy

        self._sim = PhysicsClient()
        cid = self._sim.id
        walls = create_walls(cid, cfg.arena_size)
        create_floor(cid, cfg.arena_size)
        self._robot = create_sphere(
            cid,
            cfg.robot_radius,
            cfg.robot_mass,
            cfg.linear_damping,
            cfg.angular_damping,
            cfg.lateral_friction,
        )
        create_marker(cid, (*self._goal, 0.0), cfg.success_radius)
        self._pool = ObstaclePool(cid, SIZE_RESOLUTION)
        self._lidar = PlanarLidar(
            cid,
            cfg.lidar_rays,
            cfg.lidar_range_m,
            cfg.robot_radius,
            report_fraction=cfg.legacy_lidar_fraction,
        )
        self._body_kind = {self._sim.plane: HIT_GROUND, **{w: HIT_WALL for w in walls}}
        self._cylinders: list[int] = []
        self._layout: Layout | None = None
        # goal_metric "path" / "safe_path": this episode's shortest / clearance-weighted paths
        self._path: PathDistance | SafePathField | None = None
        self._goal_distance = 0.0  # straight-line, whatever the reward's metric

        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        low, high = self._observation_layout()
        self.observation_space = gym.spaces.Box(low, high, dtype=np.float32)
        self._obs = np.zeros(low.shape, dtype=np.float32)
        self._state = RewardState()
        self._terms = np.zeros(len(self._reward))
        self._episode_terms = np.zeros(len(self._reward))
        self._steps = 0
        self._position = (0.0, 0.0)
        self._centre = (0.0, 0.0, 0.0)
        self._min_lidar = math.inf
        self._previous_ranges = np.zeros(cfg.lidar_rays)
        self._goal_frame = cfg.frame == "goal"
        self._heading = (1.0, 0.0)  # goal frame: the world direction of the observation's +x axis
        self._camera = None
        self._scene_replay: SceneReplay | None = None
        self._build_perturbations()

    # ----------------------------------------------------------------- public API
    @property
    def robot_body(self) -> int:
        return self._robot

    @property
    def cylinder_bodies(self) -> tuple[int, ...]:
        """This episode's moving cylinders, in the order of ``layout.cylinders``."""
        return tuple(self._cylinders)

    @property
    def scene_replay(self) -> SceneReplay | None:
        """The failed-scene replay of a training env (:meth:`enable_scene_replay`); None on every other env."""
        return self._scene_replay

    def enable_scene_replay(self, prob: float, max_replays: int, capacity: int) -> SceneReplay:
        """From now on, replay failed episodes' scenes (see :mod:`envs.sim.scene_replay`); training envs only."""
        self._scene_replay = SceneReplay(prob, max_replays, capacity)
        return self._scene_replay

    @property
    def layout(self) -> Layout | None:
        """The current episode's obstacles (boxes, cylinders and their motion)."""
        return self._layout

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        self._guard_reset()
        super().reset(seed=seed)
        cfg, cid = self.config, self._sim.id
        if cfg.perturb is not None:
            self._start_perturbations()
        self._pool.park_all()
        replay = self._scene_replay
        layout, start = self._sample_scene() if replay is None else replay.draw(self.np_random, self._sample_scene)
        for box in layout.boxes:
            self._body_kind[self._pool.box(box.center, box.half_extents)] = HIT_BOX
        self._cylinders = [self._pool.cylinder(c.center, c.radius) for c in layout.cylinders]
        for body, xy in zip(self._cylinders, layout.motion.positions()):
            self._body_kind[body] = HIT_CYLINDER
            self._pool.place(body, xy)
        self._layout = layout
        centers, half = [b.center for b in layout.boxes], [b.half_extents for b in layout.boxes]
        if cfg.goal_metric == "path":
            self._path = PathDistance(self._goal, centers, half, cfg.robot_radius, cfg.arena_size)
        elif cfg.goal_metric == "safe_path":
            self._path = SafePathField(self._goal, centers, half, cfg.robot_radius, cfg.arena_size,
                                       cfg.path_margin, cfg.path_cost)
        p.resetBasePositionAndOrientation(
            self._robot, (float(start[0]), float(start[1]), cfg.spawn_z), IDENTITY, physicsClientId=cid
        )
        p.resetBaseVelocity(self._robot, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), physicsClientId=cid)
        self._steps = 0
        self._terms[:] = 0.0
        self._episode_terms[:] = 0.0
        state = self._state
        state.success = state.collision = state.timeout = False
        self._observe(state)
        state.previous_distance = state.distance
        return self._obs.copy(), self._info(HIT_NONE)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        self._guard_step()
        ax, ay = self._check_action(action)
        if self._goal_frame:
            ax, ay = self._to_world(ax, ay)
        cfg, cid, robot = self.config, self._sim.id, self._robot
        commanded = ax, ay
        if self._actuation is not None:
            ax, ay = self._actuation(np.array(commanded), self._perturb_rng).tolist()
        scale = cfg.force_scale * self._force_factor
        if cfg.force_shield:
            scale *= min(max((self._min_lidar - SHIELD_DISTANCE) / SHIELD_SPAN, SHIELD_FLOOR), 1.0)
        force = (ax * scale, ay * scale, 0.0)
        if self._cylinders:
            self._move_cylinders()
        # Forces are cleared after every physics step, so they are re-applied on each substep, at the centre
        # read at the start of the step. The centre's horizontal drift within the step only adds a torque
        # about the vertical axis (drift × horizontal force), which does not roll the sphere: against
        # re-reading the centre every substep, 300 random steps differed by < 0.2 mm.
        centre = self._centre
        for _ in range(cfg.substeps):
            p.applyExternalForce(robot, -1, force, centre, p.WORLD_FRAME, physicsClientId=cid)
            p.stepSimulation(physicsClientId=cid)
        self._steps += 1

        state = self._state
        state.previous_distance = state.distance
        old_x, old_y = self._position
        self._observe(state)
        hit = self._collision_code()
        state.action_x, state.action_y = commanded
        state.step_displacement = math.hypot(self._position[0] - old_x, self._position[1] - old_y)
        state.collision = hit != HIT_NONE
        state.success = not state.collision and self._goal_distance < cfg.success_radius
        terminated = state.collision or state.success
        state.timeout = truncated = not terminated and self._steps >= cfg.max_steps
        reward = self._reward(state, self._terms)
        self._episode_terms += self._terms
        if self._scene_replay is not None and (terminated or truncated):
            self._scene_replay.episode_end(state.success)
        self._end_step(terminated, truncated)
        return self._obs.copy(), reward, terminated, truncated, self._info(hit)

    def render(self) -> np.ndarray | None:
        """Top-down TinyRenderer image of the whole arena (``rgb_array`` mode), else None."""
        if self.render_mode != "rgb_array":
            return None
        cid, a = self._sim.id, self.config.arena_size
        if self._camera is None:
            height = 1.2 * a
            view = p.computeViewMatrix(
                (a / 2, a / 2, height), (a / 2, a / 2, 0.0), (0, 1, 0), physicsClientId=cid
            )
            fov = math.degrees(2.0 * math.atan((a / 2 + 0.5) / height))
            proj = p.computeProjectionMatrixFOV(fov, 1.0, 0.1, 2.0 * height, physicsClientId=cid)
            self._camera = (view, proj)
        _, _, rgba, _, _ = p.getCameraImage(
            RENDER_SIZE, RENDER_SIZE, *self._camera, renderer=p.ER_TINY_RENDERER, physicsClientId=cid
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(RENDER_SIZE, RENDER_SIZE, 4)[:, :, :3].copy()

    def close(self) -> None:
        self._guard_close()
        self._sim.close()

    # ----------------------------------------------------------------- internals
    def _build_perturbations(self) -> None:
        """The models of ``config.perturb`` that are on (None for those that are off)."""
        pz = self.config.perturb
        self._lidar_model = self._actuation = None
        self._dynamics = EpisodeDynamics()
        self._force_factor = 1.0 if pz is None else pz.actuation_scale
        self._perturb_rng = np.random.default_rng(0)
        if pz is None:
            return
        if any((pz.lidar_noise_m, pz.lidar_noise_rel, pz.lidar_dropout, pz.lidar_quantum_m, pz.lidar_stuck)):
            self._lidar_model = RangeSensorModel(
                max_range=self._lidar.high, noise_m=pz.lidar_noise_m, noise_rel=pz.lidar_noise_rel,
                dropout=pz.lidar_dropout, quantum_m=pz.lidar_quantum_m, stuck=pz.lidar_stuck)
        if pz.action_delay_steps or pz.action_lag_s or pz.action_noise:
            self._actuation = ContinuousActuation(dim=2, dt=self._dt, delay_steps=pz.action_delay_steps,
                                                  lag_s=pz.action_lag_s, noise=pz.action_noise)

    def _start_perturbations(self) -> None:
        """Begin an episode's perturbations from a stream derived from (not drawn from) ``np_random``."""
        pz, cfg = self.config.perturb, self.config
        self._perturb_rng = rng = episode_generator(self.np_random)
        if self._lidar_model is not None:
            self._lidar_model.start(rng, cfg.lidar_rays)
        if self._actuation is not None:
            self._actuation.start()
        if pz.randomises_dynamics:
            self._dynamics = d = draw_dynamics(pz, rng)
            extra = {} if d.restitution is None else {"restitution": d.restitution}
            p.changeDynamics(self._robot, -1, mass=cfg.robot_mass * d.mass,
                             lateralFriction=cfg.lateral_friction * d.friction, physicsClientId=self._sim.id,
                             **extra)

    def _observation_layout(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the concatenated features; remembers where the lidar and the other features go."""
        rays = self.config.lidar_rays
        widths = {"lidar": rays, "lidar_rate": rays, "goal_dist": 1}
        bounds = {
            "lidar": (0.0, self._lidar.high),
            "lidar_rate": (-LIDAR_RATE_CLIP, LIDAR_RATE_CLIP),
            "goal_dir": (-1.0, 1.0),
            "goal_dist": (0.0, np.inf),
        }
        low, high, other, at = [], [], [], 0
        self._lidar_slot = self._rate_slot = None
        for feature in self.config.observation:
            width = widths.get(feature, 2)
            lo, hi = bounds.get(feature, (-np.inf, np.inf))
            if feature == "lidar":
                self._lidar_slot = slice(at, at + width)
            elif feature == "lidar_rate":
                self._rate_slot = slice(at, at + width)
            else:
                other += range(at, at + width)
            low += [lo] * width
            high += [hi] * width
            at += width
        self._other_features = tuple(f for f in self.config.observation if f not in ("lidar", "lidar_rate"))
        # One slice assignment when the non-lidar features are contiguous (the usual case), else an index.
        contiguous = other == list(range(other[0], other[-1] + 1)) if other else True
        self._other_slots = (
            slice(other[0], other[-1] + 1) if other and contiguous else np.array(other, dtype=int)
        )
        return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)

    def _sample_scene(self) -> tuple[Layout, np.ndarray]:
        """Start and layout; a fixed layout (``layout_seed``) or start is drawn first, the other after."""
        cfg, spec, rng = self.config, self._spec, self.np_random
        low, high = cfg.start_low, cfg.start_high_m
        goal = Region.point(self._goal)
        if cfg.layout_seed is None and cfg.start is None:
            start = sample_start(rng, low, high, self._goal, cfg.start_goal_min_dist, None, spec)
            return sample_layout(rng, rng, spec, (goal, Region.point(start)), start), start
        layout_rng = rng if cfg.layout_seed is None else np.random.default_rng(cfg.layout_seed)
        start_area = Region((low, low), (high, high)) if cfg.start is None else Region.point(cfg.start)
        layout = sample_layout(layout_rng, rng, spec, (goal, start_area), cfg.start)
        if cfg.start is not None:
            return layout, np.asarray(cfg.start, dtype=np.float64)
        return layout, sample_start(rng, low, high, self._goal, cfg.start_goal_min_dist, layout, spec)

    def _move_cylinders(self) -> None:
        motion, cid, z = self._layout.motion, self._sim.id, self._pool.height / 2.0
        motion.advance(self._dt * self._dynamics.obstacle_speed)
        for body, (x, y) in zip(self._cylinders, motion.positions().tolist()):
            p.resetBasePositionAndOrientation(body, (x, y, z), IDENTITY, physicsClientId=cid)

    def _to_world(self, along: float, across: float) -> tuple[float, float]:
        """A goal-frame action in world axes, about the goal direction the policy last observed; clipped."""
        ux, uy = self._heading
        ax, ay = along * ux - across * uy, along * uy + across * ux
        return min(max(ax, -1.0), 1.0), min(max(ay, -1.0), 1.0)

    def _observe(self, state: RewardState) -> None:
        """Read the robot, scan, and refresh the observation buffer and the kinematic part of ``state``."""
        cid = self._sim.id
        self._centre = centre = p.getBasePositionAndOrientation(self._robot, physicsClientId=cid)[0]
        vx, vy, _ = p.getBaseVelocity(self._robot, physicsClientId=cid)[0]
        px, py = centre[0], centre[1]
        dx, dy = self._goal[0] - px, self._goal[1] - py
        d = math.hypot(dx, dy)
        ux, uy = (dx / d, dy / d) if d > 0.0 else (0.0, 0.0)
        if self._goal_frame:
            # on the goal itself the bearing is undefined; keep the last one
            self._heading = (ux, uy) if d > 0.0 else self._heading
            ranges = self._lidar.scan(centre, self._heading)
        else:
            ranges = self._lidar.scan(centre)
        self._position = (px, py)
        self._min_lidar = float(np.minimum.reduce(ranges))
        self._goal_distance, state.min_lidar = d, self._min_lidar
        state.velocity_x, state.velocity_y = vx, vy
        if self._path is None:
            state.distance, state.goal_dir_x, state.goal_dir_y = d, ux, uy
        else:
            state.distance, state.goal_dir_x, state.goal_dir_y = self._path.query(px, py)
        rel, unit, vel = (dx, dy), (ux, uy), (vx, vy)
        if self._goal_frame:
            hx, hy = self._heading
            rel, unit, vel = (d, 0.0), (float(d > 0.0), 0.0), (vx * hx + vy * hy, vy * hx - vx * hy)
        values = {"goal_rel": rel, "goal_dir": unit, "goal_dist": (d,), "velocity": vel, "position": (px, py)}
        obs = self._obs
        if self._lidar_model is not None:  # the sensor's reading; the reward and the shield keep the true ranges
            ranges = self._lidar_model(ranges, self._perturb_rng)
        if self._lidar_slot is not None:
            obs[self._lidar_slot] = ranges
        if self._rate_slot is not None:
            self._observe_rate(ranges)
        obs[self._other_slots] = [v for feature in self._other_features for v in values[feature]]

    def _observe_rate(self, ranges: np.ndarray) -> None:
        """Range change per second of each ray since the last step (zero on reset: no previous scan).

        A single scan cannot tell a cylinder coming at the robot from one moving away; the rate can.
        """
        rate = self._obs[self._rate_slot]
        if self._steps == 0:
            rate[:] = 0.0
        else:
            np.clip((ranges - self._previous_ranges) / self._dt, -LIDAR_RATE_CLIP, LIDAR_RATE_CLIP, out=rate)
        self._previous_ranges[:] = ranges

    def _collision_code(self) -> int:
        """What the robot touches after the substeps; the plane counts only in legacy mode."""
        ground = HIT_NONE
        for contact in p.getContactPoints(bodyA=self._robot, physicsClientId=self._sim.id):
            kind = self._body_kind.get(contact[2], HIT_WALL)
            if kind != HIT_GROUND:
                return kind
            ground = HIT_GROUND
        return ground if self.config.legacy_ground_contact_collision else HIT_NONE

    def _check_action(self, action: Any) -> tuple[float, float]:
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"action {action!r} is invalid; allowed: 2 numbers in [-1, 1]") from None
        if a.shape != (2,):
            raise ValueError(
                f"action of shape {a.shape} is invalid; allowed: shape (2,) with values in [-1, 1]"
            )
        ax, ay = a.tolist()
        if not (math.isfinite(ax) and math.isfinite(ay)):
            raise ValueError(f"action contains non-finite values: {[ax, ay]}")
        lim = 1.0 + ACTION_TOLERANCE
        if not (-lim <= ax <= lim and -lim <= ay <= lim):
            raise ValueError(
                f"action {[ax, ay]} is outside the action space bounds [-1, 1] (tolerance {ACTION_TOLERANCE})"
            )
        return min(max(ax, -1.0), 1.0), min(max(ay, -1.0), 1.0)

    def _info(self, hit: int) -> dict[str, Any]:
        state = self._state
        return {
            "goal_distance": self._goal_distance,
            "min_lidar": self._min_lidar,
            "hit": hit,
            "position": np.array(self._position, dtype=np.float32),
            "success": state.success,
            "collision": state.collision,
            "timeout": state.timeout,
            "reward_terms": self._terms.astype(np.float32),
            "episode_reward_terms": self._episode_terms.astype(np.float32),
        }
