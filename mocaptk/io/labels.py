"""Label clean-up shared by the readers: subject prefixes and duplicates."""

from __future__ import annotations

import warnings

from ..errors import MocaptkWarning


def split_subject(labels: list[str]) -> tuple[list[str], str]:
    """Strip a ``Subject:`` prefix shared by the labels; return (labels, subject).

    A prefix is a subject only when every label carries one (unlabelled points such as
    ``*0`` aside): a ``:`` in some labels only is part of their names. Prefixes are
    stripped only where that keeps the labels unique (two subjects in one file keep
    their prefixes). The subject is the most common prefix.
    """
    prefixes = [s.split(":", 1)[0] for s in labels if ":" in s]
    if not prefixes:
        return list(labels), ""
    # a subject prefix is on every label (but unlabelled points, "*0"); a ':' in only
    # some labels is part of those labels' names
    named = [s for s in labels if s.strip() and not s.startswith("*")]
    if any(":" not in s for s in named):
        return list(labels), ""
    stripped = [s.split(":", 1)[1] if ":" in s else s for s in labels]
    if len(set(stripped)) < len(set(labels)):
        return list(labels), ""
    subject = max(set(prefixes), key=prefixes.count)
    return stripped, subject


def make_unique(labels: list[str], *, path=None,
                what: str = "point") -> tuple[list[str], list[str]]:
    """Make labels unique by suffixing ``_2``, ``_3``...; blank labels become ``M001``...

    ``what`` names the kind of channel in the notes ("point", "analog channel").
    Returns the labels and one note per change (also issued as a warning).
    """
    out: list[str] = []
    notes: list[str] = []
    seen: set[str] = set()
    for i, lab in enumerate(labels):
        lab = lab.strip() or f"M{i + 1:03d}"
        if lab in seen:
            k = 2
            while f"{lab}_{k}" in seen:
                k += 1
            notes.append(f"duplicate label {lab!r} ({what} {i + 1}) renamed {lab}_{k}")
            lab = f"{lab}_{k}"
        seen.add(lab)
        out.append(lab)
    for note in notes:
        where = f"{path}: " if path else ""
        warnings.warn(where + note, MocaptkWarning, stacklevel=3)
    return out, notes
