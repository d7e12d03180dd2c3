"""Where the compiled kernels are cached: a folder keyed on every kernel source, so a
change to a callee in another file cannot load stale machine code."""

from __future__ import annotations

from pathlib import Path

import mocaptk
from mocaptk import kernel_cache

PACKAGE = Path(mocaptk.__file__).parent


def test_every_file_with_kernels_is_hashed():
    hashed = {p for pattern in kernel_cache.SOURCES for p in PACKAGE.glob(pattern)}
    for pattern in kernel_cache.SOURCES:
        assert any(PACKAGE.glob(pattern)), pattern
    with_kernels = {p for p in PACKAGE.rglob("*.py") if "@njit" in p.read_text()}
    assert with_kernels and with_kernels <= hashed, sorted(map(str, with_kernels - hashed))


def test_the_folder_follows_the_sources_and_the_version(monkeypatch, tmp_path):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    a = kernel_cache.folder("1.0")
    assert a.parent == tmp_path and a == kernel_cache.folder("1.0")
    assert kernel_cache.folder("1.1") != a
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert kernel_cache.folder("1.0").parent == tmp_path / "xdg" / "mocaptk"


def test_numba_caches_there():
    import numba

    assert Path(numba.config.CACHE_DIR) == kernel_cache.folder(mocaptk.__version__)
