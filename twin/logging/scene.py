"""The 3D view: a `foxglove.SceneUpdate` of the model's geometry, and per-cycle frame transforms.

Each published body is a frame (`world` → body, the body's world pose from `MjData.xpos/xquat`);
its geoms form one frame-locked entity in that frame, so the scene is sent once and moves with the
transforms. Geoms of bodies that are not published are drawn in the nearest published ancestor's
frame (or `world`) with their pose at `start`.
"""

from __future__ import annotations

import operator
import struct

import mujoco
import numpy as np

from twin.logging.cdr import ENCAPSULATION, SEPARATOR

WORLD_FRAME = "world"
_VISIBLE_GROUPS = 3  # MuJoCo shows geom groups 0-2 by default
_DEFAULT_RGBA = (0.5, 0.5, 0.5, 1.0)
_INFINITE_PLANE_HALF_SIZE = 5.0
_PLANE_THICKNESS = 0.001


def body_name(model: mujoco.MjModel, body: int) -> str:
    return WORLD_FRAME if body == 0 else (model.body(body).name or f"body{body}")


def moving_bodies(model: mujoco.MjModel) -> list[int]:
    """Bodies that move relative to the world (they or an ancestor have a joint, or mocap)."""
    moving = [False] * model.nbody
    for body in range(1, model.nbody):
        parent = model.body_parentid[body]
        moving[body] = model.body_jntnum[body] > 0 or model.body_mocapid[body] >= 0 or moving[parent]
    return [body for body in range(model.nbody) if moving[body]]


def frame_bodies(model: mujoco.MjModel, names: tuple[str, ...]) -> list[int]:
    """Body ids to publish: the given names, or every moving body when none are given."""
    if not names:
        return moving_bodies(model)
    ids = []
    for name in names:
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            raise ValueError(f"RunInfo.body_names: the model has no body {name!r}")
        ids.append(body)
    return ids


def _vec3(v) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _pose(pos, quat_wxyz) -> dict:
    w, x, y, z = (float(q) for q in quat_wxyz)
    return {"position": _vec3(pos), "orientation": {"x": x, "y": y, "z": z, "w": w}}


def _offset(pos, quat_wxyz, local) -> np.ndarray:
    rotated = np.zeros(3)
    mujoco.mju_rotVecQuat(rotated, np.asarray(local, dtype=float), np.asarray(quat_wxyz, dtype=float))
    return np.asarray(pos) + rotated


def _color(model: mujoco.MjModel, geom: int) -> dict[str, float]:
    rgba = model.geom_rgba[geom]
    material = model.geom_matid[geom]
    if material >= 0 and tuple(float(c) for c in rgba) == _DEFAULT_RGBA:
        rgba = model.mat_rgba[material]
    return dict(zip("rgba", (float(c) for c in rgba)))


def _geom_pose(model, data, geom, frame_body) -> tuple[np.ndarray, np.ndarray]:
    """Pose of a geom in the frame of `frame_body` (its own body: the model's local pose)."""
    if model.geom_bodyid[geom] == frame_body:
        return model.geom_pos[geom].copy(), model.geom_quat[geom].copy()
    world_quat = np.zeros(4)
    mujoco.mju_mat2Quat(world_quat, data.geom_xmat[geom])
    if frame_body == 0:
        return data.geom_xpos[geom].copy(), world_quat
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, data.xquat[frame_body])
    pos = np.zeros(3)
    mujoco.mju_rotVecQuat(pos, data.geom_xpos[geom] - data.xpos[frame_body], inverse)
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, inverse, world_quat)
    return pos, quat


