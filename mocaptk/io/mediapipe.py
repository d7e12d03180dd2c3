"""Read MediaPipe Pose (BlazePose) landmarks in every layout found in the wild.

Layout ids are those of ``MEDIAPIPE.md``: A0, A1, A2, B1, T1, J1, P0, P1, O1, C1, C2.
The layout is detected from the structure, never from the file name. Frames with no
detection become NaN samples at their own index; nothing is ever shifted.
"""

from __future__ import annotations

import csv
import json
import math
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import FormatError, MocaptkWarning
from ..markers import Markers
from ..resources import load_toml
from .checks import frame_span, integer, number
from .checks import rate as checked_rate

N_LANDMARKS = 33
DEFAULT_FPS = 30.0
EXPECTED = ("a list of 33 landmark dicts (A0), a list of such frames (A1/A2), "
            "{fps, frames} (B1), Tasks results with pose_landmarks (T1), JS results with "
            "landmarks/poseLandmarks (J1), protobuf {landmark: [...]} (P0/P1), OpenPose "
            "people/pose_keypoints_2d (O1), or CSV class,x1,y1,... (C1) / "
            "Pose,Landmark,X,Y,Z,Visibility (C2)")


def landmark_labels() -> tuple[str, ...]:
    """The 33 landmark names, index order."""
    return tuple(load_toml("landmarks/mediapipe_pose33.toml")["labels"])


@dataclass
class _Frames:
    """Landmarks gathered by a layout parser, per space: list of (33, 4) or None."""

    layout: str
    spaces: dict[str, list] = field(default_factory=dict)
    index: list[int] | None = None  # frame numbers, when the layout carries them
    times: list[float] | None = None  # seconds, when the layout carries them
    fps: float | None = None
    unit_note: str = ""


def _coord(v, path) -> float:
    """A landmark coordinate: a JSON number (None or absent: missing)."""
    if v is None:
        return np.nan
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise FormatError(f"a landmark coordinate is a JSON {type(v).__name__}, not a number",
                          path=path)
    return float(v)


def _lm_array(items, path) -> np.ndarray | None:
    """33 landmarks (dicts or [x, y, z(, v)] lists) -> (33, 4) array; None for no detection."""
    if items is None:
        return None
    if isinstance(items, dict) and "landmark" in items:
        items = items["landmark"]
    if not isinstance(items, (list, tuple)):
        raise FormatError(f"a frame's landmarks are a JSON {type(items).__name__}, not a list",
                          path=path)
    if len(items) == 0:
        return None
    if len(items) != N_LANDMARKS:
        raise FormatError(f"a frame has {len(items)} landmarks; MediaPipe Pose has 33", path=path)
    out = np.full((N_LANDMARKS, 4), np.nan)
    for i, lm in enumerate(items):
        if isinstance(lm, dict):
            vals = [lm.get(k) for k in ("x", "y", "z", "visibility")]
        elif isinstance(lm, (list, tuple)):
            vals = list(lm[:4]) + [None] * (4 - len(lm[:4]))
        else:
            raise FormatError(f"a landmark is a JSON {type(lm).__name__}, not an object or a "
                              "list", path=path)
        out[i] = [_coord(v, path) for v in vals]
    return out


def _is_lm_dict(x) -> bool:
    return isinstance(x, dict) and "x" in x and "y" in x


def _is_lm_list(x) -> bool:
    return isinstance(x, list) and len(x) == N_LANDMARKS and (
        _is_lm_dict(x[0]) or (isinstance(x[0], list) and 2 <= len(x[0]) <= 5))


def _first_person(v):
    """Tasks results nest persons: [[33 dicts]]; take the first person, or None (anything
    but a list is left to :func:`_lm_array` to refuse)."""
    if not isinstance(v, list):
        return v
    if len(v) == 0:
        return None
    if _is_lm_dict(v[0]) or (isinstance(v[0], list) and len(v) == N_LANDMARKS
                             and not isinstance(v[0][0], (list, dict))):
        return v
    return v[0]


