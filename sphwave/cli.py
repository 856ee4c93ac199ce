"""Command line: `sphwave run | bench | gauges | render | scenes | validate | waves | study |
sweep | report`."""

from __future__ import annotations

import argparse
import re
import signal
import sys
from dataclasses import replace
from pathlib import Path

from sphwave.checkpoint import checkpoint_scene
from sphwave.scene import SceneError, load_scene


def _run(args: argparse.Namespace) -> int:
    from sphwave.callbacks import InstabilityError
    from sphwave.run import make_simulation
    from sphwave.simulation import stopping_on_signals

    scene, outdir = _scene_and_outdir(args)
    sim = make_simulation(scene, outdir, args.max_steps, progress=not args.quiet,
                          resume=args.resume is not None, device=args.device)
    p = sim.solver.particles
    print(f"sphwave: {scene.name}: {p.n} particles ({int(p.fluid.sum())} fluid), "
          f"dp = {scene.resolution.dp} m, h = {sim.solver.kernel.h:.4g} m, "
          f"c0 = {sim.solver.eos.c0:.3g} m/s -> {outdir}"
          + (f" (resumed at t = {sim.t:.6g} s, step {sim.steps})" if args.resume else ""),
          file=sys.stderr)
    try:
        with stopping_on_signals(sim):
            sim.run(resumed=args.resume is not None)
    except InstabilityError as err:
        print(f"sphwave: run stopped: {err}", file=sys.stderr)
        return 3
    if sim.stop_signal is not None:
        name = signal.Signals(sim.stop_signal).name
        print(f"sphwave: stopped by {name} at t = {sim.t:.6g} s, step {sim.steps}; outputs "
              f"and checkpoint written; go on with: sphwave run --resume {outdir}",
              file=sys.stderr)
        return 128 + sim.stop_signal
    before = (f" ({sim.elapsed():.1f} s with the run before its resume)"
              if sim.wall_time_before else "")
    print(f"sphwave: done: t = {sim.t:.4g} s in {sim.steps} steps, {sim.wall_time:.1f} s wall"
          f"{before}, "
          f"{sim.particle_steps_per_second / 1e6:.2f} M particle-steps/s "
          f"({sim.solver.sorts} sorts)", file=sys.stderr)
    return 0


def _scene_and_outdir(args: argparse.Namespace):
    """The scene and output folder of `run`: the case and its overrides, or with --resume
    the scene its checkpoint was written for."""
    if args.resume is not None:
        if args.case or args.overrides or args.output:
            raise SceneError("--resume OUTDIR: goes on with the scene of its checkpoint; "
                             "give no CASE, overrides or --output with it")
        outdir = Path(args.resume)
        scene = checkpoint_scene(outdir)
    else:
        if not args.case:
            raise SceneError("run: give a scene file (CASE.toml) or --resume OUTDIR")
        scene = load_scene(args.case, args.overrides)
        outdir = Path(args.output) if args.output else Path("outputs") / scene.name
        for section in _added_sections(args.case, args.overrides):
            print(f"sphwave: note: the overrides add a [{section}] section that "
                  f"{args.case} does not have", file=sys.stderr)
    if args.end_time is not None:
        if args.end_time <= 0:
            raise SceneError(f"--end-time = {args.end_time}: must be > 0")
        scene = replace(scene, time=replace(scene.time, end=args.end_time))
    return scene, outdir


def _added_sections(case: str, overrides: list[str]) -> list[str]:
    """The sections the overrides create (`plate.position=D` on a flume without a plate)."""
    import tomllib

    from sphwave.scene import CASES

    path = Path(case)
    if not path.exists():
        path = CASES / path.name
    with path.open("rb") as fh:
        have = set(tomllib.load(fh))
    named = {o.split("=", 1)[0].split(".", 1)[0] for o in overrides}
    return sorted(named - have - {"name"})


def _bench(args: argparse.Namespace) -> int:
    from sphwave.bench import run_benchmark

    run_benchmark(args.dp, args.steps, args.case, args.overrides, profile=args.profile,
                  device=args.device)
    return 0


