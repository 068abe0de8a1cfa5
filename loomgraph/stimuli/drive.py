"""A synthetic drive: forward ego-motion along a textured road, with an optional object.

Not from the thesis.  The real dashcam clips are few, so collision graphs are also tuned
and tested on this stimulus (issue 16): the camera drives forward along a road between two
roadside walls (hedges, house fronts), so the whole scene expands from the focus of
expansion with real parallax — the near road and walls flow fast, the far end slowly —
while the car yaws, pitches and shakes.  An object (a textured box standing on the road, a
car's back) may approach on a collision course, pass by in the next lane, cross in front,
or recede.

Rendering is a small ray caster written here because no library renders textured planes
under a pinhole camera cheaply: every sub-pixel ray is intersected with the ground plane,
the two walls and the object's front face, and the nearest hit samples a scikit-image
photograph tiled over that surface (metres → texels).  Each frame is rendered at
``supersample``² rays per pixel and averaged, which keeps the far road from flickering.

The contact frame is part of the stimulus: :func:`contact_frame` gives the frame at which
an approaching object reaches the camera (None for the other motions), so a clip made from
this stimulus can be scored with the crash clips' *timely* rule.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from ._params import StimulusParams
from ._render import allocate
from ._textures import TEXTURES, check_texture_name, load_texture

ObjectMotion = Literal["none", "approach", "pass", "cross", "recede"]

_CAMERA_HEIGHT = 1.2      # m above the road
_OBJECT_HEIGHT = 1.5      # m, a car's back
_WALL_HEIGHT = 3.5        # m
_SKY = 215.0              # grey level above the walls


class DriveParams(StimulusParams):
    """Forward driving along a textured road, optionally with an approaching, passing,
    crossing or receding object (not from the thesis; issue 16's synthetic driving clips).

    The camera moves at ``speed`` m/s; ``yaw_rate`` turns it, ``shake`` adds a random
    pitch/yaw jitter (seeded).  With ``object: approach`` a box of ``object_width`` m
    drives towards the camera on its lane and touches the bumper at ``contact`` s; with
    ``pass`` it comes just as fast but in the lane ``lateral_offset`` m to the side; with
    ``cross`` it crosses the road ``cross_distance`` m ahead; with ``recede`` it moves away.
    """

    duration: float = Field(4.0, gt=0, le=600, description="length of the clip, in s")
    speed: float = Field(12.0, ge=0, le=60, description="the camera's forward speed, in m/s")
    yaw_rate: float = Field(0.0, ge=-90, le=90,
                            description="steady turn of the camera, in degrees/s")
    sway: float = Field(1.5, ge=0, le=30,
                        description="amplitude of a slow sinusoidal yaw (steering), degrees")
    shake: float = Field(0.3, ge=0, le=10,
                         description="standard deviation of the per-frame pitch/yaw jitter "
                                     "(road bumps), degrees")
    fov: float = Field(80.0, ge=20, le=150, description="horizontal field of view, degrees")
    road_width: float = Field(7.0, ge=3, le=40, description="distance between the walls, m")
    road_texture: str = Field("gravel", description="photograph tiled over the road")
    road_contrast: float = Field(0.3, ge=0, le=1,
                                 description="contrast of the road texture around its mean "
                                             "(asphalt is smooth: 0.3; 1 = the photograph)")
    wall_texture: str = Field("grass", description="photograph tiled over both walls")
    object: ObjectMotion = Field("none", description="what the object does: none, approach, "
                                                     "pass, cross or recede")
    object_texture: str = Field("chelsea", description="photograph on the object's face")
    object_width: float = Field(1.8, gt=0.1, le=10, description="width of the object, m")
    closing_speed: float = Field(8.0, gt=0, le=60,
                                 description="how fast the object comes closer (approach, "
                                             "pass) or moves away (recede), m/s, on top of "
                                             "the camera's own speed for recede")
    contact: float = Field(3.0, gt=0, le=600,
                           description="approach/pass: time at which the object reaches the "
                                       "camera's bumper, s")
    lateral_offset: float = Field(3.0, ge=0, le=20,
                                  description="pass: sideways distance of the object's "
                                              "centre from the camera's path, m")
    cross_distance: float = Field(15.0, gt=1, le=200,
                                  description="cross: distance ahead at which the object "
                                              "crosses the road, m")
    start_distance: float = Field(4.0, gt=0.5, le=200,
                                  description="recede: initial distance of the object, m")
    supersample: int = Field(2, ge=1, le=8, description="rays per pixel per side")

    @field_validator("road_texture", "wall_texture", "object_texture")
    @classmethod
    def _known_texture(cls, value: str) -> str:
        return check_texture_name(value)

    @model_validator(mode="after")
    def _contact_inside(self):
        if self.object == "approach" and self.contact > self.duration:
            raise ValueError(f"contact ({self.contact:g} s) must fall within the clip "
                             f"(duration {self.duration:g} s)")
        return self


def contact_frame(params: DriveParams, fps: float) -> int | None:
    """The frame at which an approaching object touches the camera, else None."""
    if params.object != "approach":
        return None
    return int(round(params.contact * fps))


_BUMPER = 0.5   # m in front of the camera: where contact happens


def _object_state(p: DriveParams, t: float) -> tuple[float, float] | None:
    """(lateral X, forward distance Z) of the object's face at time t, camera frame."""
    if p.object == "none":
        return None
    if p.object in ("approach", "pass"):
        z = _BUMPER + p.closing_speed * (p.contact - t)
        x = 0.0 if p.object == "approach" else p.lateral_offset
        if p.object == "approach":
            z = max(z, _BUMPER)          # it stays at the bumper after contact
        return x, z
    if p.object == "recede":
        return 0.0, p.start_distance + p.closing_speed * t
    # cross: moves sideways across the road at closing_speed, cross_distance ahead of the
    # camera at the start; the camera gains on it at its own speed
    half = p.road_width / 2
    x = -half - p.object_width + p.closing_speed * t
    return x, max(p.cross_distance - p.speed * t, _BUMPER)


def _texture(name: str) -> np.ndarray:
    image = load_texture(name)
    return np.ascontiguousarray(image[::2, ::2] if max(image.shape) > 1024 else image)


def _sample(tex: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Texels at (u, v) in texel units, tiled with mirrored copies (no seams)."""
    h, w = tex.shape
    iu = np.floor(u).astype(np.int64) % (2 * w)
    iv = np.floor(v).astype(np.int64) % (2 * h)
    iu = np.where(iu >= w, 2 * w - 1 - iu, iu)
    iv = np.where(iv >= h, 2 * h - 1 - iv, iv)
    return tex[iv, iu]


def render_drive(params: DriveParams, *, size, fps, seed):
    height, width = size
    n = max(1, round(params.duration * fps))
    out = allocate(n, height, width)
    s = params.supersample
    focal = (width / 2) / math.tan(math.radians(params.fov) / 2)
    # sub-pixel ray directions in the camera frame (x right, y down, z forward)
    ys = (np.arange(height * s) + 0.5) / s - height / 2
    xs = (np.arange(width * s) + 0.5) / s - width / 2
    px, py = np.meshgrid(xs / focal, ys / focal)
    road, wall, face = (_texture(params.road_texture), _texture(params.wall_texture),
                        _texture(params.object_texture))
    road = (road.mean() + params.road_contrast * (road - road.mean())).astype(np.float32)
    texels_per_m = {"road": 12.0, "wall": 12.0}
    rng = np.random.default_rng(seed)
    jitter = rng.normal(0.0, params.shake, size=(n, 2))
    half = params.road_width / 2
    for t in range(n):
        time = t / fps
        yaw = math.radians(params.yaw_rate * time + params.sway * math.sin(2 * math.pi * time
                                                                          / 3.0) + jitter[t, 0])
        pitch = math.radians(jitter[t, 1])
        # rotate the rays: pitch about x, then yaw about y
        cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
        dy = py * cp + sp
        dz0 = -py * sp + cp
        dx = px * cy + dz0 * sy
        dz = -px * sy + dz0 * cy
        z_cam = params.speed * time
        img = np.full(px.shape, _SKY, np.float32)
        depth = np.full(px.shape, np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            # the road: y = camera height
            tg = np.where(dy > 1e-6, _CAMERA_HEIGHT / dy, np.inf)
            hit = np.isfinite(tg)
            wx, wz = dx * tg, dz * tg + z_cam
            img = np.where(hit, _sample(road, wx * texels_per_m["road"],
                                        wz * texels_per_m["road"]), img)
            # lane markings: white dashes on the centre line, 3 m long every 9 m
            marks = hit & (np.abs(wx + 0.0) < 0.08) & (np.mod(wz, 9.0) < 3.0)
            img = np.where(marks, 235.0, img)
            depth = np.where(hit, tg, depth)
            # the walls: x = ±half, up to the wall height
            for side in (-1.0, 1.0):
                tw = np.where(dx * side > 1e-6, half / (dx * side), np.inf)
                wy = dy * tw
                on = np.isfinite(tw) & (wy > _CAMERA_HEIGHT - _WALL_HEIGHT) & (tw < depth)
                img = np.where(on, _sample(wall, (dz * tw + z_cam) * texels_per_m["wall"],
                                           (wy + 10.0) * texels_per_m["wall"]), img)
                depth = np.where(on, tw, depth)
            state = _object_state(params, time)
            if state is not None:
                ox, oz = state
                to = np.where(dz > 1e-6, oz / dz, np.inf)
                hx, hy = dx * to, dy * to
                on = (np.abs(hx - ox) <= params.object_width / 2) & \
                     (hy >= _CAMERA_HEIGHT - _OBJECT_HEIGHT) & (hy <= _CAMERA_HEIGHT) & \
                     (to < depth)
                fh, fw = face.shape
                u = (hx - ox + params.object_width / 2) / params.object_width * (fw - 1)
                v = (hy - (_CAMERA_HEIGHT - _OBJECT_HEIGHT)) / _OBJECT_HEIGHT * (fh - 1)
                img = np.where(on, _sample(face, u, v), img)
        out[t] = img.reshape(height, s, width, s).mean(axis=(1, 3))
    return out


__all__ = ["DriveParams", "contact_frame", "render_drive", "TEXTURES"]
