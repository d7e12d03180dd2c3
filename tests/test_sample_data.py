"""sample_data/ is what its generator says: forward model + noise + declared occlusions."""

from __future__ import annotations

import numpy as np
import pandas as pd

from mocaptk.gaps import gap_runs
from mocaptk.io import read_markers


def test_mocap_sample_against_forward_model(make_samples):
    m = read_markers(make_samples.HERE / "wave_figure8.c3d")
    t, angles, labels, clean = make_samples.clean_mocap()
    assert m.labels == tuple(labels) and m.subject == "Demo" and m.rate == 100
    assert m.n_frames == 2000 and m.units == "mm"
    err = (m.positions - clean)[~m.missing]
    assert abs(err.std() - 0.001) < 1e-4 and np.abs(err).max() < 0.006  # 1 mm noise
    runs = {(m.labels[j], s, n) for j, s, n in gap_runs(m.missing)}
    assert ("RBHD", 1500, 200) in runs and ("LWRB", 450, 120) in runs
    assert [e.label for e in m.events] == ["Wave start", "Wave end", "Figure eight start",
                                           "Figure eight end"]
    truth = pd.read_parquet(make_samples.HERE / "wave_figure8.truth.parquet")
    np.testing.assert_allclose(truth["L_sh_abd"], angles["L_sh_abd"], atol=1e-6)
    # the wave raises the left wrist above the shoulder; the figure eight keeps it forward
    lwr = m.marker("LWRA")[:, 2] - m.marker("LSHO")[:, 2]
    assert np.nanmedian(lwr[400:800]) > 0.0


def test_generator_is_deterministic(make_samples, tmp_path):
    make_samples.main(tmp_path)
    for name in ("wave_figure8.c3d", "arm_head_exercise.mediapipe.json"):
        assert (tmp_path / name).read_bytes() == (make_samples.HERE / name).read_bytes(), name
    # Parquet: the same table, columns and types (its bytes also hold the writing pyarrow's
    # and pandas' versions: the stored files were written by pyarrow 26.0.1)
    import pyarrow.parquet as pq

    for name in ("wave_figure8.truth.parquet", "arm_head_exercise.truth.parquet"):
        got, want = pq.read_table(tmp_path / name), pq.read_table(make_samples.HERE / name)
        assert got.equals(want), name
    data = [p for p in make_samples.HERE.iterdir()
            if p.is_file() and p.suffix in (".c3d", ".json", ".parquet")]
    assert sum(p.stat().st_size for p in data) < 2_000_000  # the data; not the README picture
