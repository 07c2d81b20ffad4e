"""CarSearch: the NRNH-AR car looks for a Rubik's-cube target in a block arena (paper §2.1–2.2, 2.7, 3).

One step is one macro action (forward, turn left, turn right, back; :mod:`envs.car.actions`) driven through the
kinematic model of eqs. 13–15 (:mod:`envs.sim.car_kinematics`). The car is kinematic: its box is moved substep by
substep and checked for contact; a contact stops the rest of that segment. ``forward`` halts as soon as the front
ultrasonic sensor reads below ``obstacle_threshold`` (the paper's "the agent halts").

After each action the front ultrasonic and two side readings along the servo's outer angles give the collision
bits [left, front, right] and the collision case C_c (Table 1). When the front is blocked (``camera_trigger``),
the servo camera takes three grayscale views [left, front, right]; the target counts as seen in a view when at
least ``target_min_pixels`` of its pixels are visible (segmentation mask). With ``success_source=ground_truth``
that ends the episode as a success; with ``external`` the env never ends it (a CNN1 ``TargetDetector`` transform
does). Reward eq. 11 (:mod:`envs.car.reward`); ``max_steps`` (30) truncates.

Observation: with ``views_in_obs`` (default) a Dict space of
    ``observation``: float32 vector of the ``observation`` features, in order — ``ultrasonic`` (m), ``blocked``
    (0/1), ``collision_case`` (one-hot of C_c ∈ 0..4, ground truth), ``collision_bits`` (3), ``target_in_view``
    (3, ground truth), ``pose`` (x, y, cos θ, sin θ), ``last_action`` (4: one-hot of the previous macro action
    in the order forward, left, right, back; zeros after a reset — what the robot knows it just did);
    ``views``: uint8 (3, H, W) [left, front, right]; all zeros on a step without views.
    With ``views_in_obs=false`` just the ``observation`` vector (a Box), for agents that need no images.
Info (same keys at reset and step): ``ultrasonic``, ``ranges`` (3: left, front, right), ``front_blocked``,
``collision_bits``, ``collision_case``, ``views_taken``, ``target_in_view``, ``target_pixels``, ``pose`` (x, y, θ
of the rear-axle midpoint, the model's point Q), ``target_position``, ``success``, ``collision`` (front blocked or
contact), ``contact``, ``halted``, ``timeout``, ``blocks_moved``, ``action_index``, ``reward_terms``,
``episode_reward_terms``.
Reset options: ``pose`` [x, y, θ (rad)], ``target`` [x, y], ``start_anywhere`` (any free spot, any heading).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as p

from envs.car.actions import ACTION_NAMES, continuous_to_index, macro_segments
from envs.car.config import FEATURES, CarSearchConfig, resolve_config
from envs.car.layouts import Block, load_layout
from envs.car.reward import CarReward
from envs.car.scene import Keepout, disc_is_free, sample_heading, sample_position
from envs.perturb.actuation import DelayedCommands
from envs.perturb.images import perturb_views
from envs.perturb.rng import episode_generator
from envs.perturb.sensors import RangeSensorModel
from envs.sim.arena import FLOOR_RGBA, ObstaclePool, create_floor, create_walls
from envs.sim.car_kinematics import advance, substeps, wrap_angle
from envs.sim.client import PhysicsClient
from envs.sim.pan_camera import PanCamera
from envs.sim.sim_env import SimEnvMixin
from envs.sim.target_cube import create_target_cube
from envs.sim.ultrasonic import Ultrasonic

# Table 1: collision bits [left, front, right] -> C_c; anything with the front bit 0 is case 0 (free ahead).
COLLISION_CASES = {(0, 1, 0): 1, (0, 1, 1): 2, (1, 1, 0): 3, (1, 1, 1): 4}
N_CASES = 5
CAR_RGBA = (0.15, 0.35, 0.85, 1.0)
BLOCK_RESOLUTION = 0.005
CONTACT_TOLERANCE = 1e-6
ACTION_TOLERANCE = 1e-6
TOP_VIEW_SIZE = 320
RESET_OPTIONS = ("pose", "target", "start_anywhere")
HEAD_MARGIN = 0.002  # the head bracket reaches this far past the sensor point, so rays start inside the car


def collision_case(bits: tuple[int, int, int]) -> int:
    """Table 1's class C_c for collision bits [left, front, right] (0 when the front is free)."""
    return COLLISION_CASES.get(tuple(int(b) for b in bits), 0)