def _gauges(args: argparse.Namespace) -> int:
    from sphwave.postprocess import extract_gauges, write_gauges

    if args.point and len(args.point) % 2:
        raise SceneError(f"--point: expected X Z pairs, got {len(args.point)} numbers")
    path = Path(args.output) if args.output else Path(args.outdir) / "gauges_post.csv"
    if path.suffix.lower() not in (".csv", ".h5", ".hdf5"):
        raise SceneError(f"-o {path}: the gauge file must end in .csv or .h5")
    if args.sensor and len(args.sensor) % 2:
        raise SceneError(f"--sensor: expected X Z pairs, got {len(args.sensor)} numbers")
    if args.sensor_size < 0:
        raise SceneError(f"--sensor-size = {args.sensor_size:g}: must be >= 0")
    if not (args.x or args.point or args.sensor or args.plate or args.runup):
        raise SceneError("gauges: nothing to extract; give --x, --point, --sensor, --plate "
                         "or --runup")
    points = list(zip(args.point[::2], args.point[1::2], strict=True))
    sensors = list(zip(args.sensor[::2], args.sensor[1::2], strict=True))
    result = extract_gauges(args.outdir, args.x, points, plate=args.plate, sensors=sensors,
                            sensor_size=args.sensor_size, runup=args.runup)
    write_gauges(result, path)
    t = result["time"]
    eta = f", max |eta| = {abs(result['eta']).max():.4g} m" if args.x else ""
    print(f"sphwave: {len(t)} snapshots (t = {t[0]:g} to {t[-1]:g} s), {len(args.x)} gauges, "
          f"{len(points)} points, {len(sensors)} sensors{eta} -> {path}")
    return 0


IMAGES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp")  # what imageio writes


def _render(args: argparse.Namespace) -> int:
    from sphwave.postprocess import load_output
    from sphwave.render import render_movie, render_snapshot

    xlim = tuple(args.xlim) if args.xlim else None
    if xlim and xlim[1] <= xlim[0]:
        raise SceneError(f"--xlim {xlim[0]:g} {xlim[1]:g}: X1 must be > X0")
    if args.movie:
        if args.output and Path(args.output).suffix.lower() not in (".mp4", ".gif"):
            raise SceneError(f"-o {args.output}: a movie must be .mp4 or .gif")
        path = render_movie(args.outdir, args.field, args.output, xlim=xlim)
        print(f"sphwave: movie -> {path}")
        return 0
    if not args.movie and args.output and Path(args.output).suffix.lower() not in IMAGES:
        raise SceneError(f"-o {args.output}: an image must end in one of "
                         f"{', '.join(IMAGES)}")
    times: list[float | None] = [args.time]
    if args.all:
        if args.output:
            raise SceneError("-o: not with --all (the images go to OUTDIR/images)")
        times = [t for t, _ in load_output(args.outdir).entries]
    for t in times:
        path = render_snapshot(args.outdir, t, args.field, args.output, xlim=xlim)
        print(f"sphwave: image -> {path}")
    return 0


def _scenes(args: argparse.Namespace) -> int:
    from sphwave.scenedoc import scenes_markdown

    text = scenes_markdown()
    if args.output:
        try:
            Path(args.output).write_text(text, encoding="utf-8")
        except OSError as err:  # a missing folder, a folder in its place, no permission
            raise SceneError(f"-o {args.output}: cannot write it ({err.strerror}); give a "
                             "file in an existing folder") from None
        print(f"wrote {args.output}")
    else:
        print(text, end="")
    return 0


def _validate(args: argparse.Namespace) -> int:
    from sphwave.analysis.validate import summary, write_validation

    outdir = Path(args.outdir)
    metrics = write_validation(outdir)
    print(summary(metrics))
    print(f"wrote {outdir / 'validation.json'} and {outdir / 'gauges_vs_theory.png'}")
    return 0


def _waves(args: argparse.Namespace) -> int:
    from sphwave.analysis.wavetrain import summary, write_waves

    trio = tuple(args.reflection) if args.reflection else None
    metrics, plot = write_waves(Path(args.outdir), tuple(args.periods), trio)
    print(summary(metrics))
    print(f"wrote {Path(args.outdir) / 'waves.json'} and {plot}")
    return 0


def _study(args: argparse.Namespace) -> int:
    overrides = list(args.overrides)
    overrides += [f"resolution.dp={args.dp}"] if getattr(args, "dp", None) else []
    scene = load_scene(args.case, overrides)
    if args.which == "accuracy":
        return _accuracy(args, scene)
    from sphwave.studies.plate_positions import plate_positions

    if scene.plate is None or scene.wavemaker is None or scene.gauges is None:
        raise SceneError(f"{args.case}: the study needs a [plate], a [wavemaker] and a "
                         "[gauges] table (its plots show the gauges)")
    outroot = Path(args.output) if args.output else Path("outputs") / f"study_{scene.name}"
    rows = plate_positions(scene, outroot, args.positions, not args.quiet, **_where(args))
    print((outroot / "study.md").read_text())
    print(f"wrote {outroot}/study.csv, study.md, study.json and the plots ({len(rows)} runs)")
    return 0