def _add_primitives(entity: dict, model: mujoco.MjModel, geom: int, pos, quat) -> None:
    kind = mujoco.mjtGeom(model.geom_type[geom])
    size = model.geom_size[geom]
    color = _color(model, geom)
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        entity["cubes"].append({"pose": _pose(pos, quat), "size": _vec3(2 * size), "color": color})
    elif kind in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_ELLIPSOID):
        radii = size if kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID else (size[0],) * 3
        entity["spheres"].append({"pose": _pose(pos, quat), "size": _vec3(2 * np.asarray(radii)), "color": color})
    elif kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
        radius, half_length = size[0], size[1]
        entity["cylinders"].append(
            {
                "pose": _pose(pos, quat),
                "size": _vec3((2 * radius, 2 * radius, 2 * half_length)),
                "bottom_scale": 1.0,
                "top_scale": 1.0,
                "color": color,
            }
        )
        if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            for sign in (1.0, -1.0):
                cap = _offset(pos, quat, (0.0, 0.0, sign * half_length))
                entity["spheres"].append({"pose": _pose(cap, quat), "size": _vec3((2 * radius,) * 3), "color": color})
    elif kind == mujoco.mjtGeom.mjGEOM_PLANE:
        half = [s if s > 0 else _INFINITE_PLANE_HALF_SIZE for s in size[:2]]
        entity["cubes"].append(
            {"pose": _pose(pos, quat), "size": _vec3((2 * half[0], 2 * half[1], _PLANE_THICKNESS)), "color": color}
        )
    elif kind == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[geom]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        face_start, face_count = model.mesh_faceadr[mesh], model.mesh_facenum[mesh]
        entity["triangles"].append(
            {
                "pose": _pose(pos, quat),
                "points": [_vec3(v) for v in model.mesh_vert[start : start + count]],
                "color": color,
                "colors": [],
                "indices": [int(i) for i in model.mesh_face[face_start : face_start + face_count].ravel()],
            }
        )
    # height fields and SDFs are not drawn


def scene_update(model: mujoco.MjModel, data: mujoco.MjData, frames: list[int], stamp: dict[str, int]) -> dict:
    """The model's visible geoms as one frame-locked entity per frame (JSON `foxglove.SceneUpdate`)."""
    published = set(frames)
    entities: dict[int, dict] = {}
    for geom in range(model.ngeom):
        if model.geom_group[geom] >= _VISIBLE_GROUPS or model.geom_rgba[geom][3] == 0:
            continue
        frame_body = int(model.geom_bodyid[geom])
        while frame_body != 0 and frame_body not in published:
            frame_body = int(model.body_parentid[frame_body])
        if frame_body not in entities:
            name = body_name(model, frame_body)
            entities[frame_body] = {
                "timestamp": stamp,
                "frame_id": name,
                "id": f"geoms/{name}",
                "lifetime": {"sec": 0, "nsec": 0},
                "frame_locked": True,
                "metadata": [],
                "arrows": [],
                "cubes": [],
                "spheres": [],
                "cylinders": [],
                "lines": [],
                "triangles": [],
                "texts": [],
                "models": [],
            }
        pos, quat = _geom_pose(model, data, geom, frame_body)
        _add_primitives(entities[frame_body], model, geom, pos, quat)
    return {"deletions": [], "entities": list(entities.values())}


FRAME_TRANSFORMS_SCHEMA_NAME = "foxglove_msgs/msg/FrameTransforms"
FRAME_TRANSFORMS_DEFINITION = f"""foxglove_msgs/FrameTransform[] transforms
{SEPARATOR}
MSG: foxglove_msgs/FrameTransform
builtin_interfaces/Time timestamp
string parent_frame_id
string child_frame_id
geometry_msgs/Vector3 translation
geometry_msgs/Quaternion rotation
{SEPARATOR}
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
{SEPARATOR}
MSG: geometry_msgs/Vector3
float64 x
float64 y
float64 z
{SEPARATOR}
MSG: geometry_msgs/Quaternion
float64 x
float64 y
float64 z
float64 w
"""


class FrameTransformsMessage:
    """CDR `foxglove_msgs/msg/FrameTransforms` for a fixed list of frames (world → body)."""

    def __init__(self, frames: list[str]):
        self.frames = tuple(frames)
        fmt, offset = ["<4sI"], 4
        self.strings = []  # per frame: (length, bytes) of the parent and the child frame id
        self._pose_offsets = []  # byte offset (in the message) of each frame's 7 doubles
        self._stamp_offsets = []  # byte offset of each frame's stamp (int32 sec, uint32 nsec)

        def pad(alignment: int) -> None:
            nonlocal offset
            gap = -offset % alignment
            if gap:
                fmt.append(f"{gap}x")
                offset += gap

        for frame in self.frames:
            pad(4)
            self._stamp_offsets.append(len(ENCAPSULATION) + offset)
            fmt.append("iI")
            offset += 8
            constants = []
            for text in (WORLD_FRAME, frame):
                pad(4)
                encoded = text.encode()
                fmt.append(f"I{len(encoded) + 1}s")
                offset += 4 + len(encoded) + 1
                constants += [len(encoded) + 1, encoded]
            pad(8)
            fmt.append("7d")
            self._pose_offsets.append(len(ENCAPSULATION) + offset)
            offset += 56
            self.strings.append(tuple(constants))
        self.struct = struct.Struct("".join(fmt))

    def variable_fields(self) -> np.dtype:
        """What changes from message to message, as a dtype over the whole message: each frame's
        stamp (`sec{n}`, `nsec{n}`) and pose (`pose{n}`: x, y, z, qx, qy, qz, qw)."""
        names, formats, offsets = [], [], []
        for n, (stamp, pose) in enumerate(zip(self._stamp_offsets, self._pose_offsets)):
            names += [f"sec{n}", f"nsec{n}", f"pose{n}"]
            formats += ["<i4", "<u4", ("<f8", (7,))]
            offsets += [stamp, stamp + 4, pose]
        return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": self.struct.size})

    def decode(self, payloads: list[bytes]) -> np.ndarray:
        """Poses of all messages: shape (messages, frames, 7)."""
        size = self.struct.size
        for index, payload in enumerate(payloads):
            if len(payload) != size or payload[:4] != ENCAPSULATION:
                raise ValueError(f"{FRAME_TRANSFORMS_SCHEMA_NAME}: message {index} does not match the frames")
        raw = np.frombuffer(b"".join(payloads), dtype=np.uint8).reshape(len(payloads), size)
        return np.stack(
            [raw[:, o : o + 56].copy().view("<f8") for o in self._pose_offsets], axis=1
        ).reshape(len(payloads), len(self.frames), 7)


