"""Command line: `sphwave run | bench`."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from sphwave.scene import SceneError, load_scene


def _run(args: argparse.Namespace) -> int:
    from sphwave.callbacks import InstabilityError
    from sphwave.run import make_simulation

    scene = load_scene(args.case, args.overrides)
    if args.end_time is not None:
        if args.end_time <= 0:
            raise SceneError(f"--end-time = {args.end_time}: must be > 0")
        scene = replace(scene, time=replace(scene.time, end=args.end_time))
    outdir = Path(args.output) if args.output else Path("outputs") / scene.name
    sim = make_simulation(scene, outdir, args.max_steps, progress=not args.quiet)
    p = sim.solver.particles
    print(f"sphwave: {scene.name}: {p.n} particles ({int(p.fluid.sum())} fluid), "
          f"dp = {scene.resolution.dp} m, h = {sim.solver.kernel.h:.4g} m, "
          f"c0 = {sim.solver.eos.c0:.3g} m/s -> {outdir}", file=sys.stderr)
    try:
        sim.run()
    except InstabilityError as err:
        print(f"sphwave: run stopped: {err}", file=sys.stderr)
        return 3
    print(f"sphwave: done: t = {sim.t:.4g} s in {sim.steps} steps, {sim.wall_time:.1f} s wall, "
          f"{sim.particle_steps_per_second / 1e6:.2f} M particle-steps/s", file=sys.stderr)
    return 0


def _bench(args: argparse.Namespace) -> int:
    from sphwave.bench import run_benchmark

    run_benchmark(args.dp, args.steps, args.case, args.overrides)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sphwave", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run a scene (TOML) with optional key.sub=value overrides")
    run.add_argument("case", help="scene file, e.g. cases/solitary_flume.toml")
    run.add_argument("overrides", nargs="*", help="overrides such as resolution.dp=0.01")
    run.add_argument("--output", "-o", help="output directory (default outputs/<name>)")
    run.add_argument("--end-time", type=float, help="override time.end (s)")
    run.add_argument("--max-steps", type=int, help="stop after this many steps")
    run.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    run.set_defaults(func=_run)

    bench = sub.add_parser("bench", help="particle-steps/s and peak memory of a standard scene")
    bench.add_argument("--case", default=None, help="scene (default: the built-in still tank)")
    bench.add_argument("--dp", type=float, nargs="+", default=[0.02, 0.01])
    bench.add_argument("--steps", type=int, default=200)
    bench.add_argument("overrides", nargs="*", help="scene overrides")
    bench.set_defaults(func=_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SceneError as err:
        print(f"sphwave: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
