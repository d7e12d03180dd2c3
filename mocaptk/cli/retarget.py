"""``mocaptk retarget IN --robot R -o OUT``: the whole job, recording to robot trajectory."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from ..io.atomic import atomic_path
from ..io.meta import json_safe
from .options import add_input_robot_output, add_rerun_options, read_recording

HELP = ("recording -> robot trajectory: rebuild, denoise, IK, saturation into the range, "
        "timing")


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_input_robot_output(p, "output: .csv, .parquet, or .naoqi.json "
                              "(ALMotion.angleInterpolation)")
    p.add_argument("--format", dest="out_fmt", choices=("csv", "parquet", "naoqi"),
                   help="output format instead of the name's")
    p.add_argument("--config", action="append", default=[], metavar="TOML",
                   help="configuration file (mocaptk config init writes one); several merge "
                        "in order, later ones override")
    p.add_argument("--preserve", choices=("pose", "timing"),
                   help="pose (default): the human's pose, slowed down only where the "
                        "robot's limits require it; timing: the capture's own clock, "
                        "amplitude given up where the human is faster than the robot")
    p.add_argument("--preset", choices=("paper001",),
                   help="paper001: paper 001's chain (moving average, cosine range "
                        "scaling, Pollard filter) on the capture's clock, for comparison")
    p.add_argument("--arm", choices=("left", "right", "both"), help="overrides [ik] arm")
    p.add_argument("--upper-body", action="store_true",
                   help="NAO: the arms and head only, the legs held standing (overrides [ik] "
                        "upper_body)")
    p.add_argument("--timing", choices=("human", "optimal"), help="overrides [timing] timing")
    p.add_argument("--balance", choices=("auto", "on", "off"),
                   help="overrides [balance] enabled: NAO's centre of mass and ZMP kept over "
                        "its feet (auto, the default: where the recording allows it)")
    p.add_argument("--physics", action="store_true",
                   help="also simulate the robot playing the result in MuJoCo (a robot "
                        "with soles, the physics extra): does it fall? In the report too")
    p.add_argument("--report", metavar="JSON", help="write the fidelity report as JSON")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    add_rerun_options(p)


def configuration(args: argparse.Namespace):
    """(the configuration dict, its typed settings) from ``--config`` files and the
    command line's overrides (also each trial of ``mocaptk batch retarget``)."""
    from ..pipeline import load_config
    from ..pipeline.settings import typed

    cfg = load_config(args.config, preserve=args.preserve, preset=args.preset)
    if args.arm:
        cfg["ik"]["arm"] = args.arm
    if getattr(args, "upper_body", False):
        cfg["ik"]["upper_body"] = True
    if args.timing:
        cfg["timing"]["timing"] = args.timing
    if getattr(args, "balance", None):
        cfg["balance"]["enabled"] = args.balance
    return cfg, typed(cfg)


