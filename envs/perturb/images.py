"""Camera perturbations of grey-level views: horizontal motion blur, contrast, brightness and pixel noise."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import uniform_filter1d

from envs.perturb.config import Perturbations

MID_GREY = 127.5


def perturb_views(views: np.ndarray, perturb: Perturbations, rng: np.random.Generator) -> np.ndarray:
    """uint8 views (..., H, W) as the perturbed camera would give them, in the order blur, contrast (about
    mid-grey), brightness, noise, then rounded and clipped to [0, 255]."""
    x = views.astype(np.float32)
    if perturb.image_blur_px > 1:
        x = uniform_filter1d(x, size=perturb.image_blur_px, axis=-1, mode="nearest")
    if perturb.image_contrast != 1.0:
        x = (x - MID_GREY) * perturb.image_contrast + MID_GREY
    if perturb.image_brightness:
        x += perturb.image_brightness
    if perturb.image_noise > 0.0:
        x += perturb.image_noise * rng.standard_normal(x.shape, dtype=np.float32)
    return np.clip(np.rint(x), 0, 255).astype(np.uint8)
