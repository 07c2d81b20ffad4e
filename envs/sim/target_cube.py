"""The search target: a Rubik's-cube-like box, every face a 3 × 3 grid of coloured stickers on black.

PyBullet's box shape maps a texture across faces in pieces, so the cube is a small mesh whose every face spans
the whole texture. The texture is generated here (no asset to ship) and written once, as an uncompressed TGA
(a format PyBullet's image loader reads), to the temporary directory; writes are atomic, so concurrent envs are safe.
"""

from __future__ import annotations

import os
import struct
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pybullet as p

STICKER_COLOURS = np.array(
    [(200, 20, 30), (0, 150, 70), (20, 60, 200), (250, 215, 0), (255, 120, 0), (245, 245, 245)], dtype=np.uint8
)
# A fixed scramble: colour index per sticker, row by row.
SCRAMBLE = (0, 3, 5, 2, 1, 4, 5, 0, 2)
TEXTURE_SIZE = 96
TEXTURE_VERSION = 1

# Per face: outward normal and its two in-plane axes (u, v), chosen so (u × v) = normal (counter-clockwise).
_FACES = (
    ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    ((-1, 0, 0), (0, -1, 0), (0, 0, 1)),
    ((0, 1, 0), (-1, 0, 0), (0, 0, 1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
)


def sticker_texture(size: int = TEXTURE_SIZE) -> np.ndarray:
    """(size, size, 3) uint8: 3 × 3 stickers separated by black borders of about 1/16 of the face."""
    img = np.zeros((size, size, 3), dtype=np.uint8)
    cell, border = size // 3, max(1, size // 32)
    for k, colour in enumerate(SCRAMBLE):
        r, c = divmod(k, 3)
        img[r * cell + border:(r + 1) * cell - border, c * cell + border:(c + 1) * cell - border] = (
            STICKER_COLOURS[colour]
        )
    return img


def texture_file() -> Path:
    """Path of the sticker texture as a TGA file, written on first use."""
    path = Path(tempfile.gettempdir()) / f"nrnh_rubik_v{TEXTURE_VERSION}_{TEXTURE_SIZE}.tga"
    if path.is_file():
        return path
    img = sticker_texture()
    h, w, _ = img.shape
    # Uncompressed true-colour TGA, origin at the top left (descriptor bit 5), pixels stored as BGR.
    header = struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, w, h, 24, 0x20)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tga")
    with os.fdopen(fd, "wb") as fh:
        fh.write(header + img[:, :, ::-1].tobytes())
    os.replace(tmp, path)
    return path


def _cube_mesh(half: float) -> tuple[list, list, list, list]:
    vertices, normals, uvs, indices = [], [], [], []
    corners = ((-1, -1, 0.0, 1.0), (1, -1, 1.0, 1.0), (1, 1, 1.0, 0.0), (-1, 1, 0.0, 0.0))
    for normal, u, v in _FACES:
        base = len(vertices)
        for su, sv, tu, tv in corners:
            vertices.append([half * (normal[i] + su * u[i] + sv * v[i]) for i in range(3)])
            normals.append(list(normal))
            uvs.append([tu, tv])
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return vertices, normals, uvs, indices


def create_target_cube(client: int, size: float, position: Sequence[float] = (0.0, 0.0, -50.0)) -> int:
    """A static cube of edge ``size`` (m) with the sticker texture; it blocks rays and contacts like a block."""
    half = size / 2.0
    vertices, normals, uvs, indices = _cube_mesh(half)
    visual = p.createVisualShape(
        p.GEOM_MESH, vertices=vertices, indices=indices, uvs=uvs, normals=normals, physicsClientId=client
    )
    collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=(half, half, half), physicsClientId=client)
    body = p.createMultiBody(
        baseMass=0.0, baseCollisionShapeIndex=collision, baseVisualShapeIndex=visual, basePosition=position,
        physicsClientId=client,
    )
    texture = p.loadTexture(str(texture_file()), physicsClientId=client)
    p.changeVisualShape(body, -1, textureUniqueId=texture, rgbaColor=(1, 1, 1, 1), physicsClientId=client)
    return body