class TransformPacker:
    """One `FrameTransformsMessage` per call from the world poses of the published bodies in
    `MjData.xpos/xquat` (MuJoCo's quaternions are w, x, y, z; the message's x, y, z, w).

    The struct's arguments are gathered by one precomputed `itemgetter` from a flat list of the
    stamp, the constant strings and every body's pose: no per-frame Python work per cycle."""

    def __init__(self, message: FrameTransformsMessage, bodies: list[int], nbody: int):
        constants = [c for frame in message.strings for c in frame]
        head = 2 + len(constants)  # sec, nsec, then the constants
        xquat = head + 3 * nbody
        order = []
        for n, body in enumerate(bodies):
            c = 2 + 4 * n
            order += [0, 1, c, c + 1, c + 2, c + 3]
            order += [head + 3 * body + k for k in range(3)]
            order += [xquat + 4 * body + k for k in (1, 2, 3, 0)]
        self._constants = constants
        self._gather = operator.itemgetter(*order) if order else (lambda values: ())
        self._pack = message.struct.pack
        self._header = (ENCAPSULATION, len(bodies))
        self._data = None

    def __call__(self, stamp_ns: int, data: mujoco.MjData) -> bytes:
        if data is not self._data:  # MjData arrays are views: fetch them once per MjData
            self._data, self._xpos, self._xquat = data, data.xpos.reshape(-1), data.xquat.reshape(-1)
        sec, nsec = divmod(stamp_ns, 1_000_000_000)
        values = [sec, nsec, *self._constants]
        values += self._xpos.tolist()
        values += self._xquat.tolist()
        return self._pack(*self._header, *self._gather(values))


class TransformBatchPacker:
    """The `FrameTransformsMessage`s of many cycles at once from their stamps and MjData poses
    (the same bytes as `TransformPacker` gives cycle by cycle): a template with the constant
    strings, then the stamps and poses written in as columns."""

    def __init__(self, message: FrameTransformsMessage, bodies: list[int]):
        constants = [c for frame in message.strings for c in frame]
        values = [v for n in range(len(bodies)) for v in (0, 0, *constants[4 * n: 4 * n + 4], *(0.0,) * 7)]
        self._template = np.frombuffer(message.struct.pack(ENCAPSULATION, len(bodies), *values), np.uint8)
        self._fields = message.variable_fields()
        self._bodies = list(bodies)

    def __call__(self, stamps_ns: np.ndarray, xpos: np.ndarray, xquat: np.ndarray) -> np.ndarray:
        """(messages, size) bytes for stamps [ns] and `MjData.xpos/xquat` rows (messages, nbody, 3|4)."""
        raw = np.tile(self._template, (len(stamps_ns), 1))
        messages = raw.view(self._fields)[:, 0]
        sec, nsec = np.divmod(stamps_ns, 1_000_000_000)
        for n, body in enumerate(self._bodies):
            messages[f"sec{n}"] = sec
            messages[f"nsec{n}"] = nsec
            pose = messages[f"pose{n}"]
            pose[:, :3] = xpos[:, body]
            pose[:, 3:] = xquat[:, body][:, [1, 2, 3, 0]]
        return raw