_TASK_KEYS = {  # layout id -> (image key, world key)
    "T1": ("pose_landmarks", "pose_world_landmarks"),
    "J1": ("landmarks", "worldLandmarks"),
    "J1-legacy": ("poseLandmarks", "poseWorldLandmarks"),
}
_TIME_KEYS = ("timestamp_ms", "timestampMs", "timestamp", "time_ms", "t_ms")


def _task_kind(obj) -> str | None:
    if not isinstance(obj, dict):
        return None
    for kind, (img, world) in _TASK_KEYS.items():
        if img in obj or world in obj:
            return kind
    return None


def _parse_json(obj, path) -> _Frames:
    # A0: one frame, a bare list of 33 dicts
    if isinstance(obj, list) and obj and _is_lm_dict(obj[0]):
        return _Frames("A0", {"auto": [_lm_array(obj, path)]})
    if isinstance(obj, dict):
        if "frames" in obj and isinstance(obj["frames"], list):
            fps = obj.get("fps")
            frames = obj["frames"]
            if all(f is None or _is_lm_list(f) for f in frames):
                return _Frames("B1", {"auto": [_lm_array(f, path) for f in frames]},
                               fps=checked_rate(fps, "fps", path) if fps else None)
            inner = _parse_json(frames, path)
            inner.fps = inner.fps or (checked_rate(fps, "fps", path) if fps else None)
            return inner
        if "landmark" in obj:  # P0, one message
            return _Frames("P0", {"auto": [_lm_array(obj["landmark"], path)]})
        if "people" in obj:
            raise FormatError("an OpenPose-style frame file: read the folder that holds "
                              "all frames (layout O1)", path=path)
        kind = _task_kind(obj)
        if kind:
            return _parse_tasks([obj], kind, path)
        # Tasks results keyed by timestamp: {"0": {...}, "33": {...}}
        if obj and all(_task_kind(v) for v in obj.values()):
            try:
                stamps = [float(k) for k in obj]
            except ValueError:
                stamps = None
            fr = _parse_tasks(list(obj.values()), _task_kind(next(iter(obj.values()))), path)
            if stamps is not None:
                fr.times = [s / 1000.0 for s in stamps]
            return fr
    if isinstance(obj, list) and obj:
        first = next((x for x in obj if x is not None), None)
        if first is None:
            raise FormatError("every frame is null; no landmarks at all", path=path)
        if _is_lm_list(first):  # A1
            return _Frames("A1", {"auto": [_lm_array(f, path) for f in obj]})
        if isinstance(first, dict) and "landmarks" in first and (
                "frame" in first or "frame_index" in first):  # A2
            index = [integer(f.get("frame", f.get("frame_index")) if isinstance(f, dict)
                             else None, "a frame number", path, high=2 ** 31) for f in obj]
            frame_span(min(index), max(index), len(index), "frame numbers", path)
            return _Frames("A2", {"auto": [_lm_array(f["landmarks"], path) for f in obj]},
                           index=index)
        if isinstance(first, dict) and "landmark" in first:  # P0, a list of messages
            return _Frames("P0", {"auto": [_lm_array(f, path) if f else None for f in obj]})
        kind = _task_kind(first)
        if kind:
            return _parse_tasks(obj, kind, path)
    raise FormatError(f"JSON of no known MediaPipe layout; expected {EXPECTED}", path=path)


def _parse_tasks(objs: list, kind: str, path) -> _Frames:
    img_key, world_key = _TASK_KEYS[kind]
    image, world, times = [], [], []
    for i, o in enumerate(objs):
        o = o or {}
        if not isinstance(o, dict):
            raise FormatError(f"frame {i} is a JSON {type(o).__name__}, not a results "
                              "object", path=path)
        image.append(_lm_array(_first_person(o.get(img_key)), path))
        world.append(_lm_array(_first_person(o.get(world_key)), path))
        ts = next((o[k] for k in _TIME_KEYS if k in o), None)
        times.append(None if ts is None else number(ts, "a timestamp", path))
    spaces = {}
    if any(f is not None for f in image):
        spaces["image"] = image
    if any(f is not None for f in world):
        spaces["world"] = world
    if not spaces:
        raise FormatError("no frame has any landmarks", path=path)
    fr = _Frames("J1" if kind.startswith("J1") else "T1", spaces)
    if all(t is not None for t in times) and len(times) > 1:
        fr.times = [t / 1000.0 for t in times]
    return fr


