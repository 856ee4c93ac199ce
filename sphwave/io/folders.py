"""Output folders: made when missing, refused with one clear line when they cannot be."""

from __future__ import annotations

from pathlib import Path

from sphwave.scene import SceneError


def output_folder(path: str | Path, what: str = "-o") -> Path:
    """`path` as a folder, made (with its parents) if missing; a SceneError naming `what`
    and the path when a file stands there or the folder cannot be made."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise SceneError(f"{what} {path}: a file is there; an output folder must be a folder "
                         "or not exist yet")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:  # a file in a parent's place, no permission, a full disk
        raise SceneError(f"{what} {path}: cannot make the folder ({err.strerror})") from None
    return path
