"""Low-level C3D decoding: header, parameter section and the frame block, in numpy.

Why not ezc3d alone: ezc3d (the reference, used for writing and checked against this
decoder on every real file in the tests) decodes the point block value by value, about
70x slower than numpy on a 60,000-frame file, and refuses files written by SGI/MIPS
(big-endian) processors. The C3D layout itself is simple and fixed:

* header: 256 16-bit words; word 1 holds the parameter block number and 0x50;
* parameter section: 4 bytes (processor type in byte 4: 84 Intel, 85 DEC, 86 MIPS),
  then groups and parameters chained by byte offsets;
* data: per frame, 4 values per point (X, Y, Z, and a word whose low byte is the
  residual and whose sign says "invalid"), then the analog samples; int16 scaled by
  POINT:SCALE, or float32 when POINT:SCALE is negative. DEC floats are VAX F-floats.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import FormatError, MocaptkWarning

INTEL, DEC, MIPS = 84, 85, 86
_PROCESSORS = {INTEL: "Intel", DEC: "DEC", MIPS: "SGI/MIPS"}


@dataclass
class Param:
    """One C3D parameter: its type code (-1 char, 1 byte, 2 int16, 4 float), dims, value."""

    type: int
    dims: tuple[int, ...]
    value: object
    description: str = ""


@dataclass
class C3DLayout:
    """What the header and parameter section say about a file's data block."""

    processor: int
    parameters: dict[str, dict[str, Param]]
    header_first_frame: int
    header_last_frame: int
    header_scale: float
    header_rate: float
    data_start: int
    n_points: int
    n_analog_per_frame: int
    notes: list[str] = field(default_factory=list)
    source: str = ""

    @property
    def processor_name(self) -> str:
        """Human name of the processor type that wrote the file."""
        return _PROCESSORS.get(self.processor, str(self.processor))

    @property
    def point_scale(self) -> float:
        """POINT:SCALE (the header's copy when absent); negative means float storage."""
        return as_float(self.get("POINT", "SCALE"), self.header_scale)

    def get(self, group: str, name: str, default=None):
        """Value of GROUP:NAME, or ``default`` when absent."""
        p = self.parameters.get(group, {}).get(name)
        return default if p is None else p.value


def _dec_to_ieee(raw: np.ndarray) -> np.ndarray:
    """VAX F-floats (stored as two little-endian 16-bit words) to IEEE float32."""
    b = raw.view(np.uint8).reshape(-1, 4)[:, [2, 3, 0, 1]]
    return (np.ascontiguousarray(b).view("<f4").reshape(raw.shape) / 4.0).astype(np.float32)


class _Decoder:
    def __init__(self, processor: int) -> None:
        self.processor = processor
        self.endian = ">" if processor == MIPS else "<"

    def ints(self, buf: bytes, dtype: str) -> np.ndarray:
        return np.frombuffer(buf, dtype=self.endian + dtype)

    def floats(self, buf: bytes) -> np.ndarray:
        if self.processor == DEC:
            return _dec_to_ieee(np.frombuffer(buf, dtype="<u4").copy())
        return np.frombuffer(buf, dtype=self.endian + "f4")


def _parse_parameters(data: bytes, start: int, dec: _Decoder, path) -> dict:
    groups: dict[int, str] = {}
    params_by_gid: dict[int, dict[str, Param]] = {}
    pos = start + 4
    end = len(data)
    while pos + 2 <= end:
        name_len = data[pos] if data[pos] < 128 else data[pos] - 256
        gid = data[pos + 1] if data[pos + 1] < 128 else data[pos + 1] - 256
        n = abs(name_len)
        if n == 0 or gid == 0:
            break
        name = data[pos + 2 : pos + 2 + n].decode("latin-1").upper()
        p = pos + 2 + n
        if p + 2 > end:
            raise FormatError("parameter section is truncated", path=path)
        offset = int(dec.ints(data[p : p + 2], "i2")[0])
        next_pos = p + offset
        p += 2
        if p + (1 if gid < 0 else 2) > end:
            raise FormatError("parameter section is truncated", path=path)
        if gid < 0:
            dlen = data[p]
            groups[-gid] = name
            params_by_gid.setdefault(-gid, {})
        else:
            ptype = data[p] if data[p] < 128 else data[p] - 256
            ndim = data[p + 1]
            dims = tuple(data[p + 2 : p + 2 + ndim])
            p += 2 + ndim
            count = int(np.prod(dims)) if ndim else 1
            size = abs(ptype) * count
            if p + size > end or ptype not in (-1, 1, 2, 4):
                raise FormatError(f"parameter {name} is corrupted", path=path)
            raw = data[p : p + size]
            p += size
            value = _param_value(ptype, dims, raw, dec)
            dlen = data[p] if p < end else 0
            desc = data[p + 1 : p + 1 + dlen].decode("latin-1", "replace").strip()
            params_by_gid.setdefault(gid, {})[name] = Param(ptype, dims, value, desc)
        if offset == 0:
            pos = p
            break
        if next_pos <= pos:
            raise FormatError("parameter section is corrupted (bad offset)", path=path)
        pos = next_pos
    # the section's declared length (byte 3 of its header, in 512-byte blocks): records
    # left in it after the chain ended, naming parameters the chain did not reach, mean
    # a broken chain dropped them (writers also leave stale copies of the ones it has)
    section_end = min(end, start + 512 * max(data[start + 2], 1))
    out = {groups.get(g, f"GROUP{g}"): ps for g, ps in params_by_gid.items()}
    known = set(groups.values()) | {n for ps in params_by_gid.values() for n in ps}
    lost = sorted(_record_names(data[min(pos + 2, section_end):section_end]) - known)
    if lost:
        note = (f"the parameter chain ends at byte {pos - start} of its "
                f"{section_end - start}-byte section, before {', '.join(lost[:6])}: a broken "
                "chain; those parameters are not read")
        warnings.warn(f"{path}: {note}", MocaptkWarning, stacklevel=4)
    return out