_BLOCK_RE = re.compile(r"(\w+)\s*\{|\}|(\w+)\s*:\s*([-+0-9.eEnaNinf]+)")


def _parse_pbtxt(text: str, path) -> _Frames:
    """Protobuf text: P0 (``landmark {...}`` repeated) or P1 (``landmarks {...}``)."""
    stack: list[str] = []
    groups: dict[str, list] = {}
    current: dict | None = None
    for m in _BLOCK_RE.finditer(re.sub(r"#.*", "", text)):
        if m.group(1):
            stack.append(m.group(1))
            if m.group(1) == "landmark":
                current = {}
        elif m.group(0) == "}":
            if not stack:
                raise FormatError("unbalanced braces in protobuf text", path=path)
            name = stack.pop()
            if name == "landmark" and current is not None:
                owner = stack[-1] if stack else ""
                groups.setdefault(owner, []).append(current)
                current = None
        elif current is not None:
            current[m.group(2)] = float(m.group(3))
    if stack:
        raise FormatError("protobuf text ends inside a block", path=path)
    if not groups:
        raise FormatError(f"protobuf text with no landmark blocks; expected {EXPECTED}", path=path)
    if "" in groups:  # P0: top-level landmark blocks, 33 per message
        lms = groups[""]
        if len(lms) % N_LANDMARKS:
            raise FormatError(f"{len(lms)} landmarks is not a multiple of 33", path=path)
        frames = [_lm_array(lms[i:i + N_LANDMARKS], path) for i in range(0, len(lms), N_LANDMARKS)]
        return _Frames("P0", {"auto": frames})
    spaces = {}
    for owner, space in (("landmarks", "image"), ("world_landmarks", "world")):
        if owner in groups:
            lms = groups[owner]
            spaces[space] = [_lm_array(lms[i:i + N_LANDMARKS], path)
                             for i in range(0, len(lms), N_LANDMARKS)]
    if not spaces:
        raise FormatError(f"protobuf text with unknown blocks {sorted(groups)}", path=path)
    return _Frames("P1", spaces)


def _parse_csv(text: str, path) -> _Frames:
    rows = list(csv.reader(text.splitlines()))
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if r and any(c.strip() for c in r)]
    low = [h.lower() for h in header]
    if len(low) >= 6 and low[1] == "landmark" and low[2:6] == ["x", "y", "z", "visibility"]:
        if len(body) % N_LANDMARKS:
            raise FormatError(f"{len(body)} landmark rows is not a multiple of 33 (layout C2)",
                              path=path)
        vals = np.array([[_num(c) for c in r[2:6]] for r in body], dtype=np.float64)
        names = [r[1].strip() for r in body[:N_LANDMARKS]]
        if names != [f"Landmark_{i}" for i in range(N_LANDMARKS)]:
            raise FormatError("long CSV whose Landmark column is not Landmark_0..32 in order",
                              path=path)
        frames = list(vals.reshape(-1, N_LANDMARKS, 4))
        return _Frames("C2", {"auto": frames})
    if len(low) >= 5 and low[1:5] == ["x1", "y1", "z1", "v1"]:
        # the header's landmark count cannot be trusted; rows carry 33 x 4 values
        frames = []
        for i, r in enumerate(body):
            n = (len(r) - 1) // 4
            if n != N_LANDMARKS:
                raise FormatError(f"row {i + 2} has {n} landmarks, expected 33 (layout C1)",
                                  path=path)
            frames.append(np.array([_num(c) for c in r[1:1 + 4 * n]]).reshape(n, 4))
        return _Frames("C1", {"auto": frames})
    raise FormatError(f"CSV of no known layout; expected {EXPECTED}", path=path)