def _accuracy(args: argparse.Namespace, scene) -> int:
    from sphwave.studies.accuracy import accuracy_ladder

    if scene.gauges is None or scene.wavemaker is None:
        raise SceneError(f"{args.case}: the accuracy study needs [gauges] and a [wavemaker]")
    bad = [p for p in args.ppd if not p > 0]
    if bad:
        raise SceneError(f"--ppd {' '.join(f'{p:g}' for p in args.ppd)}: {bad[0]:g} is not a "
                         "resolution; allowed: particles per depth > 0")
    if len(set(args.ppd)) < len(args.ppd):
        raise SceneError(f"--ppd {' '.join(f'{p:g}' for p in args.ppd)}: a resolution twice; "
                         "allowed: distinct particles per depth (the order needs two or more)")
    outroot = Path(args.output) if args.output else Path("outputs") / f"accuracy_{scene.name}"
    accuracy_ladder(scene, args.ppd, outroot, not args.quiet, **_where(args))
    print((outroot / "accuracy.md").read_text())
    return 0


def _where(args: argparse.Namespace) -> dict:
    """Where a study's runs go (studies/executors.py): in turn, or on Dask."""
    return {"workers": args.workers, "scheduler": args.scheduler, "threads": args.threads}


def _sweep(args: argparse.Namespace) -> int:
    from sphwave.studies.sweep import parse_axes, sweep

    axes = parse_axes(list(args.overrides))
    outroot = Path(args.output) if args.output else \
        Path("outputs") / f"sweep_{Path(args.case).stem}"
    rows = sweep(args.case, axes, outroot, args.zip, args.plot, not args.quiet,
                 **_where(args))
    print((outroot / "sweep.md").read_text())
    stopped = sum(r["status"] != "ok" for r in rows)
    print(f"wrote {outroot}/sweep.csv, sweep.md, sweep.json and sweep.png ({len(rows)} runs"
          f"{f', {stopped} stopped by the watchdog' if stopped else ''})")
    return 0