_NAME = set(b"ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


def _record_names(rest: bytes) -> set[str]:
    """Names of what look like parameter records (length, group id, an upper-case name
    of at least 3 characters) in ``rest``."""
    names = set()
    for i in range(len(rest) - 4):
        n, gid = rest[i], rest[i + 1]
        if 3 <= n <= 32 and gid not in (0, 128) and (gid < 64 or gid > 192):
            name = rest[i + 2:i + 2 + n]
            if len(name) == n and all(c in _NAME for c in name):
                names.add(name.decode())
    return names


def _param_value(ptype: int, dims: tuple, raw: bytes, dec: _Decoder):
    if ptype == -1:
        if len(dims) <= 1:
            return raw.decode("latin-1").rstrip(" \x00")
        width = dims[0]
        if width == 0:  # no characters: no strings, however many the other dims count
            return []
        count = int(np.prod(dims[1:]))
        return [raw[i * width : (i + 1) * width].decode("latin-1").rstrip(" \x00")
                for i in range(count)]
    if ptype == 1:
        arr = np.frombuffer(raw, dtype=np.int8)
    elif ptype == 2:
        arr = dec.ints(raw, "i2")
    else:
        arr = dec.floats(raw)
    if len(dims) > 1:
        arr = arr.reshape(dims[::-1])
    return arr.copy()


def read_layout(data: bytes, path) -> C3DLayout:
    """Decode the header and parameter section of a C3D file held in ``data``."""
    if len(data) < 512:
        raise FormatError("too short to be a C3D file (no 512-byte header)", path=path)
    if data[1] != 0x50:
        raise FormatError("not a C3D file (byte 2 of the header is not 0x50)", path=path)
    pblock = data[0]
    pstart = (pblock - 1) * 512
    if pblock < 2 or pstart + 4 > len(data):
        raise FormatError("C3D header points to a missing parameter section", path=path)
    processor = data[pstart + 3]
    if processor not in _PROCESSORS:
        raise FormatError(f"unknown C3D processor type {processor}", path=path)
    dec = _Decoder(processor)
    words = dec.ints(data[:24], "u2")
    scale = float(dec.floats(data[12:16])[0])
    rate = float(dec.floats(data[20:24])[0])
    params = _parse_parameters(data, pstart, dec, path)
    return C3DLayout(
        processor=processor,
        parameters=params,
        header_first_frame=int(words[3]),
        header_last_frame=int(words[4]),
        header_scale=scale,
        header_rate=rate,
        data_start=int(words[8]),
        n_points=int(words[1]),
        n_analog_per_frame=int(words[2]),
        source=str(path),
    )


def _warn(layout: C3DLayout, note: str) -> None:
    layout.notes.append(note)
    warnings.warn(f"{layout.source}: {note}", MocaptkWarning, stacklevel=4)


def _fits(data_len: int, start_block: int, n_points: int, n_analog: int, width: int,
          frames: int) -> bool:
    """Whether ``frames`` frames of that layout end within a block of the file's end."""
    per = (4 * n_points + n_analog) * width
    end = (start_block - 1) * 512 + per * frames
    return start_block >= 2 and per > 0 and data_len - 512 < end <= data_len


def _pick(layout: C3DLayout, data_len: int, width: int, frames: int, path, what: str,
          header, name: str, value, **alternative) -> bool:
    """Whether to take the parameter ``name`` = ``value`` over the header's ``what`` =
    ``header``: the one whose data block fits the file's length (``alternative``: the
    layout fields that reading changes), with a warning naming both; neither fitting
    refuses the file."""
    fit = {"data_start": layout.data_start, "n_points": layout.n_points}
    by_header = _fits(data_len, fit["data_start"], fit["n_points"], layout.n_analog_per_frame,
                      width, frames)
    fit.update(alternative)
    by_param = _fits(data_len, fit["data_start"], fit["n_points"], layout.n_analog_per_frame,
                     width, frames)
    if by_param and not by_header:
        _warn(layout, f"the header's {what} {header} disagrees with {name} = {value}; the "
                      f"data block fits {value}: read that")
        return True
    if by_header:
        _warn(layout, f"{name} = {value} disagrees with the header's {what} {header}; the "
                      "data block fits the header's: read that")
        return False
    raise FormatError(f"the header's {what} {header} and {name} = {value} disagree, and "
                      "the data block fits neither", path=path)


def validate(layout: C3DLayout, data_len: int, path) -> None:
    """Cross-check what the header says against the parameters, in place: where the two
    disagree, the reading whose data block fits the file's length is taken, with a
    warning naming both values; where neither does, or a number is absurd, the file is
    refused. Never plausible-looking garbage."""
    scale = layout.point_scale
    if not np.isfinite(scale) or scale == 0:
        raise FormatError(f"POINT:SCALE is {scale}: no coordinate can be decoded", path=path)
    rate = as_float(layout.get("POINT", "RATE"), layout.header_rate) or layout.header_rate
    if not np.isfinite(rate) or not 1e-3 <= rate <= 1e6:
        raise FormatError(f"frame rate {rate:g} Hz is not a capture rate (a swapped "
                          "processor byte, or a corrupt header)", path=path)
    width = 4 if scale < 0 else 2
    frames = max(layout.header_last_frame - layout.header_first_frame + 1, 1)
    pf = layout.get("POINT", "FRAMES")
    if pf is not None:
        n_pf = as_int(pf) & 0xFFFF
        if layout.header_last_frame < 65535 and n_pf and n_pf != frames:
            _warn(layout, f"the header's frames {layout.header_first_frame}-"
                          f"{layout.header_last_frame} ({frames}) disagree with POINT:FRAMES "
                          f"= {n_pf}")
            frames = min(frames, n_pf) if min(frames, n_pf) > 0 else max(frames, n_pf)
    used = layout.get("POINT", "USED")
    if used is not None and as_int(used) != layout.n_points:
        n_used = as_int(used)
        if _pick(layout, data_len, width, frames, path, "point count", layout.n_points,
                 "POINT:USED", n_used, n_points=n_used):
            layout.n_points = n_used
    ds = layout.get("POINT", "DATA_START")
    if ds is not None and (as_int(ds) & 0xFFFF) != layout.data_start:
        n_ds = as_int(ds) & 0xFFFF
        if _pick(layout, data_len, width, frames, path, "data start block", layout.data_start,
                 "POINT:DATA_START", n_ds, data_start=n_ds):
            layout.data_start = n_ds
    an_used = layout.get("ANALOG", "USED")
    an_rate = as_float(layout.get("ANALOG", "RATE"), 0.0)
    if an_used is not None and an_rate > 0 and layout.n_analog_per_frame:
        expect = as_int(an_used) * int(round(an_rate / rate))
        if expect and expect != layout.n_analog_per_frame:
            _warn(layout, f"the header's {layout.n_analog_per_frame} analog samples per frame "
                          f"disagree with ANALOG:USED x ANALOG:RATE / POINT:RATE = {expect}")
    if layout.data_start < 2 or (layout.data_start - 1) * 512 >= data_len:
        raise FormatError(f"the data block starts at block {layout.data_start}, past the "
                          "file's end", path=path)
    if "LABELS" not in layout.parameters.get("POINT", {}) and layout.n_points:
        _warn(layout, "POINT:LABELS is missing: the parameter section may end early "
                      "(a broken chain); markers are named by number")


def _first(v, default, kind):
    """A parameter's value (a scalar or its first element) as ``kind``; ``default`` when
    absent or empty."""
    if v is None:
        return default
    a = np.atleast_1d(v)
    return kind(a[0]) if a.size else default


def as_int(v, default: int = 0) -> int:
    """A parameter's value as an int (:func:`_first`)."""
    return _first(v, default, int)


def as_float(v, default: float = 0.0) -> float:
    """A parameter's value as a float (:func:`_first`)."""
    return _first(v, default, float)


def frame_count(layout: C3DLayout, available: int) -> tuple[int, int]:
    """(first frame, number of frames), from header, TRIAL and POINT:FRAMES, capped by data.

    The header's 16-bit frame numbers overflow past 65535 frames; Vicon and Qualisys
    then store the true range in TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD (two 16-bit
    halves) or POINT:LONG_FRAMES. A header that promises more frames than the file holds
    is capped at the frames present, with a note.
    """
    first = layout.header_first_frame
    n = layout.header_last_frame - layout.header_first_frame + 1
    trial = layout.parameters.get("TRIAL", {})
    if "ACTUAL_START_FIELD" in trial and "ACTUAL_END_FIELD" in trial:
        s = np.atleast_1d(trial["ACTUAL_START_FIELD"].value).astype(np.int64) & 0xFFFF
        e = np.atleast_1d(trial["ACTUAL_END_FIELD"].value).astype(np.int64) & 0xFFFF
        if s.size >= 2 and e.size >= 2:
            first_t, last_t = int(s[0] + (s[1] << 16)), int(e[0] + (e[1] << 16))
            if last_t - first_t + 1 > n:
                first, n = first_t, last_t - first_t + 1
    long_frames = layout.get("POINT", "LONG_FRAMES")
    if long_frames is not None:
        lf = as_float(long_frames)
        if np.isfinite(lf) and lf > n:
            n = int(min(round(lf), 2 ** 40))
    pf = layout.get("POINT", "FRAMES")
    if pf is not None:
        pf = as_int(pf) & 0xFFFF
        if pf > n:
            n = pf
    if n > available:
        note = f"header declares {n} frames but the file holds {available}; read {available}"
        layout.notes.append(note)
        warnings.warn(f"{layout.source}: {note}", MocaptkWarning, stacklevel=3)
        n = available
    return first, max(n, 0)


@dataclass
class FrameBlock:
    """Decoded frame block: raw point values in file units, residual words, analog."""

    xyz: np.ndarray  # (T, M, 3) float64, file units, invalid -> NaN
    residual: np.ndarray  # (T, M) float64, file units, NaN where invalid
    camera_mask: np.ndarray  # (T, M) uint8
    analog: np.ndarray  # (T * samples_per_frame, C) raw analog values (float64)


def decode_frames(data: bytes, layout: C3DLayout, n_frames: int, path) -> FrameBlock:
    """Decode ``n_frames`` frames of points and analog samples with numpy."""
    scale = layout.point_scale
    is_float = scale < 0
    n_pts = layout.n_points
    n_an = layout.n_analog_per_frame
    dec = _Decoder(layout.processor)
    width = 4 if is_float else 2
    per_frame = (4 * n_pts + n_an) * width
    start = (layout.data_start - 1) * 512
    block = data[start : start + per_frame * n_frames]
    if len(block) < per_frame * n_frames:
        n_frames = len(block) // per_frame
        block = block[: per_frame * n_frames]
    raw = dec.floats(block) if is_float else dec.ints(block, "i2")
    frames = raw.reshape(n_frames, 4 * n_pts + n_an)
    pts = frames[:, : 4 * n_pts].reshape(n_frames, n_pts, 4)
    word4 = pts[:, :, 3]
    if is_float:  # the 4th word holds the integer residual word as a float
        w = np.nan_to_num(word4, nan=-1.0, posinf=-1.0, neginf=-1.0).astype(np.int32)
    else:
        w = word4.astype(np.int32)
    xyz = pts[:, :, :3].astype(np.float64)  # the one copy of the point data
    if not is_float:
        xyz *= abs(scale)
    invalid = w < 0
    residual = (w & 0xFF).astype(np.float64)
    residual *= abs(scale)
    camera = ((w >> 8) & 0x7F).astype(np.uint8)
    np.copyto(xyz, np.nan, where=invalid[..., None])
    residual[invalid] = np.nan
    analog = frames[:, 4 * n_pts :].reshape(-1).astype(np.float64) if n_an else np.empty(0)
    return FrameBlock(xyz=xyz, residual=residual, camera_mask=camera, analog=analog)


def available_frames(data: bytes, layout: C3DLayout) -> int:
    """How many whole frames the file's data block actually holds."""
    width = 4 if layout.point_scale < 0 else 2
    per_frame = (4 * layout.n_points + layout.n_analog_per_frame) * width
    start = (layout.data_start - 1) * 512
    if per_frame == 0:
        return 0
    return max(len(data) - start, 0) // per_frame