def _num(cell: str) -> float:
    cell = cell.strip()
    return float(cell) if cell else math.nan


def _parse_openpose_dir(folder: Path) -> _Frames:
    files = sorted(folder.glob("*.json"))
    if not files:
        raise FormatError("folder holds no .json frame files", path=folder)
    index, frames = [], []
    for f in files:
        nums = re.findall(r"\d+", f.stem)
        if not nums:
            raise FormatError("frame file name carries no frame number", path=f)
        index.append(int(nums[-1]))
        text = f.read_text()
        try:  # bare NaN tokens are not strict JSON; Python's json accepts them
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            raise FormatError(f"not JSON: {exc.msg} at line {exc.lineno}", path=f) from None
        people = obj.get("people") if isinstance(obj, dict) else None
        if people is None:
            raise FormatError("no 'people' key (layout O1 expected in this folder)", path=f)
        if not people:
            frames.append(None)
            continue
        kp = np.asarray(people[0].get("pose_keypoints_2d", []), dtype=np.float64)
        if kp.size != 3 * N_LANDMARKS:
            raise FormatError(f"pose_keypoints_2d has {kp.size} values, expected 99", path=f)
        kp = kp.reshape(N_LANDMARKS, 3)
        frames.append(np.column_stack([kp[:, 0], kp[:, 1], np.zeros(N_LANDMARKS), kp[:, 2]]))
    order = np.argsort(index, kind="stable")
    return _Frames("O1", {"pixels": [frames[i] for i in order]},
                   index=[index[i] for i in order], unit_note="pixels, no z")


def _guess_space(frames: list) -> str:
    """World landmarks are hip-centred (hip midpoint at the origin); image ones are not."""
    present = [f for f in frames if f is not None]
    if not present:  # no detection at all: nothing to tell them apart by
        return "world"
    hips = np.array([(f[23, :3] + f[24, :3]) / 2 for f in present[:200]])
    centred = np.nanmedian(np.linalg.norm(hips[:, :2], axis=1)) < 0.05
    return "world" if centred else "image"


_PBTXT_START = re.compile(r"(#[^\n]*\n\s*)*\w+\s*\{")


def looks_like_pbtxt(text: str) -> bool:
    """Protobuf text starts (after comments) with ``name {``."""
    return bool(_PBTXT_START.match(text.lstrip()))


def parse(path: Path) -> _Frames:
    """Detect the layout of a MediaPipe file or folder and gather its frames."""
    if path.is_dir():
        return _parse_openpose_dir(path)
    text = path.read_text(encoding="utf-8-sig", errors="strict")
    s = text.lstrip()
    if not s:
        raise FormatError("file is empty", path=path)
    if s[0] in "[{":
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            raise FormatError(f"not valid JSON: {exc.msg} at line {exc.lineno}", path=path) from None
        return _parse_json(obj, path)
    if looks_like_pbtxt(s):
        return _parse_pbtxt(text, path)
    return _parse_csv(text, path)


