"""Tests for sphwave.scene: TOML scene loading, validation and overrides."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import pytest

from sphwave.scene import (
    Domain,
    Gauges,
    Output,
    Plate,
    Resolution,
    Scene,
    SceneError,
    Wavemaker,
    apply_overrides,
    load_scene,
    scene_from_dict,
    scene_to_dict,
    write_resolved,
)

FULL_TOML = """\
name = "flume-B_01"

[domain]
length = 30
height = 0.35
depth = 0.2

[resolution]
dp = 0.01
coefh = 1.2

[fluid]
rho0 = 1000.0
coefsound = 12.0
nu = 1e-6
gravity = 9.81
gamma = 7.0

[physics]
kernel = "wendland"
viscosity = "laminar+artificial"
alpha = 0.02
density_filter = "shepard"
filter_every = 20
xsph = 0.0
density_diffusion = "molteni"
delta = 0.1

[time]
end = 10.0
cfl = 0.25
dt_min = 1e-9

[wavemaker]
kind = "goring_piston"
height = 0.03
klambda = 3.8

[plate]
position = "C"
start = 8.0
length = 4.0
thickness = 0.02

[gauges]
x = [6, 10.5, 14]
interval = 0.02

[output]
interval = 0.05
vtu = false
"""


def _with(section: str, **values: Any) -> dict[str, Any]:
    return {section: values}


def test_defaults_from_empty_dict() -> None:
    scene = scene_from_dict({})
    assert scene == Scene()
    assert scene.name == "solitary_flume"
    assert scene.domain == Domain(length=30.0, height=0.35, depth=0.2)
    assert scene.resolution == Resolution(dp=0.02, coefh=2.0)
    assert scene.physics.viscosity == "laminar"
    assert scene.output == Output(interval=0.1, vtu=True)
    assert scene.wavemaker is None and scene.plate is None and scene.gauges is None
    hash(scene)  # frozen all the way down


def test_empty_optional_sections_take_defaults() -> None:
    scene = scene_from_dict({"wavemaker": {}, "plate": {}, "gauges": {}})
    assert scene.wavemaker == Wavemaker()
    assert scene.plate == Plate(position="B", start=8.0, length=4.0, thickness=0.02)
    assert scene.gauges == Gauges(x=(6.0, 10.0, 14.0), interval=0.01)


def test_full_file_round_trip(tmp_path: Path) -> None:
    src = tmp_path / "scene.toml"
    src.write_text(FULL_TOML)
    scene = load_scene(src)
    assert scene.name == "flume-B_01"
    assert scene.domain.length == 30.0 and isinstance(scene.domain.length, float)
    assert scene.gauges is not None and scene.gauges.x == (6.0, 10.5, 14.0)
    assert all(isinstance(x, float) for x in scene.gauges.x)
    assert scene.physics.filter_every == 20
    assert scene.output.vtu is False

    out = tmp_path / "resolved.toml"
    write_resolved(scene, out)
    assert load_scene(out) == scene
    assert scene_from_dict(scene_to_dict(scene)) == scene
    leftovers = sorted(p.name for p in tmp_path.iterdir())
    assert leftovers == ["resolved.toml", "scene.toml"]  # no temp file left behind


def test_write_resolved_fills_defaults(tmp_path: Path) -> None:
    out = tmp_path / "resolved.toml"
    write_resolved(scene_from_dict({"gauges": {"x": [5]}}), out)
    data = tomllib.loads(out.read_text())
    assert data["resolution"] == {"dp": 0.02, "coefh": 2.0, "precision": "float64"}
    assert data["gauges"] == {"x": [5.0], "interval": 0.01}
    assert "plate" not in data and "wavemaker" not in data
    write_resolved(Scene(), out)  # overwrite in place
    assert "gauges" not in tomllib.loads(out.read_text())


def test_scene_to_dict_is_plain() -> None:
    data = scene_to_dict(scene_from_dict({"gauges": {}}))
    assert data["gauges"]["x"] == [6.0, 10.0, 14.0]
    assert "plate" not in data
    assert data["physics"] == scene_to_dict(Scene())["physics"]


@pytest.mark.parametrize(
    ("override", "section", "key", "expected"),
    [
        ("resolution.dp=0.01", "resolution", "dp", 0.01),
        ("physics.viscosity=artificial", "physics", "viscosity", "artificial"),
        (
            "physics.viscosity = laminar+artificial",
            "physics",
            "viscosity",
            "laminar+artificial",
        ),
        ('physics.kernel="wendland"', "physics", "kernel", "wendland"),
        ("gauges.x=[6,10]", "gauges", "x", (6.0, 10.0)),
        ("physics.filter_every=5", "physics", "filter_every", 5),
        ("output.vtu=false", "output", "vtu", False),
        ("domain.length=20", "domain", "length", 20.0),
    ],
)
def test_overrides(override: str, section: str, key: str, expected: object) -> None:
    scene = scene_from_dict(apply_overrides({}, [override]))
    assert getattr(getattr(scene, section), key) == expected


def test_override_top_level_name_and_later_wins() -> None:
    data = apply_overrides({"name": "a"}, ["name=run-2", "time.end=1", "time.end=2"])
    scene = scene_from_dict(data)
    assert scene.name == "run-2" and scene.time.end == 2.0


def test_override_creates_optional_section() -> None:
    scene = scene_from_dict(apply_overrides({}, ["plate.position=D"]))
    assert scene.plate == Plate(position="D")
    scene = scene_from_dict(apply_overrides({}, ["plate.position=0.15"]))
    assert scene.plate == Plate(position=0.15)


def test_override_does_not_mutate_input() -> None:
    data = {"physics": {"kernel": "cubic"}}
    apply_overrides(data, ["physics.kernel=wendland", "plate.start=1"])
    assert data == {"physics": {"kernel": "cubic"}}


def test_load_scene_with_overrides(tmp_path: Path) -> None:
    src = tmp_path / "scene.toml"
    src.write_text(FULL_TOML)
    scene = load_scene(src, ["resolution.dp=0.02", "gauges.x=[1.5]"])
    assert scene.resolution.dp == 0.02 and scene.gauges == Gauges((1.5,), 0.02)


@pytest.mark.parametrize(
    ("override", "match"),
    [
        ("physics.viscosityy=laminar", r"physics\.viscosityy.*alpha"),
        ("nosuch.key=1", r"'nosuch'.*top-level.*domain"),
        ("nosuch=1", r"'nosuch'.*top-level"),
        ("a.b.c=1", r"section\.key=value"),
        ("resolution.dp", r"section\.key=value"),
    ],
)
def test_override_errors(override: str, match: str) -> None:
    with pytest.raises(SceneError, match=match):
        apply_overrides({}, [override])


def test_unknown_keys() -> None:
    with pytest.raises(SceneError, match=r"'colour'.*top-level keys: name, domain"):
        scene_from_dict({"colour": "blue"})
    with pytest.raises(SceneError, match=r"'physics\.viscosityy'.*\[physics\].*kernel"):
        scene_from_dict(_with("physics", viscosityy="laminar"))


@pytest.mark.parametrize(
    ("data", "match"),
    [
        (
            _with("resolution", dp="abc"),
            r"resolution\.dp: expected a number, got 'abc' \(str\)",
        ),
        (_with("resolution", dp=True), r"resolution\.dp: expected a number"),
        (_with("physics", filter_every=2.5), r"physics\.filter_every: expected an int"),
        (_with("physics", kernel=3), r"physics\.kernel: expected a string"),
        (_with("output", vtu="yes"), r"output\.vtu: expected a boolean"),
        (_with("gauges", x=6.0), r"gauges\.x: expected a non-empty list"),
        (_with("gauges", x=[]), r"gauges\.x: expected a non-empty list"),
        (_with("gauges", x=[6, "b"]), r"gauges\.x\[1\]: expected a number"),
        (_with("plate", position="E"), r"plate\.position = 'E': must be 'A'"),
        ({"domain": 3}, r"domain: expected a table"),
        ({"name": 5}, r"name: expected a string"),
    ],
)
def test_wrong_type(data: dict[str, Any], match: str) -> None:
    with pytest.raises(SceneError, match=match):
        scene_from_dict(data)


@pytest.mark.parametrize(
    ("data", "match"),
    [
        (_with("resolution", dp=-0.01), r"resolution\.dp = -0\.01: must be > 0"),
        (
            _with("resolution", coefh=5),
            r"resolution\.coefh = 5: must be >= 0\.5 and <= 3",
        ),
        (
            _with("resolution", dp=float("inf")),
            r"resolution\.dp = inf: must be a finite number",
        ),
        (_with("time", cfl=0.0), r"time\.cfl = 0\.0: must be > 0 and <= 1"),
        (_with("physics", xsph=1.5), r"physics\.xsph"),
        (_with("physics", filter_every=0), r"physics\.filter_every = 0: must be >= 1"),
        (
            _with("physics", viscosity="sps"),
            r"physics\.viscosity = 'sps'.*'artificial'",
        ),
        (_with("fluid", gamma=0.5), r"fluid\.gamma"),
        (_with("domain", depth=0.4), r"domain\.depth = 0\.4: must be < domain\.height"),
        (_with("wavemaker", height=0.2), r"wavemaker\.height = 0\.2: must be < domain"),
        ({"name": "my flume"}, r"name = 'my flume'"),
        ({"name": ""}, r"name = ''"),
    ],
)
def test_out_of_range(data: dict[str, Any], match: str) -> None:
    with pytest.raises(SceneError, match=match):
        scene_from_dict(data)


def test_dp_too_coarse() -> None:
    assert scene_from_dict(_with("resolution", dp=0.05)).resolution.dp == 0.05
    with pytest.raises(SceneError, match=r"resolution\.dp = 0\.06: too coarse"):
        scene_from_dict(_with("resolution", dp=0.06))


def test_gauge_outside_domain() -> None:
    with pytest.raises(SceneError, match=r"gauges\.x = \[6\.0, 40\.0\]: 40 .*< domain"):
        scene_from_dict(_with("gauges", x=[6, 40]))
    with pytest.raises(SceneError, match=r"gauges\.x = \[0\.0\]"):
        scene_from_dict(_with("gauges", x=[0]))


def test_plate_past_end() -> None:
    with pytest.raises(SceneError, match=r"plate\.length = 4\.0: .* = 32 exceeds"):
        scene_from_dict(_with("plate", start=28.0))
    assert scene_from_dict(_with("plate", start=26.0)).plate == Plate(start=26.0)


@pytest.mark.parametrize(
    ("position", "bottom", "top"),
    [
        ("A", 0.0, 0.02),
        ("B", 0.08, 0.1),
        ("C", 0.13, 0.15),
        ("D", 0.18, 0.2),
        (0.3, 0.28, 0.3),
    ],
)
def test_plate_heights(position: str | float, bottom: float, top: float) -> None:
    scene = scene_from_dict(_with("plate", position=position))
    assert scene.plate is not None
    assert scene.plate.z_bottom(scene.domain.depth) == pytest.approx(bottom)
    assert scene.plate.z_top(scene.domain.depth) == pytest.approx(top)


@pytest.mark.parametrize(
    ("plate", "match"),
    [
        ({"position": 0.01}, r"plate\.position = 0\.01: .*below the bed"),
        ({"position": 0.4}, r"plate\.position = 0\.4: .*above domain\.height"),
        ({"position": "B", "thickness": 0.15}, r"plate\.position = 'B'.*below"),
    ],
)
def test_plate_position_limits(plate: dict[str, Any], match: str) -> None:
    with pytest.raises(SceneError, match=match):
        scene_from_dict({"plate": plate})


def test_wavemaker_kind_none() -> None:
    assert scene_from_dict(_with("wavemaker", kind="none")).wavemaker is None
    assert (
        scene_from_dict(
            apply_overrides({"wavemaker": {}}, ["wavemaker.kind=none"])
        ).wavemaker
        is None
    )
    with pytest.raises(SceneError, match=r"wavemaker\.kind = 'solitary'"):
        scene_from_dict(_with("wavemaker", kind="solitary"))


README = Path(__file__).parents[1] / "README.md"


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match=r"nope\.toml.*not found"):
        load_scene(tmp_path / "nope.toml")


def test_bad_toml_and_bad_value_name_the_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[domain\nlength = 1\n")
    with pytest.raises(SceneError, match=r"bad\.toml: invalid TOML"):
        load_scene(bad)
    bad.write_text("[resolution]\ndp = -1\n")
    with pytest.raises(SceneError, match=r"bad\.toml: resolution\.dp = -1"):
        load_scene(bad)


def test_ghost_node_walls_need_a_density_filter() -> None:
    with pytest.raises(SceneError, match=r"physics\.boundary = 'mdbc': needs a density filter"):
        scene_from_dict(_with("physics", density_filter="none"))
    assert scene_from_dict(_with("physics", density_filter="none", boundary="dbc"))


@pytest.mark.parametrize("dp, filled", [(0.03, "0.21 m"), (0.015, "0.195 m")])
def test_a_spacing_that_does_not_divide_the_depth_is_refused_with_the_nearest_that_do(dp,
                                                                                      filled):
    """The lattice holds whole spacings: dp = 0.03 would fill the 0.2 m flume to 0.21 m."""
    from sphwave.scene import load_scene

    with pytest.raises(SceneError) as err:
        load_scene("cases/solitary_plate.toml", [f"resolution.dp={dp}"])
    text = str(err.value)
    assert f"resolution.dp = {dp}" in text and "domain.depth = 0.2 m" in text
    assert filled in text
    nearest = [float(v) for v in text.rsplit(": ", 1)[1].split(" and ")]
    assert nearest[0] < dp < nearest[1]
    for v in nearest:  # each one, as printed: the depth to well within dp/10, the length
        assert abs(round(0.2 / v) * v - 0.2) < 1e-3 * v  # to 1e-5 of itself (the check's)
        assert abs(round(18.0 / v) * v - 18.0) < 1e-5 * 18.0
        load_scene("cases/solitary_plate.toml", [f"resolution.dp={v!r}"])


def test_a_scene_is_validated_whenever_it_is_made_also_by_replace():
    import dataclasses

    from sphwave.scene import load_scene

    scene = load_scene("cases/solitary_flume_short.toml")
    with pytest.raises(SceneError, match="time.end"):
        dataclasses.replace(scene, time=dataclasses.replace(scene.time, end=-1.0))
    with pytest.raises(SceneError, match="resolution.dp"):
        dataclasses.replace(scene, resolution=dataclasses.replace(scene.resolution, dp=0.03))
