"""Marker sets: which labels a protocol uses, which of them move together, and how to draw them.

A marker set is a TOML file (the built-in ones are in ``formats/markersets/``): canonical
labels, the aliases real files use for them, rigid and segment clusters (the donors of
the rigid fill, paper 001 "Block 2"), distance constraints (paper 001 eq. 3) and
skeleton edges for display. :func:`load_markerset` reads one by name or path;
:func:`choose_markerset` picks the built-in set that best matches a file's labels.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FormatError, MocaptkError
from ..resources import data_dir, load_toml

_KEYS = {"name", "description", "markers", "markers_from", "extends", "aliases",
         "clusters", "distances", "edges"}


@dataclass(frozen=True)
class Cluster:
    """Markers that move together.

    Attributes:
        name: E.g. ``"head"``.
        markers: Canonical labels, at least three.
        rigid: True when they sit on one rigid body (checked by the rigidity report);
            False for a limb segment whose skin markers may deform a little.
        parallelogram: Two label pairs, the diagonals that bisect each other, when the
            four markers form a parallelogram (paper 001 eq. 1-2); else empty.
    """

    name: str
    markers: tuple[str, ...]
    rigid: bool = True
    parallelogram: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class DistanceConstraint:
    """A marker kept at its measured radius about a centre (paper 001 eq. 3).

    Attributes:
        marker: The constrained marker, e.g. ``"LFIN"``.
        centre: Markers whose mean is the centre, e.g. ``("LWRA", "LWRB")``.
        eps: Tolerance around the reference radius, in [m].
    """

    marker: str
    centre: tuple[str, ...]
    eps: float = 0.003


@dataclass(frozen=True)
class MarkerSet:
    """A declarative marker protocol (see the module docstring).

    Attributes:
        name: Identifier, e.g. ``"plugin_gait_upper"``.
        markers: Canonical labels.
        aliases: Canonical label -> other spellings found in files.
        clusters: Groups of markers that move together.
        distances: Distance constraints.
        edges: Label pairs drawn as segments.
        description: One line for listings.
        source: The file it was read from.
    """

    name: str
    markers: tuple[str, ...]
    aliases: dict[str, tuple[str, ...]] = field(default_factory=dict)
    clusters: tuple[Cluster, ...] = ()
    distances: tuple[DistanceConstraint, ...] = ()
    edges: tuple[tuple[str, str], ...] = ()
    description: str = ""
    source: str = ""

    def match(self, labels) -> dict[str, int]:
        """Canonical label -> column in ``labels`` for every marker of the set present.

        Matching ignores case and accepts the aliases.
        """
        column = {str(s).upper(): i for i, s in enumerate(labels)}
        found = {}
        for name in self.markers:
            for spelling in (name, *self.aliases.get(name, ())):
                if spelling.upper() in column:
                    found[name] = column[spelling.upper()]
                    break
        return found


def builtin_markersets() -> tuple[str, ...]:
    """Names of the marker sets shipped in ``formats/markersets``."""
    return tuple(sorted(p.stem for p in (data_dir("formats") / "markersets").glob("*.toml")))


def load_markerset(spec: str | Path) -> MarkerSet:
    """A built-in marker set by name, or a user's TOML file by path.

    Raises:
        MocaptkError: The name is unknown (the message lists the built-in sets), or the
            file is not a valid marker set (the message names the file and the field).
    """
    spec = str(spec)
    if spec.endswith(".toml") or "/" in spec or "\\" in spec:
        path = Path(spec)
        if not path.is_file():
            raise MocaptkError("no such marker-set file", path=path)
        from ..resources import read_toml

        return _build(read_toml(path, "marker-set file"), path)
    return _builtin(spec)


@functools.cache
def _builtin(name: str) -> MarkerSet:
    if name not in builtin_markersets():
        raise MocaptkError(f"no marker set {name!r}; built-in sets are: "
                           f"{', '.join(builtin_markersets())} (or give a .toml path)")
    return _build(load_toml(f"markersets/{name}.toml"),
                  data_dir("formats") / "markersets" / f"{name}.toml")


def choose_markerset(labels, *, minimum: int = 4) -> MarkerSet | None:
    """The built-in set matching most of ``labels`` (ties: the smaller set), or None.

    Args:
        labels: A file's marker labels.
        minimum: Fewest matching markers for a set to count.
    """
    best, key = None, (minimum - 1, 0)
    for name in builtin_markersets():
        ms = _builtin(name)
        k = (len(ms.match(labels)), -len(ms.markers))
        if k > key:
            best, key = ms, k
    return best


def _build(raw: dict, path: Path) -> MarkerSet:
    def fail(msg):
        raise FormatError(f"marker set: {msg}", path=path)

    unknown = set(raw) - _KEYS
    if unknown:
        fail(f"unknown keys {sorted(unknown)}; expected some of {sorted(_KEYS)}")
    base = _builtin(raw["extends"]) if "extends" in raw else None
    markers = list(base.markers) if base else []
    if "markers_from" in raw:
        markers += list(load_toml(raw["markers_from"])["labels"])
    markers += [str(s) for s in raw.get("markers", [])]
    if not markers:
        fail("no markers (give `markers = [...]`)")
    markers = list(dict.fromkeys(markers))
    known = set(markers)

    def check(names, where):
        bad = [s for s in names if s not in known]
        if bad:
            fail(f"{where} names markers not in the set: {', '.join(map(str, bad))}")
        return tuple(str(s) for s in names)

    aliases = dict(base.aliases) if base else {}
    for k, v in raw.get("aliases", {}).items():
        check([k], "aliases")
        aliases[k] = tuple(v) if isinstance(v, list) else (str(v),)
    clusters = list(base.clusters) if base else []
    for i, c in enumerate(raw.get("clusters", [])):
        where = f"clusters[{i}]"
        if "name" not in c or "markers" not in c:
            fail(f"{where} needs `name` and `markers`")
        members = check(c["markers"], where)
        if len(members) < 3:
            fail(f"{where} ({c['name']}) needs at least three markers")
        para = tuple(tuple(check(p, where)) for p in c.get("parallelogram", []))
        if para and (len(para) != 2 or any(len(p) != 2 for p in para)
                     or sorted(sum(para, ())) != sorted(members)):
            fail(f"{where}: `parallelogram` must be the two diagonals of its four markers")
        clusters.append(Cluster(str(c["name"]), members, bool(c.get("rigid", True)), para))
    distances = list(base.distances) if base else []
    for i, d in enumerate(raw.get("distances", [])):
        where = f"distances[{i}]"
        if "marker" not in d or "centre" not in d:
            fail(f"{where} needs `marker` and `centre`")
        eps = float(d.get("eps", 0.003))
        if not eps > 0:
            fail(f"{where}: eps must be a positive distance in metres")
        distances.append(DistanceConstraint(check([d["marker"]], where)[0],
                                            check(d["centre"], where), eps))
    edges = list(base.edges) if base else []
    for pair in raw.get("edges", {}).get("pairs", []):
        if len(pair) != 2:
            fail(f"edges: {pair} is not a pair")
        edges.append(check(pair, "edges"))
    return MarkerSet(
        name=str(raw.get("name", path.stem)), markers=tuple(markers), aliases=aliases,
        clusters=tuple(clusters), distances=tuple(distances), edges=tuple(edges),
        description=str(raw.get("description", "")), source=str(path))