def read_mediapipe(path: str | Path, *, space: str | None = None, fps: float | None = None,
                   image_size: tuple[int, int] | None = None, mirror: bool = False) -> Markers:
    """Read MediaPipe Pose landmarks into Markers (33 labelled landmarks).

    Args:
        path: A file, or for the OpenPose-style layout (O1) the folder of frame files.
        space: ``"world"`` (metres, hip-centred) or ``"image"`` (normalised); default
            world when the file has it. The other space, when present, is kept in
            ``other_spaces``.
        fps: Frame rate; files rarely store one. When neither the file nor this gives
            one, 30 fps is assumed and the provenance (and a warning) says so.
        image_size: (width, height) in pixels; image landmarks are then in pixels.
        mirror: Undo a mirrored (selfie) input: swap left and right, flip x.
    """
    path = Path(path)
    fr = parse(path)
    if "auto" in fr.spaces:
        fr.spaces = {_guess_space(fr.spaces["auto"]): fr.spaces.pop("auto")}
    available = sorted(fr.spaces)
    if space is None:
        space = "world" if "world" in fr.spaces else available[0]
    elif space == "image" and "pixels" in fr.spaces:
        space = "pixels"
    if space not in fr.spaces:
        raise FormatError(f"no {space} landmarks in this file (layout {fr.layout}); it has: "
                          f"{', '.join(available)}", path=path)
    notes = []
    if fr.unit_note:
        notes.append(fr.unit_note)
    rate = fps or fr.fps
    if fr.times is not None and rate is None and len(fr.times) > 1 and \
            fr.times[-1] > fr.times[0]:
        # mean interval: robust to timestamps rounded to whole milliseconds
        rate = float((len(fr.times) - 1) / (fr.times[-1] - fr.times[0]))
        notes.append(f"rate {rate:.3f} Hz from the file's timestamps")
    if rate is None:
        rate = DEFAULT_FPS
        msg = f"no frame rate in the file; assumed {DEFAULT_FPS:g} fps (pass --fps)"
        notes.append(msg)
        warnings.warn(f"{path}: {msg}", MocaptkWarning, stacklevel=2)
    elif fps is None and fr.fps is not None:
        notes.append(f"rate {rate:g} Hz from the file")

    def stack(frames: list) -> np.ndarray:
        if fr.index is not None:
            first = min(fr.index)
            arr = np.full((max(fr.index) - first + 1, N_LANDMARKS, 4), np.nan)
            for i, f in zip(fr.index, frames):
                if f is not None:
                    arr[i - first] = f
            return arr
        arr = np.full((len(frames), N_LANDMARKS, 4), np.nan)
        for i, f in enumerate(frames):
            if f is not None:
                arr[i] = f
        return arr

    labels = landmark_labels()
    data = {s: stack(f) for s, f in fr.spaces.items()}
    for s in data:
        if s == "pixels" and fr.layout == "O1":
            bad = data[s][..., 3] <= 0  # OpenPose writes undetected keypoints as 0, 0, 0
            data[s][bad, :3] = np.nan
        if mirror:
            data[s] = _mirror(data[s], labels, s, image_size)
        if s == "image" and image_size is not None:
            w, h = image_size
            data[s][..., 0] *= w
            data[s][..., 1] *= h
    main = data[space]
    T = main.shape[0]
    if fr.times is not None and fr.index is None and len(fr.times) == T:
        time = np.asarray(fr.times) - fr.times[0]
    else:
        time = np.arange(T) / rate
    space_name = "pixels" if (space == "image" and image_size is not None) else space
    other = {s: d[..., :3].copy() for s, d in data.items() if s != space}
    return Markers(
        positions=main[..., :3].copy(),
        labels=labels,
        rate=rate,
        time=time,
        first_frame=(min(fr.index) if fr.index else 0),
        units="m" if space == "world" else "",  # image coordinates: see space
        visibility=main[..., 3].copy(),
        space=space_name,
        other_spaces=other,
        provenance={"source": str(path), "format": "mediapipe", "reader": "mocaptk.mediapipe",
                    "layout": fr.layout, "spaces": available, "notes": notes,
                    "mirrored": bool(mirror)},
    )


def _mirror(arr: np.ndarray, labels: tuple, space: str, image_size) -> np.ndarray:
    swap = list(range(N_LANDMARKS))
    for i, lab in enumerate(labels):
        if lab.startswith("left_"):
            j = labels.index("right_" + lab[5:])
            swap[i], swap[j] = j, i
    out = arr[:, swap].copy()
    if space == "image":
        out[..., 0] = 1.0 - out[..., 0]
    elif space == "pixels":
        out[..., 0] = (image_size[0] if image_size else np.nanmax(out[..., 0])) - out[..., 0]
    else:
        out[..., 0] = -out[..., 0]
    return out