def run(args: argparse.Namespace) -> int:
    from ..export import export
    from ..pipeline import fidelity_table, retarget
    from ..robot import load_robot

    cfg, c = configuration(args)  # every value checked before the recording is read
    data, rrd, spawn = read_recording(args, "retarget", outputs=[args.output, args.report])
    robot = load_robot(args.robot)
    stages = []

    def progress(name):
        stages.append(name)
        print(f"  [{len(stages)}] {name} ...", file=sys.stderr, flush=True)

    mode = c.retarget.preserve + (f", preset {c.retarget.preset}" if c.retarget.preset
                                  else "")
    print(f"retarget {args.input} -> {robot.name} (preserve {mode})", file=sys.stderr)
    result = retarget(data, robot, config=cfg, progress=progress)
    out = export(result.final, args.output, result.limits, fmt=args.out_fmt,
                 rates=c.export.rates, force=args.force)
    if rrd or spawn:
        from ..viz import log_retarget

        log_retarget(result, robot, data, path=rrd, spawn=spawn)
    physics = None
    if args.physics:
        from ..balance.physics import simulate

        physics = simulate(result.final, robot)
    if args.report:
        extra = {"physics": physics.as_dict()} if physics is not None else {}
        extra["similarity"] = similarity_summary(result, robot, c)
        with atomic_path(Path(args.report)) as tmp:
            Path(tmp).write_text(json.dumps(json_safe({
                "input": str(args.input), "output": str(out), "robot": robot.name,
                "preserve": c.retarget.preserve, "preset": c.retarget.preset,
                "seconds": result.seconds, **result.fidelity, **extra}), indent=1,
                allow_nan=False))
    print(fidelity_table(result.fidelity), file=sys.stderr)
    bal = result.fidelity.get("balance")
    if bal:
        e = bal["exported_margin_mm"]
        print(f"balance: the centre of mass at least {e['min']:.1f} mm inside the support "
              f"({100 * e['share_at_10mm']:.1f} % of samples 10 mm inside), the ZMP inside "
              f"on {100 * e['zmp_share_inside']:.1f} % (min {e['zmp_min']:.1f} mm)"
              + (f"; where the ankles can hold it, {e['holdable_min']:.1f} mm (ZMP "
                 f"{e['holdable_zmp_min']:.1f} mm)" if "holdable_min" in e else ""),
              file=sys.stderr)
        if e.get("foot_into_floor_max", 0.0) > 1.0:
            print(f"balance: between the balanced poses the played path takes a foot up to "
                  f"{e['foot_into_floor_max']:.1f} mm into the floor "
                  f"({100 * e['foot_into_floor_share_1mm']:.1f} % of the samples more than "
                  f"1 mm): the robot is pushed up on that side there", file=sys.stderr)
        h = bal.get("holding_torque")
        if h and h["share_over_effort"] > 0:
            at = h["worst_source_time_s"]
            print(f"balance: holding the poses still needs more than a leg joint's torque "
                  f"limit on {100 * h['share_over_effort']:.1f} % of them (worst "
                  f"{h['worst_joint']}, {h['worst_ratio']:.2f}x its effort"
                  + (f", capture time {at:.2f} s" if at is not None else "")
                  + "): the robot may give way there", file=sys.stderr)
    if physics is not None:
        print(f"physics (MuJoCo): {physics.summary()}", file=sys.stderr)
    total = sum(result.seconds.values())
    print("time per stage: " + ", ".join(f"{k} {1e3 * v:.0f} ms" for k, v in
                                         result.seconds.items()) + f" (total {total:.2f} s)",
          file=sys.stderr)
    print(f"wrote {out} ({result.final.n_frames} samples, {result.final.n_joints} joints, "
          f"{result.final.time[-1] - result.final.time[0]:.2f} s)", file=sys.stderr)
    return 0


def similarity_summary(result, robot, settings) -> dict:
    """The report's pose similarity (:mod:`mocaptk.similarity`): the K=1, R=5 entry of
    the GP-LVM's K-of-R table (the paper's 61.86 % on its Data 97), the CCA baseline's,
    the distances per capture frame and their Spearman rho with the FK pose error (the
    mean over segments, per frame); or the reason there is none. The person's segments
    are the IK's (``settings``: its shoulder offset and elbow width)."""
    from ..errors import MocaptkError
    from ..similarity import similarity

    try:
        s = similarity(result.rebuilt, robot, result.final,
                       shoulder_offset=settings.ik.shoulder_offset,
                       elbow_width=settings.ik.elbow_width)
    except (MocaptkError, ValueError, np.linalg.LinAlgError) as exc:
        return {"error": str(exc)}
    rho = None
    if result.pose_errors:  # does the distance follow the FK pose error, frame by frame?
        from scipy.stats import spearmanr

        t = np.asarray(s["distance"]["time"])
        err = np.nanmean([np.interp(t, e["time"], e["final"])
                          for e in result.pose_errors.values()], axis=0)
        ok = np.isfinite(err)
        if ok.sum() > 2:
            rho = {m: float(spearmanr(np.asarray(s["distance"][m])[ok], err[ok])[0])
                   for m in ("gplvm", "cca")}
    return {"k1_r5": s["table"]["gplvm"].get("K=1,R=5"),
            "k1_r5_cca": s["table"]["cca"].get("K=1,R=5"), "paper_k1_r5": 61.86,
            "table": s["table"], "anchors": s["anchors"], "step_s": s["step_s"],
            "spearman_with_pose_error": rho, "distance": s["distance"]}