def _car_body(client: int, size: tuple[float, float, float], head_offset: float, head_top: float) -> int:
    """The car's box plus the sensor head's bracket ``head_offset`` m ahead of the bumper, so contacts stop the
    head too: rays cast from inside a body miss it, so a head inside a block would read "free ahead"."""
    half = tuple(s / 2.0 for s in size)
    bracket = (head_offset / 2.0 + HEAD_MARGIN, 0.02, head_top / 2.0)
    collision = p.createCollisionShapeArray(
        [p.GEOM_BOX, p.GEOM_BOX], halfExtents=[half, bracket],
        collisionFramePositions=[(0.0, 0.0, 0.0), (half[0] + head_offset / 2.0, 0.0, bracket[2] - half[2])],
        physicsClientId=client,
    )
    return p.createMultiBody(
        baseMass=0.84,  # the paper's 840 g; the car is moved kinematically, the mass only enables contacts
        baseCollisionShapeIndex=collision,
        baseVisualShapeIndex=p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=CAR_RGBA,
                                                 physicsClientId=client),
        physicsClientId=client,
    )


class CarSearchEnv(SimEnvMixin, gym.Env):
    """Macro-action target search with an ultrasonic sensor and a three-view servo camera."""

    metadata = {"render_modes": ["rgb_array", "views"], "render_fps": 1}

    def __init__(self, *, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode={render_mode!r} is invalid; allowed: None, 'rgb_array', 'views'")
        self.render_mode = render_mode
        self.config: CarSearchConfig = resolve_config(kwargs)
        cfg = self.config
        self.layout = load_layout(cfg.layout)
        self._reward = CarReward(cfg.reward)
        self._segments = tuple(macro_segments(name, cfg.timing) for name in cfg.actions)
        a = self.layout.arena_size
        # Servo angle → yaw offset from the heading; views ordered [left, front, right].
        self._view_offsets = tuple(math.radians(s - 90.0) for s in reversed(cfg.servo_angles_deg))
        length, width, height = cfg.car_size
        self._centre_ahead = cfg.wheelbase / 2.0  # body centre ahead of the rear axle
        self._head_ahead = self._centre_ahead + length / 2.0 + cfg.sensor_offset
        # Body-centred clearance disc: the body's corners or the tip of the sensor head, whichever is farther.
        self._car_radius = max(math.hypot(length / 2.0, width / 2.0), length / 2.0 + cfg.sensor_offset + HEAD_MARGIN)

        self._sim = PhysicsClient()
        cid = self._sim.id
        create_floor(cid, a)
        # The ground plane's default checker texture would show in the views: paint it like the floor tile.
        p.changeVisualShape(self._sim.plane, -1, rgbaColor=FLOOR_RGBA, textureUniqueId=-1, physicsClientId=cid)
        create_walls(cid, a, self.layout.wall_thickness, self.layout.wall_height)
        self._pool = ObstaclePool(cid, BLOCK_RESOLUTION, self.layout.block_height)
        head_top = max(cfg.camera_height, cfg.ultrasonic_height) + 0.01
        self._car = _car_body(cid, cfg.car_size, cfg.sensor_offset, head_top)
        p.setCollisionFilterPair(self._car, self._sim.plane, -1, -1, 0, physicsClientId=cid)
        self._target = create_target_cube(cid, cfg.target_size)
        self._sonar = Ultrasonic(cid, *cfg.ultrasonic_range, cfg.ultrasonic_beam_deg, cfg.ultrasonic_rays)
        h, w = cfg.image_size
        self._camera = PanCamera(cid, w, h, cfg.camera_fov_deg, cfg.camera_pitch_deg)
        self._top_camera = None

        n = len(cfg.actions)
        if cfg.action_mode == "discrete":
            self.action_space = gym.spaces.Discrete(n)
        else:
            self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        low, high = self._feature_bounds(a)
        vector = gym.spaces.Box(low, high, dtype=np.float32)
        if cfg.views_in_obs:
            views = gym.spaces.Box(0, 255, shape=(3, h, w), dtype=np.uint8)
            self.observation_space = gym.spaces.Dict({"observation": vector, "views": views})
        else:
            self.observation_space = vector

        self._blocks: tuple[Block, ...] = ()
        self._block_bodies: list[int] = []
        self._pose = (0.0, 0.0, 0.0)
        self._target_xy = (0.0, 0.0)
        self._views = np.zeros((3, h, w), dtype=np.uint8)
        self._build_perturbations()
        self._terms = np.zeros(len(self._reward))
        self._episode_terms = np.zeros(len(self._reward))
        self._steps = 0
        self._last_action = -1
        self._sense_state: dict[str, Any] = {}

    # ----------------------------------------------------------------- public API
    @property
    def target_body(self) -> int:
        return self._target

    @property
    def blocks(self) -> tuple[Block, ...]:
        """The blocks as they stand now (the operator moves them in the dynamic arena)."""
        return self._blocks

    @property
    def view_yaws(self) -> tuple[float, float, float]:
        """World yaw (rad) of the [left, front, right] views at the current pose."""
        return tuple(self._pose[2] + off for off in self._view_offsets)

    @property
    def camera_eye(self) -> tuple[float, float, float]:
        """World position of the servo camera."""
        return self._camera_eye()

    @property
    def horizontal_fov(self) -> float:
        """The camera's horizontal field of view (rad)."""
        return self._camera.horizontal_fov

    def capture_views(self, which: tuple[int, ...] = (0, 1, 2)) -> tuple[np.ndarray, np.ndarray]:
        """Render views now, whatever the trigger: uint8 (len(which), H, W) and the target's pixels in each.

        ``which`` picks views by index (0 left, 1 front, 2 right); rendering is the costly part of a step.
        """
        yaws = self.view_yaws
        return self._camera.capture(self._camera_eye(), [yaws[i] for i in which], self._target)

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[dict | np.ndarray, dict]:
        self._guard_reset()
        super().reset(seed=seed)
        options = dict(options or {})
        for key in options:
            if key not in RESET_OPTIONS:
                raise ValueError(f"reset option {key!r} is not known; allowed: {', '.join(RESET_OPTIONS)}")
        self._place_blocks(self.layout.blocks)
        self._place_target(options.get("target"))
        self._place_start(options.get("pose"), bool(options.get("start_anywhere", False)))
        self._steps = 0
        self._last_action = -1
        self._terms[:] = 0.0
        self._episode_terms[:] = 0.0
        if self.config.perturb is not None:
            self._start_perturbations()
        self._sense()
        # A reset never ends an episode, so it never reports success (target_in_view still says what is seen).
        return self._observation(), self._info(success=False, collided=False, contact=False, halted=False,
                                               timeout=False, moved=0, action=-1)

    def step(self, action: Any) -> tuple[dict | np.ndarray, float, bool, bool, dict]:
        self._guard_step()
        index = self._action_index(action)
        self._last_action = index
        cfg = self.config
        executed = index if self._delay is None else self._delay(index)
        contact, halted = (False, False) if executed is None else self._drive(executed)
        moved = self._operate()
        self._steps += 1
        self._sense()
        s = self._sense_state
        detected = s["detected"]
        collided = bool(s["front_blocked"] or contact)
        reward = self._reward(detected, collided, self._terms)
        self._episode_terms += self._terms
        terminated = detected
        truncated = not terminated and self._steps >= cfg.max_steps
        info = self._info(success=detected, collided=collided, contact=contact, halted=halted, timeout=truncated,
                          moved=moved, action=index)
        self._end_step(terminated, truncated)
        return self._observation(), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """``rgb_array``: top-down image of the arena; ``views``: the three RGB views side by side."""
        if self.render_mode == "views":
            eye = self._camera_eye()
            return np.concatenate([self._camera.render(eye, yaw)[0] for yaw in self.view_yaws], axis=1)
        if self.render_mode != "rgb_array":
            return None
        cid, a = self._sim.id, self.layout.arena_size
        if self._top_camera is None:
            eye_z = 1.5 * a
            view = p.computeViewMatrix((a / 2, a / 2, eye_z), (a / 2, a / 2, 0.0), (0, 1, 0), physicsClientId=cid)
            fov = math.degrees(2.0 * math.atan((a / 2 + 0.1) / eye_z))
            self._top_camera = (view, p.computeProjectionMatrixFOV(fov, 1.0, 0.1, 2 * eye_z, physicsClientId=cid))
        rgba = p.getCameraImage(TOP_VIEW_SIZE, TOP_VIEW_SIZE, *self._top_camera, renderer=p.ER_TINY_RENDERER,
                                physicsClientId=cid)[2]
        return np.asarray(rgba, dtype=np.uint8).reshape(TOP_VIEW_SIZE, TOP_VIEW_SIZE, 4)[:, :, :3].copy()

    def close(self) -> None:
        self._guard_close()
        self._sim.close()

    # ----------------------------------------------------------------- perturbations
    def _build_perturbations(self) -> None:
        """The models of ``config.perturb`` that are on (None for those that are off)."""
        pz = self.config.perturb
        self._sonar_model = self._delay = None
        self._image_perturbed = False
        self._perturb_rng = np.random.default_rng(0)
        if pz is None:
            return
        if pz.sonar_noise_m or pz.sonar_missed_echo:
            self._sonar_model = RangeSensorModel(max_range=self._sonar.max_range, noise_m=pz.sonar_noise_m,
                                                 dropout=pz.sonar_missed_echo)
        self._image_perturbed = bool(pz.image_noise or pz.image_brightness or pz.image_contrast != 1.0
                                     or pz.image_blur_px > 1)
        if pz.action_delay_steps:
            self._delay = DelayedCommands(pz.action_delay_steps)

    def _start_perturbations(self) -> None:
        self._perturb_rng = episode_generator(self.np_random)
        if self._delay is not None:
            self._delay.start()

    # ----------------------------------------------------------------- scene
    def _place_blocks(self, blocks: tuple[Block, ...]) -> None:
        self._pool.park_all()
        self._blocks = blocks
        self._block_bodies = [self._pool.box(b.center, b.half) for b in blocks]

    def _place_target(self, target: Any) -> None:
        half = self.config.target_size / 2.0
        a = self.layout.arena_size
        if target is None:
            xy = sample_position(self.np_random, self.layout.target, half * math.sqrt(2.0), self._blocks, a,
                                 what="target")
        else:
            xy = self._option_xy("target", target, 2)
            if not disc_is_free(xy, half, self._blocks, a):
                raise ValueError(f"reset option target={list(xy)} overlaps a block or a wall")
        yaw = float(self.np_random.uniform(-math.pi, math.pi))
        self._target_xy = (float(xy[0]), float(xy[1]))
        p.resetBasePositionAndOrientation(self._target, (*self._target_xy, half), p.getQuaternionFromEuler(
            (0.0, 0.0, yaw)), physicsClientId=self._sim.id)

    def _place_start(self, pose: Any, anywhere: bool) -> None:
        if pose is not None:
            x, y, theta = self._option_xy("pose", pose, 3)
            self._set_pose(x, y, theta)
            if self._in_contact():
                raise ValueError(f"reset option pose={[x, y, theta]} puts the car into a block, a wall or the target")
            return
        keep = (Keepout(self._target_xy, self.config.target_size),)
        r, a = self._car_radius, self.layout.arena_size
        # The clearance disc is centred on the body, which sits ahead of the rear axle; place the body, then the axle.
        centre = sample_position(self.np_random, None if anywhere else self.layout.start, r, self._blocks, a, keep,
                                 what="start")
        theta = float(self.np_random.uniform(-math.pi, math.pi)) if anywhere else sample_heading(
            self.np_random, self.layout.start)
        d = self._centre_ahead
        self._set_pose(centre[0] - d * math.cos(theta), centre[1] - d * math.sin(theta), theta)

    @staticmethod
    def _option_xy(name: str, value: Any, n: int) -> tuple[float, ...]:
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            arr = np.zeros(0)
        if arr.shape != (n,) or not np.all(np.isfinite(arr)):
            raise ValueError(f"reset option {name}={value!r} is invalid; allowed: {n} finite numbers")
        return tuple(float(v) for v in arr)

    def _operate(self) -> int:
        rules = self.config.operator_rules
        if rules is None or not rules.due(self._steps + 1):
            return 0
        centre = self._body_centre()
        keep = (Keepout(centre, self._car_radius), Keepout(self._target_xy, self.config.target_size))
        blocks, moved = rules.rearrange(self.np_random, self._blocks, self.layout.arena_size, keep)
        for i in moved:
            self._pool.place(self._block_bodies[i], blocks[i].center)
        self._blocks = blocks
        return len(moved)

    # ----------------------------------------------------------------- motion
    def _body_centre(self) -> tuple[float, float]:
        x, y, th = self._pose
        return x + self._centre_ahead * math.cos(th), y + self._centre_ahead * math.sin(th)

    def _set_pose(self, x: float, y: float, theta: float) -> None:
        self._pose = (x, y, wrap_angle(theta))
        d = self._centre_ahead
        p.resetBasePositionAndOrientation(
            self._car, (x + d * math.cos(theta), y + d * math.sin(theta), self.config.car_size[2] / 2.0),
            p.getQuaternionFromEuler((0.0, 0.0, theta)), physicsClientId=self._sim.id,
        )

    def _in_contact(self) -> bool:
        cid = self._sim.id
        p.performCollisionDetection(physicsClientId=cid)
        return any(c[8] < CONTACT_TOLERANCE for c in p.getContactPoints(bodyA=self._car, physicsClientId=cid))

    def _drive(self, index: int) -> tuple[bool, bool]:
        """Run one macro action; returns (touched something, halted by the ultrasonic sensor)."""
        cfg, geometry = self.config, self.config.geometry
        contact = False
        for seg in self._segments[index]:
            n, dt = substeps(seg, cfg.substep_s)
            kappa = geometry.curvature(seg.steer)
            watch = cfg.halt_on_obstacle and seg.speed > 0.0 and seg.steer == 0.0
            for _ in range(n):
                if watch and self._front_range() < cfg.obstacle_threshold:
                    return contact, True
                x, y, th = self._pose
                self._set_pose(*advance(x, y, th, seg.speed, kappa, dt))
                if self._in_contact():
                    self._set_pose(x, y, th)
                    contact = True
                    break  # blocked for the rest of this segment
        return contact, False

    # ----------------------------------------------------------------- sensing
    def _head(self) -> tuple[float, float]:
        x, y, th = self._pose
        return x + self._head_ahead * math.cos(th), y + self._head_ahead * math.sin(th)

    def _camera_eye(self) -> tuple[float, float, float]:
        return (*self._head(), self.config.camera_height)

    def _front_range(self) -> float:
        return float(self._sonar.measure((*self._head(), self.config.ultrasonic_height), (self._pose[2],))[0])

    def _sense(self) -> None:
        cfg, th = self.config, self._pose[2]
        left, _, right = self._view_offsets
        ranges = self._sonar.measure((*self._head(), cfg.ultrasonic_height), (th + left, th, th + right))
        if self._sonar_model is not None:  # what the car reads, and so what its bits and camera trigger follow
            ranges = np.maximum(self._sonar_model(ranges, self._perturb_rng), self._sonar.min_range)
        bits = (int(ranges[0] < cfg.side_threshold), int(ranges[1] < cfg.obstacle_threshold),
                int(ranges[2] < cfg.side_threshold))
        blocked = bool(bits[1])
        take = cfg.camera_trigger == "always" or (cfg.camera_trigger == "blocked" and blocked)
        if take:
            self._views, pixels = self.capture_views()
            if self._image_perturbed:  # the target counts as seen by its true pixels; the views are what CNNs get
                self._views = perturb_views(self._views, cfg.perturb, self._perturb_rng)
        else:
            self._views[:] = 0
            pixels = np.zeros(3, dtype=np.int64)
        in_view = (pixels >= cfg.target_min_pixels).astype(np.int8)
        self._sense_state = {
            "ranges": ranges.astype(np.float32),
            "bits": np.array(bits, dtype=np.int8),
            "case": collision_case(bits),
            "front_blocked": blocked,
            "views_taken": take,
            "pixels": pixels.astype(np.int32),
            "in_view": in_view,
            "detected": cfg.success_source == "ground_truth" and bool(in_view.any()),
        }

    # ----------------------------------------------------------------- spaces, observation, info
    def _feature_bounds(self, arena_size: float) -> tuple[np.ndarray, np.ndarray]:
        lo_r, hi_r = self.config.ultrasonic_range
        bounds = {"ultrasonic": ([lo_r], [hi_r]), "pose": ([0.0, 0.0, -1.0, -1.0], [arena_size, arena_size, 1, 1])}
        low, high = [], []
        for feature in self.config.observation:
            lo, hi = bounds.get(feature, ([0.0] * FEATURES[feature], [1.0] * FEATURES[feature]))
            low += lo
            high += hi
        return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)

    def _observation(self) -> dict[str, np.ndarray] | np.ndarray:
        s, (x, y, th) = self._sense_state, self._pose
        onehot = np.zeros(N_CASES)
        onehot[s["case"]] = 1.0
        last = np.zeros(len(ACTION_NAMES))
        if self._last_action >= 0:
            last[ACTION_NAMES.index(self.config.actions[self._last_action])] = 1.0
        values = {
            "ultrasonic": s["ranges"][1:2],
            "blocked": (float(s["front_blocked"]),),
            "collision_case": onehot,
            "collision_bits": s["bits"],
            "target_in_view": s["in_view"],
            "pose": (x, y, math.cos(th), math.sin(th)),
            "last_action": last,
        }
        vec = np.concatenate([np.asarray(values[f], dtype=np.float32) for f in self.config.observation])
        return {"observation": vec, "views": self._views.copy()} if self.config.views_in_obs else vec

    def _info(self, *, success: bool, collided: bool, contact: bool, halted: bool, timeout: bool, moved: int,
              action: int) -> dict[str, Any]:
        s = self._sense_state
        return {
            "ultrasonic": float(s["ranges"][1]),
            "ranges": s["ranges"].copy(),
            "front_blocked": s["front_blocked"],
            "collision_bits": s["bits"].copy(),
            "collision_case": s["case"],
            "views_taken": s["views_taken"],
            "target_in_view": s["in_view"].copy(),
            "target_pixels": s["pixels"].copy(),
            "pose": np.array(self._pose, dtype=np.float32),
            "target_position": np.array(self._target_xy, dtype=np.float32),
            "success": success,
            "collision": collided,
            "contact": contact,
            "halted": halted,
            "timeout": timeout,
            "blocks_moved": moved,
            "action_index": action,
            "reward_terms": self._terms.astype(np.float32),
            "episode_reward_terms": self._episode_terms.astype(np.float32),
        }

    def _action_index(self, action: Any) -> int:
        n = len(self.config.actions)
        if self.config.action_mode == "discrete":
            arr = np.asarray(action).reshape(-1)
            integral = arr.dtype.kind in "iu" or (arr.dtype.kind == "f" and np.isfinite(arr).all()
                                                  and np.all(arr == np.round(arr)))
            if arr.size != 1 or not integral:
                raise ValueError(f"action {action!r} is invalid; allowed: an integer in [0, {n - 1}] "
                                 f"({', '.join(self.config.actions)})")
            index = int(arr[0])
            if not 0 <= index < n:
                names = ", ".join(self.config.actions)
                raise ValueError(f"action {index} is out of range; allowed: 0..{n - 1} ({names})")
            return index
        try:
            arr = np.asarray(action, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise ValueError(f"action {action!r} is invalid; allowed: one number in [-1, 1]") from None
        if arr.size != 1:
            raise ValueError(f"action of shape {np.shape(action)} is invalid; allowed: shape (1,) in [-1, 1]")
        value = float(arr[0])
        if not math.isfinite(value):
            raise ValueError(f"action contains non-finite values: {[value]}")
        if abs(value) > 1.0 + ACTION_TOLERANCE:
            raise ValueError(f"action {value} is outside the action space bounds [-1, 1]")
        return continuous_to_index(min(max(value, -1.0), 1.0), n)

    def action_name(self, index: int) -> str:
        return self.config.actions[index]
