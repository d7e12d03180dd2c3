"""``mocaptk dynamics IN --arm left|right -o OUT``: shoulder and elbow torques from
MediaPipe landmarks and a camera (paper 003)."""

from __future__ import annotations

import argparse
import json
import math
import sys

HELP = "shoulder and elbow torques of one arm from MediaPipe landmarks and a camera"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", help="MediaPipe landmarks with world landmarks (and image ones "
                                 "for the 2D term)")
    p.add_argument("--arm", required=True, choices=("left", "right"),
                   help="the person's arm (MediaPipe's left_* or right_* landmarks)")
    p.add_argument("-o", "--output", required=True,
                   help="the table: .csv or .parquet (time, shoulder quaternion, elbow angle, "
                        "their velocities, accelerations and torques, errors)")
    g = p.add_argument_group("body")
    g.add_argument("--mass", type=float, default=70.0, metavar="KG",
                   help="body mass, for de Leva's segment masses (default 70)")
    g.add_argument("--sex", choices=("male", "female"), default="male",
                   help="de Leva's table (default male)")
    g.add_argument("--body", metavar="TOML",
                   help="segment values that replace the computed ones: tables [upper_arm] "
                        "and [forearm] with length, mass, com, gyration")
    g = p.add_argument_group("camera (the 2D term; without one, world landmarks only)")
    cam = g.add_mutually_exclusive_group()
    cam.add_argument("--camera", type=float, nargs=4, metavar=("FX", "FY", "CX", "CY"),
                     help="intrinsics in pixels")
    cam.add_argument("--fov", type=float, metavar="DEG",
                     help="horizontal field of view (with --image-size)")
    g.add_argument("--gravity", type=float, nargs=3, default=(0.0, 1.0, 0.0),
                   metavar=("X", "Y", "Z"),
                   help="gravity's direction in the camera frame (default 0 1 0: the "
                        "image's down)")
    g = p.add_argument_group("fit")
    g.add_argument("--substeps", type=int, default=4, metavar="N",
                   help="knots per frame interval for the dynamics (default 4)")
    g.add_argument("--iterations", type=int, default=50, metavar="N",
                   help="most solver iterations (default 50)")
    p.add_argument("--report", metavar="JSON", help="also write the fit's report as JSON")
    p.add_argument("--force", action="store_true", help="overwrite existing outputs")
    from .options import add_rerun_options

    add_rerun_options(p)


def camera_of(args: argparse.Namespace):
    """The :class:`~mocaptk.dynamics.Camera` the options describe, or None."""
    from ..dynamics import Camera
    from ..errors import ConfigError

    size = tuple(args.image_size) if args.image_size else None
    if args.fov is not None:
        if size is None:
            raise ConfigError("--fov needs --image-size W H")
        return Camera.from_fov(args.fov, *size)
    if args.camera is not None:
        fx, fy, cx, cy = args.camera
        if size is None:  # MediaPipe's image landmarks are fractions of the image's size
            print(f"mocaptk: note: no --image-size: taken as {2 * cx:g} x {2 * cy:g} "
                  "(twice the principal point); give it if the image is another size",
                  file=sys.stderr)
        w, h = size if size else (2.0 * cx, 2.0 * cy)
        return Camera(fx, fy, cx, cy, float(w), float(h))
    return None


