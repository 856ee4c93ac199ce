"""Where a run's numbers come from: the sphwave version, the git commit (when run from a
checkout), the command line, Numba's version and thread count, and the start time. Written
into `timeseries.h5`'s attributes and at the head of `scene.resolved.toml`."""

from __future__ import annotations

import shlex
import subprocess
import sys
import time
from importlib import metadata
from pathlib import Path

import numba


def version() -> str:
    try:
        return metadata.version("sphwave")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def git_commit() -> str:
    """The checkout's commit (+ "-dirty" with uncommitted changes), or "" outside one."""
    root = Path(__file__).resolve().parent.parent
    if not (root / ".git").exists():
        return ""
    try:
        def git(*args: str) -> str:
            return subprocess.run(["git", "-C", str(root), *args], capture_output=True,
                                  text=True, timeout=10, check=True).stdout.strip()
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return ""
    return commit + ("-dirty" if dirty else "")


def provenance() -> dict[str, str | int]:
    return {"sphwave_version": version(), "git_commit": git_commit(),
            "command_line": shlex.join(["sphwave", *sys.argv[1:]]) if sys.argv else "",
            "numba_version": numba.__version__, "numba_threads": numba.get_num_threads(),
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
