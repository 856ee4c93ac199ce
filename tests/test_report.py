"""`sphwave report`: runs its parts, reuses finished runs, and names one commit or says
which runs are from another."""

import pytest

from sphwave.cli import main
from sphwave.scene import SceneError, scene_from_dict
from sphwave.studies.report import PARTS, Part, report
from sphwave.studies.runs import RunSpec


def tank_part(name="tank"):
    def specs(outroot):
        scene = scene_from_dict({"name": "tank", "domain": {"length": 0.4},
                                 "resolution": {"dp": 0.04}, "time": {"end": 0.01},
                                 "output": {"interval": 0.01, "vtu": False}})
        return [RunSpec(scene, outroot / name / "run", {"case": "tank"})]

    return Part(name, "A tiny tank", "seconds", specs,
                lambda rows: [f"| {r['case']} | {r['steps']} |" for r in rows])


def test_report_runs_reuses_and_names_the_commit(tmp_path):
    parts = {"tank": tank_part(), "later": tank_part("later")}
    path = report(tmp_path, only=["tank"], progress=False, parts=parts)
    text = path.read_text()
    assert "Every number below comes from runs of commit" in text and " cores, " in text
    assert "| tank |" in text
    assert "Not run on this commit: `sphwave report OUTROOT --only later`" in text
    log = tmp_path / "tank" / "run" / "run.log"
    first = log.read_text()
    report(tmp_path, only=["tank"], progress=False, parts=parts)  # reused, not rerun
    assert log.read_text() == first


def test_report_flags_runs_from_another_commit(tmp_path):
    """Two parts run here, one run rewritten as if from another commit: the report names the
    commit most runs come from and flags the other part."""
    parts = {"tank": tank_part(), "later": tank_part("later")}
    report(tmp_path, progress=False, parts=parts)
    resolved = tmp_path / "later" / "run" / "scene.resolved.toml"
    lines = resolved.read_text().splitlines()
    lines = [("# git_commit: 0123456789abcdef" if x.startswith("# git_commit:") else x)
             for x in lines]
    resolved.write_text("\n".join(lines) + "\n")
    parts["third"] = tank_part("third")
    report(tmp_path, only=["third"], progress=False, parts=parts)
    text = report(tmp_path, analyse_only=True, progress=False, parts=parts).read_text()
    assert "runs from other commits: 0123456789ab" in text
    assert text.count("runs from other commits") == 1
    assert "from runs of commit `0123456789abcdef`" not in text


def test_report_refuses_an_unknown_part(tmp_path):
    with pytest.raises(SceneError, match="unknown part; the parts are flume, ladder, waves, still"):
        report(tmp_path, only=["plates"], progress=False)


def test_the_real_parts_resolve_their_scenes(tmp_path, capsys):
    """With nothing run, every real part builds its runs' scenes and says it was not run."""
    assert main(["report", str(tmp_path), "--analyse-only"]) == 0
    text = (tmp_path / "validation.md").read_text()
    for name in PARTS:
        assert f"--only {name}`" in text


def test_a_part_s_figures_are_drawn_from_its_runs_and_linked(tmp_path):
    """The figure function gets the finished runs; the report links what it drew, and
    `--docs`-style readers find it under OUTROOT/figures."""
    import dataclasses

    seen = []

    def figures(specs, rows, folder):
        seen.append([r["steps"] for r in rows])
        path = folder / "tank.png"
        path.write_bytes(b"png")
        return [(path, "the tank")]

    parts = {"tank": dataclasses.replace(tank_part(), figures=figures)}
    text = report(tmp_path, progress=False, parts=parts).read_text()
    assert "![the tank](figures/tank.png)" in text
    assert (tmp_path / "figures" / "tank.png").read_bytes() == b"png"
    assert len(seen) == 1 and seen[0][0] > 0