def run(args: argparse.Namespace) -> int:
    from ..dynamics import Noise, arm_dynamics, read_body, write_dynamics
    from ..dynamics.export import metadata, output_format
    from ..errors import DataError
    from ..io import read
    from ..io.atomic import atomic_path, check_output
    from ..markers import Markers
    from .options import reader_kwargs, rerun_target

    output_format(args.output)
    check_output(args.output, inputs=[args.input], force=args.force)
    if args.report:
        check_output(args.report, inputs=[args.input], force=args.force)
    rrd, spawn = rerun_target(args, inputs=[args.input])
    camera = camera_of(args)
    overrides = read_body(args.body) if args.body else None
    kw = reader_kwargs(args) | {"image_size": None, "space": "world"}  # pixels: the camera's
    data = read(args.input, **kw)
    if not isinstance(data, Markers) or data.space != "world":
        raise DataError("the inverse dynamics needs MediaPipe world landmarks", path=args.input)
    if camera is not None and "image" not in data.other_spaces \
            and "pixels" not in data.other_spaces:
        print("mocaptk: note: the file has no image landmarks: world landmarks only, the "
              "camera is not used", file=sys.stderr)
    fit = arm_dynamics(data, side=args.arm, mass=args.mass, sex=args.sex,
                       body_overrides=overrides, camera=camera, gravity=args.gravity,
                       substeps=args.substeps, max_iterations=args.iterations,
                       body_source=args.body)
    meta = metadata(fit, source=args.input, camera=camera, noise=Noise())
    out = write_dynamics(fit, args.output, force=args.force, inputs=[args.input], meta=meta)
    if args.report:
        with atomic_path(args.report) as tmp:
            tmp.write_text(json.dumps(meta, indent=2, default=str) + "\n")
    if rrd or spawn:
        from ..viz.dynamics_view import log_dynamics

        log_dynamics(fit, data, camera=camera, path=rrd, spawn=spawn)
    print(summary(fit), file=sys.stderr)
    print(f"wrote {out} ({len(fit.time)} frames, {args.arm} arm)", file=sys.stderr)
    return 0


def summary(fit) -> str:
    """The figures a user checks first."""
    r = fit.report
    lines = [f"fit: {r['solver']} after {r['iterations']} iterations "
             f"({r['unknowns']} unknowns, {r['frames']} frames, "
             f"{r['frames_without_detection']} without a detection)"]
    if r["solver"] == "iteration limit reached" and math.isfinite(r["last_decrease"]):
        lines.append(f"  the last step still lowered the cost by {100 * r['last_decrease']:.2f} %"
                     " (converged: below 0.01 %); --iterations N lets it go on")
    elif not r["converged"]:
        lines.append("  no step lowered the cost further: the landmarks and the model "
                     "disagree more than the noise levels allow (check the camera and the "
                     "body)")
    if r.get("torque_rate_loosened"):
        lines.append(f"  a fast movement: the torque's rate was let go to "
                     f"{r['torque_rate_used']:g} static torques per second (fitted "
                     f"{r['torque_rate_loosened'] + 1} times), so that the fit follows the "
                     "landmarks within 3x their noise")
    lines += [
             f"segments: upper arm {fit.body.upper_arm.length:.3f} m "
             f"{fit.body.upper_arm.mass:.2f} kg, forearm with hand "
             f"{fit.body.forearm.length:.3f} m {fit.body.forearm.mass:.2f} kg",
             f"3D error: median {1e3 * r['error_3d_m']['median']:.1f} mm, "
             f"max {1e3 * r['error_3d_m']['max']:.1f} mm"]
    if r["reprojection_px"]:
        lines.append(f"reprojection: median {r['reprojection_px']['median']:.1f} px, "
                     f"max {r['reprojection_px']['max']:.1f} px")
    if r["frames_elbow_axis_unseen"]:
        lines.append(f"elbow axis: not shown by the landmarks in {r['frames_elbow_axis_unseen']}"
                     f" of {r['frames']} frames (arm within 10 deg of straight; column "
                     "elbow_axis_seen): the elbow torque there follows from the frames "
                     "around")
    t, s = r["torque_nm"], r["static_torque_nm"]
    lines.append(f"torque: shoulder RMS {t['shoulder_rms']:.2f} N m (peak "
                 f"{t['shoulder_peak']:.2f}; holding the straight arm level takes "
                 f"{s['shoulder']:.2f}), elbow RMS {t['elbow_rms']:.2f} N m (peak "
                 f"{t['elbow_peak']:.2f}; {s['elbow']:.2f})")
    return "\n".join(lines)
