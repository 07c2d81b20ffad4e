"""A camera on a pan servo: one TinyRenderer image per servo angle, converted to grayscale.

Rendering costs milliseconds per view (the rest of a car step costs microseconds), so the env asks for views
only when it needs them. The segmentation mask comes with each image at no extra cost; it gives the exact number
of pixels of a body (the target) in each view, which is the simulator's ground truth for "target in view".
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pybullet as p

# ITU-R BT.601 luma weights, as most grayscale conversions use.
LUMA = np.array([0.299, 0.587, 0.114])


class PanCamera:
    """Square-pixel pinhole camera; ``fov_deg`` is the vertical field of view, ``pitch_deg`` < 0 looks down."""

    def __init__(
        self,
        client: int,
        width: int = 150,
        height: int = 150,
        fov_deg: float = 60.0,
        pitch_deg: float = -10.0,
        near: float = 0.01,
        far: float = 6.0,
    ) -> None:
        for name, value in (("width", width), ("height", height)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 8:
                raise ValueError(f"camera {name}={value!r} is invalid; allowed: an integer >= 8")
        if not 0.0 < fov_deg < 180.0:
            raise ValueError(f"camera fov_deg={fov_deg!r} is invalid; allowed: 0 < fov < 180")
        self._client = client
        self.width, self.height = width, height
        self.fov = math.radians(fov_deg)
        self.pitch = math.radians(pitch_deg)
        self._proj = p.computeProjectionMatrixFOV(fov_deg, width / height, near, far, physicsClientId=client)

    @property
    def horizontal_fov(self) -> float:
        """Horizontal field of view (rad)."""
        return 2.0 * math.atan(math.tan(self.fov / 2.0) * self.width / self.height)

    def _view(self, eye: Sequence[float], yaw: float) -> list[float]:
        c = math.cos(self.pitch)
        look = (eye[0] + c * math.cos(yaw), eye[1] + c * math.sin(yaw), eye[2] + math.sin(self.pitch))
        return p.computeViewMatrix(eye, look, (0.0, 0.0, 1.0), physicsClientId=self._client)

    def render(self, eye: Sequence[float], yaw: float) -> tuple[np.ndarray, np.ndarray]:
        """RGB (H, W, 3) uint8 image and segmentation mask (H, W) of body ids, looking along ``yaw``."""
        _, _, rgba, _, seg = p.getCameraImage(
            self.width, self.height, self._view(eye, yaw), self._proj,
            renderer=p.ER_TINY_RENDERER, physicsClientId=self._client,
        )
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
        return rgb, np.asarray(seg, dtype=np.int32).reshape(self.height, self.width)

    def capture(
        self, eye: Sequence[float], yaws: Sequence[float], count_body: int | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Grayscale views (n, H, W) uint8 and, per view, the pixel count of ``count_body`` (zeros if None)."""
        views = np.empty((len(yaws), self.height, self.width), dtype=np.uint8)
        counts = np.zeros(len(yaws), dtype=np.int64)
        for i, yaw in enumerate(yaws):
            rgb, seg = self.render(eye, yaw)
            views[i] = np.clip(rgb @ LUMA + 0.5, 0, 255).astype(np.uint8)
            if count_body is not None:
                counts[i] = np.count_nonzero(seg == count_body)
        return views, counts