def _report(args: argparse.Namespace) -> int:
    import shutil

    from sphwave.studies.report import report

    path = report(Path(args.outroot), args.only, args.analyse_only, args.workers,
                  not args.quiet)
    print(f"wrote {path}")
    if args.docs:  # the checkout's docs/, wherever the command runs from
        docs = Path(__file__).resolve().parent.parent / "docs"
        if not docs.is_dir():
            raise SceneError(f"--docs: no docs/ folder at {docs.parent} (sphwave is not run "
                             "from a checkout); copy OUTROOT/validation.md yourself")
        shutil.copyfile(path, docs / "validation.md")
        figures = path.parent / "figures"
        if figures.is_dir():  # the report links its figures as figures/NAME.png
            shutil.copytree(figures, docs / "figures", dirs_exist_ok=True)
        print(f"copied it to {docs / 'validation.md'}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from sphwave.provenance import version

    parser = argparse.ArgumentParser(prog="sphwave", description=__doc__, epilog=EXIT_STATUSES,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"sphwave {version()}")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run a scene (TOML) with optional key.sub=value overrides")
    run.add_argument("case", nargs="?", help="scene file, e.g. cases/solitary_flume.toml")
    run.add_argument("overrides", nargs="*", help="overrides such as resolution.dp=0.01")
    run.add_argument("--output", "-o", help="output directory (default outputs/<name>)")
    run.add_argument("--end-time", type=float, help="override time.end (s)")
    run.add_argument("--max-steps", type=int, help="stop after this many steps (and settle, "
                     "with time.settle, for at most as many)")
    run.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    run.add_argument("--resume", metavar="OUTDIR",
                     help="go on from OUTDIR/checkpoint.h5, bit for bit (no CASE then)")
    _add_device(run)
    run.set_defaults(func=_run)

    bench = sub.add_parser("bench", help="particle-steps/s and peak memory of a standard scene")
    bench.add_argument("--case", default=None,
                       help="scene (default: the seed's flume trimmed to 18 m, piston running)")
    bench.add_argument("--dp", type=float, nargs="+", default=[0.02, 0.01])
    bench.add_argument("--steps", type=int, default=200)
    bench.add_argument("--profile", action="store_true",
                       help="time per phase of a full run (callbacks and output included)")
    bench.add_argument("overrides", nargs="*", help="scene overrides")
    _add_device(bench)
    bench.set_defaults(func=_bench)

    gauges = sub.add_parser("gauges", help="free-surface gauges and point probes from the VTUs")
    gauges.add_argument("outdir", help="output directory of a run")
    gauges.add_argument("--x", type=float, nargs="+", default=[], help="gauge positions (m)")
    gauges.add_argument("--point", type=float, nargs="+", metavar="X Z", default=[],
                        help="probe points as x z pairs (m): pressure and velocity")
    gauges.add_argument("--plate", action="store_true",
                        help="also the plate's vertical force and the pressures above and "
                             "below its middle (as the run's /plate)")
    gauges.add_argument("--runup", action="store_true",
                        help="also the highest water on each solid face and where it meets "
                        "the face (as the run's /runup: runup_*, contact_*)")
    gauges.add_argument("--sensor", type=float, nargs="+", metavar="X Z", default=[],
                        help="pressure sensors on solid faces (x z pairs, m; as [probes])")
    gauges.add_argument("--sensor-size", type=float, default=0.0, metavar="M",
                        help="the sensors' length along the face, averaged over (m; 0: a point)")
    gauges.add_argument("-o", "--output", help="CSV or .h5 file (default OUTDIR/gauges_post.csv)")
    gauges.set_defaults(func=_gauges)

    render = sub.add_parser("render", help="PNG of a snapshot (or all, or a movie) of a run")
    render.add_argument("outdir", help="output directory of a run")
    when = render.add_mutually_exclusive_group()
    when.add_argument("--time", type=float, help="snapshot nearest this time (default: latest)")
    when.add_argument("--all", action="store_true", help="one image per snapshot")
    when.add_argument("--movie", action="store_true", help="mp4 (or gif) over all snapshots")
    render.add_argument("--field", choices=["pressure", "velocity", "density"],
                        default="pressure")
    render.add_argument("-o", "--output", help="image or movie file")
    render.add_argument("--xlim", type=float, nargs=2, metavar=("X0", "X1"), help="zoom (m)")
    render.set_defaults(func=_render)
    studies = _add_analysis_commands(sub)
    _add_threads(run, bench, *studies)
    return parser


def _add_analysis_commands(sub) -> tuple[argparse.ArgumentParser, ...]:
    scenes = sub.add_parser("scenes", help="every scene key: type, default, unit, meaning")
    scenes.add_argument("--markdown", action="store_true",
                        help="as Markdown (docs/scenes.md; the only format so far)")
    scenes.add_argument("-o", "--output", help="write to this file instead of printing")
    scenes.set_defaults(func=_scenes)

    validate = sub.add_parser("validate", help="compare a run's gauges with solitary theory")
    validate.add_argument("outdir", help="a run's output directory")
    validate.set_defaults(func=_validate)

    waves = sub.add_parser("waves", help="a wave train's heights, spectra, harmonics and "
                           "reflection (regular, irregular, focused)")
    waves.add_argument("outdir", help="a run's output directory")
    waves.add_argument("--periods", type=float, nargs=2, default=[5.0, 15.0],
                       metavar=("FIRST", "LAST"), help="the paddle periods analysed as they "
                       "pass each gauge (default 5 15)")
    waves.add_argument("--reflection", type=float, nargs=3, metavar=("X1", "X2", "X3"),
                       help="three gauges for Mansard & Funke's incident/reflected split")
    waves.set_defaults(func=_waves)

    study = sub.add_parser("study", help="studies: plate-positions, accuracy (a ladder)")
    kinds = study.add_subparsers(dest="which", required=True, metavar="STUDY")
    positions = kinds.add_parser("plate-positions", help="the seed's plate at positions A-D")
    positions.add_argument("--case", default="cases/solitary_plate.toml")
    positions.add_argument("--dp", type=float, help="particle spacing (m), e.g. 0.01 for 20 ppd")
    positions.add_argument("--positions", nargs="+", default=["A", "B", "C", "D"],
                           choices=["A", "B", "C", "D"])
    ladder = kinds.add_parser("accuracy", help="one scene at several resolutions")
    ladder.add_argument("case", nargs="?", default="cases/solitary_plate.toml",
                        help="scene file (default cases/solitary_plate.toml)")
    ladder.add_argument("--ppd", type=float, nargs="+", default=[10, 20],
                        help="particles per depth of each rung")
    for p in (positions, ladder):
        p.add_argument("overrides", nargs="*", help="scene overrides")
        p.add_argument("--output", "-o", help="output root (default outputs/study_<name>)")
        p.add_argument("--quiet", "-q", action="store_true")
        p.set_defaults(func=_study)
    sweep = sub.add_parser(
        "sweep", help="a parameter sweep: every combination of key=v1,v2,... lists",
        description="Run CASE for every combination of the listed values (key=v1,v2,...; "
                    "a key with one value is fixed), each in OUTROOT/<key=value,...>, and "
                    "write sweep.csv/.md/.json and sweep.png. Runs already complete for the "
                    "same resolved scene are not run again.")
    sweep.add_argument("case", help="scene file, e.g. cases/solitary_flume_short.toml")
    sweep.add_argument("overrides", nargs="*", metavar="key=v1,v2,...",
                       help="the swept keys and their values")
    sweep.add_argument("--zip", action="store_true",
                       help="take the lists in step (the i-th values together), not every "
                            "combination")
    sweep.add_argument("--plot", metavar="METRIC",
                       help="the metric sweep.png shows (default: the first gauge's crest)")
    sweep.add_argument("--output", "-o", help="output root (default outputs/sweep_<case>)")
    sweep.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    sweep.set_defaults(func=_sweep)
    for p in (positions, ladder, sweep):
        p.add_argument("--workers", type=int, metavar="N",
                       help="run on a local Dask cluster of N worker processes, each run "
                            "with cores / N Numba threads (default: one run at a time here)")
        p.add_argument("--scheduler", metavar="ADDRESS",
                       help="submit the runs to a running Dask scheduler, e.g. "
                            "tcp://host:8786")
    report = sub.add_parser(
        "report", help="the validation report: run its parts and write validation.md",
        description="Run the report's parts (flume, ladder, waves, still, dam_break, plate, "
                    "hard, speed; or those "
                    "named by --only) into OUTROOT, reusing finished runs and resuming "
                    "stopped ones, and write OUTROOT/validation.md from every finished run, "
                    "headed by the commit, the date and the machine.")
    report.add_argument("outroot", help="where the runs go, e.g. outputs/report")
    report.add_argument("--only", nargs="+", metavar="PART", help="run only these parts")
    report.add_argument("--analyse-only", action="store_true",
                        help="run nothing: write the report from the runs already there")
    report.add_argument("--docs", action="store_true",
                        help="also copy the report to docs/validation.md")
    report.add_argument("--workers", type=int, metavar="N",
                        help="run each part on a local Dask cluster of N workers")
    report.add_argument("--quiet", "-q", action="store_true", help="no progress line")
    report.set_defaults(func=_report)
    return positions, ladder, sweep, report


def _add_device(parser) -> None:
    parser.add_argument("--device", default="cpu", help="cpu (default) or cuda: the whole "
                        "step on an NVIDIA GPU (pip install \".[cuda]\"; refused without one)")


def _add_threads(*parsers) -> None:
    for p in parsers:
        p.add_argument("--threads", type=int, default=None,
                       help="Numba threads (default: NUMBA_NUM_THREADS or all cores)")


def _set_threads(n: int) -> None:
    import numba

    most = numba.config.NUMBA_NUM_THREADS
    if not 1 <= n <= most:
        raise SceneError(f"--threads = {n}: must be between 1 and {most} (the cores Numba "
                         "was started with; set NUMBA_NUM_THREADS for more)")
    numba.set_num_threads(n)


EXIT_STATUSES = """exit status:
  0    done
  2    bad input: a scene key, a value, a file or folder that is missing or incomplete
       (one line on stderr names what and what is allowed)
  3    numerical stop: the watchdog stopped the run (its report says where and why)
  130  stopped by SIGINT (Ctrl-C), 143 by SIGTERM: outputs and checkpoint written;
       go on with `sphwave run --resume OUTDIR`"""

_OVERRIDE = re.compile(r"^[A-Za-z_]\w*(\.\w+)+=")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    # `section.key=value` overrides may stand anywhere, also after an option that takes a list
    # (`--positions B C time.end=12`), where argparse would swallow them.
    overrides = [a for a in argv if _OVERRIDE.match(a)]
    parser = build_parser()
    args = parser.parse_args([a for a in argv if not _OVERRIDE.match(a)])
    if overrides and not hasattr(args, "overrides"):
        parser.error(f"{args.command} takes no scene overrides: {' '.join(overrides)}")
    if overrides:
        args.overrides = [*args.overrides, *overrides]
    from sphwave.studies.runs import StudyInterrupted

    try:
        if getattr(args, "threads", None) is not None:
            _set_threads(args.threads)
        return args.func(args)
    except SceneError as err:
        print(f"sphwave: error: {err}", file=sys.stderr)
        return 2
    except StudyInterrupted as err:  # the run in progress wrote its checkpoint
        print(f"sphwave: study {err}; run the same command again to go on (finished runs "
              "are kept, the interrupted one resumes from its checkpoint)", file=sys.stderr)
        return 128 + err.signum
    except KeyboardInterrupt:  # between runs, or before a run's time loop began
        print("sphwave: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
