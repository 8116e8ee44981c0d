from pathlib import Path

import pytest

from hopperfoam.cli import main


def test_help_explains_every_subcommand(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for cmd in ("mesh", "case", "run", "analyze", "all", "clean", "sweep", "vtk", "env"):
        assert cmd in out


@pytest.mark.parametrize("cmd", ["mesh", "case", "all"])
def test_subcommand_help_lists_scene_options(cmd, capsys):
    with pytest.raises(SystemExit):
        main([cmd, "--help"])
    out = capsys.readouterr().out
    for opt in ("--alpha", "--level", "--mesher", "--R", "--set", "--out"):
        assert opt in out


@pytest.mark.parametrize("args,param", [
    (["--alpha", "5"], "alpha_deg"),
    (["--alpha", "95"], "alpha_deg"),
    (["--R", "0.2"], "R_m"),
    (["--set", "granular.phi_0=0.7"], "phi_0"),
    (["--set", "geometry.fill_height_m=-1"], "fill_height_m"),
    (["--set", "granular.nonsense=1"], "nonsense"),
])
def test_invalid_scene_gives_clear_error_and_writes_nothing(tmp_path, capsys, args, param):
    out = tmp_path / "case"
    assert main(["case", *args, "--out", str(out)]) == 2
    assert param in capsys.readouterr().err
    assert not out.exists()


def test_run_on_a_non_case_directory_fails_clearly(tmp_path, capsys):
    assert main(["run", str(tmp_path)]) == 2
    assert "not a hopperfoam case" in capsys.readouterr().err


@pytest.mark.parametrize("cmd", ["mesh", "case", "run", "analyze", "clean", "all", "sweep", "vtk", "env"])
def test_every_option_has_help(cmd):
    import argparse

    from hopperfoam.cli import build_parser

    subparsers = next(a for a in build_parser()._actions
                      if isinstance(a, argparse._SubParsersAction))
    for action in subparsers.choices[cmd]._actions:
        if action.dest != "help":
            assert action.help, f"{cmd} {action.option_strings or action.dest} has no help"


def test_all_resumes_only_an_unfinished_run_of_the_same_scene(tmp_path):
    import json

    from hopperfoam.case import SCENE_JSON
    from hopperfoam.cli import _resumable
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "c"
    assert not _resumable(case, scene)  # nothing there
    (case / "0").mkdir(parents=True)
    (case / "0" / "U.particles").write_text("x")
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    assert not _resumable(case, scene)  # no time after 0 yet
    (case / "0.1").mkdir()
    (case / "0.1" / "U.particles").write_text("x")
    assert _resumable(case, scene)
    other = scene.with_overrides(granular={"specularity": 0.2})
    assert not _resumable(case, other)  # another scene: start again


def test_all_resume_keeps_a_finished_run_of_the_same_scene_only(tmp_path, capsys):
    import json

    from hopperfoam.case import SCENE_JSON
    from hopperfoam.cli import _finished
    from hopperfoam.report import RESULTS_JSON
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "c"
    case.mkdir()
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    assert not _finished(case, scene)  # not analysed yet
    (case / RESULTS_JSON).write_text("{}")
    assert _finished(case, scene)
    assert not _finished(case, scene.with_overrides(granular={"specularity": 0.2}))
    # the sweep's --resume passes through `all --resume`: nothing is run again
    assert main(["all", "--level", "smoke", "--calibration", "none", "--resume",
                 "--out", str(case)]) == 0
    assert "finished run of this scene: kept" in capsys.readouterr().out


@pytest.mark.parametrize("from_fill", [False, True])
def test_all_force_starts_from_the_run_it_replaces_unless_from_fill(tmp_path, monkeypatch,
                                                                    capsys, from_fill):
    import json

    from hopperfoam import cli, run
    from hopperfoam.case import SCENE_JSON
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "sweep" / "c"
    case.mkdir(parents=True)
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    (case / "results.json").write_text('{"steady": true}')
    written = {}

    class Rep:
        cells = 1

    def fake_write(s, out):
        written["scene"] = s
        Path(out).mkdir(parents=True)
        return Rep()

    monkeypatch.setattr(cli.case_mod, "write", fake_write)
    monkeypatch.setattr(run, "run", lambda out: None)
    monkeypatch.setattr(cli, "_analyze", lambda out, wall: None)
    assert main(["all", "--level", "smoke", "--calibration", "none", "--force",
                 "--out", str(case), *(["--from-fill"] if from_fill else [])]) == 0
    kept = tmp_path / "sweep" / "previous" / "c"
    if from_fill:
        assert written["scene"].run.start_from == "" and not kept.exists()
    else:
        assert written["scene"].run.start_from == str(kept.resolve())
        assert (kept / "results.json").exists()
        assert "a developed start" in capsys.readouterr().out
