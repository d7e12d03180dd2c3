#!/usr/bin/env python3
"""`make bench`: print mocaptk's speed figures (best of several runs, wall clock).

Reading C3D: mocaptk's reader (numpy decoder) against ezc3d's own read of the same file,
on a generated 60,000-frame x 40-marker file and on the largest real file in
../shared/data. Parquet write and read of markers, in samples per second. Gap
rebuilding: the combined rebuilder on 4,000 frames x 44 markers with 5 % missing, and
the causal filler per frame (the sample's 23 markers, cmu_135_02's 41); then the
accuracy benchmarks (rebuild_accuracy.py, and rebuild_limbs.py: limb occlusions on the
complete full-body recordings, with the calibration of the expected error); then
the IK figures (ik.py: analytic and numerical arm IK speed, Pepper against Table II);
then the retarget pipeline per stage (pipeline.py); then the retarget fidelity per mode on real
recordings (fidelity.py); then what Rerun logging adds (viz.py); then the real-time step
(stream.py); mocaptk batch's scaling on 1 and 2 workers (batch.py); and the arm inverse
dynamics' speed and accuracy (dynamics.py); NAO's balanced retarget (balance.py).
Pass ``--quick`` for fewer accuracy cuts.
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from mocaptk.io import read_markers, write_markers  # noqa: E402
from mocaptk.io.c3d_read import read_c3d  # noqa: E402
from mocaptk.markers import Markers  # noqa: E402
from mocaptk.rebuild import CausalFiller, rebuild  # noqa: E402

DATA = ROOT.parent / "shared" / "data" / "c3d"


def best(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def synthetic(T=60_000, M=40) -> Markers:
    rng = np.random.default_rng(0)
    t = np.arange(T) / 100.0
    base = rng.uniform(-1, 1, (1, M, 3))
    pos = base + 0.2 * np.sin(t[:, None, None] * rng.uniform(0.5, 3, (1, M, 3)))
    pos[rng.random((T, M)) < 0.05] = np.nan
    return Markers(pos, tuple(f"M{i:02d}" for i in range(M)), 100.0, units="mm")


def bench_c3d(path: Path, label: str) -> None:
    import ezc3d

    ours = best(lambda: read_c3d(path))
    theirs = best(lambda: ezc3d.c3d(str(path)))
    m = read_c3d(path)
    print(f"  {label:<34} {m.n_frames:>6} x {m.n_markers:<3}  mocaptk {1e3 * ours:8.1f} ms"
          f"   ezc3d {1e3 * theirs:8.1f} ms   ezc3d/mocaptk {theirs / ours:6.1f}x")


def main() -> None:
    warnings.simplefilter("ignore")
    print("C3D read (best of 3)")
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        big = synthetic()
        path = write_markers(big, d / "big.c3d")
        print(f"  generated file: {path.stat().st_size / 1e6:.1f} MB")
        bench_c3d(path, "generated 60,000 x 40")
        largest = max(DATA.glob("*.c3d"), key=lambda p: p.stat().st_size)
        if largest.name.startswith("c3dorg_Eb015si"):  # ezc3d refuses MIPS files
            largest = sorted(DATA.glob("*.c3d"), key=lambda p: p.stat().st_size)[-2]
        bench_c3d(largest, f"largest real: {largest.name}")
        n = big.n_frames * big.n_markers
        pq = d / "big.parquet"
        w = best(lambda: write_markers(big, pq, force=True))
        r = best(lambda: read_markers(pq))
        print("Parquet markers (60,000 x 40 = 2.4 M samples)")
        print(f"  write {1e3 * w:8.1f} ms   {n / w / 1e6:6.1f} M samples/s")
        print(f"  read  {1e3 * r:8.1f} ms   {n / r / 1e6:6.1f} M samples/s")
        c = d / "big.csv"
        w = best(lambda: write_markers(big, c, force=True), repeat=1)
        r = best(lambda: read_markers(c), repeat=1)
        print("CSV markers (same data, for comparison)")
        print(f"  write {1e3 * w:8.1f} ms   {n / w / 1e6:6.2f} M samples/s")
        print(f"  read  {1e3 * r:8.1f} ms   {n / r / 1e6:6.2f} M samples/s")


def causal_time(markers, data) -> float:
    """Seconds per frame of the causal filler over ``data`` (T, M, 3), compiled (or
    loaded from the cache) before the clock starts."""
    filler = CausalFiller(markers.labels, markers.rate)
    filler.warm()

    def run():
        filler.reset()
        for f in data:
            filler.step(f)

    return best(run) / len(data)


def bench_rebuild() -> None:
    sys.path.insert(0, str(Path(__file__).parent))
    import rebuild_accuracy
    from synthetic import rigid_clusters

    m, truth = rigid_clusters()
    hole = m.missing
    print(f"Gap rebuilding ({m.n_frames} frames x {m.n_markers} markers, "
          f"{100 * hole.mean():.1f} % missing)")
    for method in ("spline", "rigid", "auto"):
        t = best(lambda: rebuild(m, method=method, max_gap=None), repeat=2)
        out, report = rebuild(m, method=method, max_gap=None)
        ok = hole & ~out.missing
        err = np.linalg.norm(out.positions[ok] - truth[ok], axis=1)
        print(f"  {method:<7} {1e3 * t:8.0f} ms   {len(report.fills)} gaps   "
              f"filled {ok.sum() / hole.sum():6.1%}   RMSE {1e3 * np.sqrt(np.mean(err ** 2)):6.2f} mm")
    sample = read_markers(ROOT / "sample_data" / "wave_figure8.c3d")
    rng = np.random.default_rng(0)
    cmu = read_markers(ROOT.parent / "shared" / "data" / "c3d" / "cmu_135_02.c3d")
    for m, what in ((sample, "the sample's own gaps"), (sample, "5 % missing at random"),
                    (cmu, "5 % missing at random")):
        data = m.positions.copy()
        if what.startswith("5 %"):
            data[rng.random(data.shape[:2]) < 0.05] = np.nan
        per = causal_time(m, data)
        where = "plug-in gait clusters" if m is sample else "cmu_135_02, cmu_41 clusters"
        print(f"  causal filler: {1e6 * per:6.1f} us per frame ({m.n_markers} markers, "
              f"{what}, {where}; goal 50 us for 40)")
    rebuild_accuracy.main(sys.argv[1:])
    import rebuild_limbs
    print()
    rebuild_limbs.main(sys.argv[1:])


if __name__ == "__main__":
    main()
    bench_rebuild()
    print()
    import fidelity
    import ik
    import pipeline
    import viz

    ik.main()
    print()
    pipeline.main()
    print()
    fidelity.main()
    print()
    viz.main()
    print(flush=True)
    # the real-time step in a process of its own, as `mocaptk stream` runs: the heap the
    # benchmarks above leave behind would time the garbage collector, not the step
    import subprocess

    subprocess.run([sys.executable, str(Path(__file__).with_name("stream.py"))], check=True)
    print(flush=True)
    # the batch's scaling in a process of its own too: the processes it starts compete for
    # the two cores with whatever the benchmarks above leave running (measured in-process
    # after them: 1.60x and +25 %; on its own: 1.90-2.05x and +3 %)
    subprocess.run([sys.executable, str(Path(__file__).with_name("batch.py"))], check=True)
    print(flush=True)
    subprocess.run([sys.executable, str(Path(__file__).with_name("dynamics.py"))], check=True)
    subprocess.run([sys.executable, str(Path(__file__).with_name("balance.py"))], check=True)
    print(flush=True)
    subprocess.run([sys.executable, str(Path(__file__).with_name("similarity.py"))], check=True)
