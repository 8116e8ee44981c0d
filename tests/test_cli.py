# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
from pathlib import Path

import pytest
from conftest import needs_openfoam

from hopperfoam.cli import main

TRAILER = "x\n// " + "*" * 73 + " //\n"
"""A field file's closing line (what run.written_whole looks for)."""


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


@pytest.mark.parametrize("cmd", ["mesh", "case", "run", "analyze", "clean", "all", "sweep", "vtk",
                                 "env", "report", "stability", "box", "calibrate"])
def test_every_option_has_help(cmd):
    import argparse

    from hopperfoam.cli import build_parser

    subparsers = next(a for a in build_parser()._actions
                      if isinstance(a, argparse._SubParsersAction))
    for action in subparsers.choices[cmd]._actions:
        if action.dest != "help":
            assert action.help, f"{cmd} {action.option_strings or action.dest} has no help"


def _one_line_error(capsys, *parts):
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err and len(err.splitlines()) == 1, err
    for p in parts:
        assert p in err, err
    return err


def test_a_text_in_a_numeric_set_value_is_one_line(tmp_path, capsys):
    assert main(["case", "--out", str(tmp_path / "c"), "--calibration", "none",
                 "--set", "material.e_n=abc"]) == 2
    _one_line_error(capsys, "material.e_n = 'abc': expected a number")
    assert not (tmp_path / "c").exists()


@pytest.mark.parametrize("text, words", [
    ("[granular\nFr0_Pa = ", ["cal.toml", "not valid TOML"]),
    ('[granular]\nFr0_Pa = "high"\n', ["granular.Fr0_Pa = 'high'", "expected a number"]),
    ("[geometry]\nR_m = 0.01\n", ["cal.toml", "no [granular] table"]),
    (None, ["cal.toml", "a directory"]),
])
def test_a_bad_calibration_file_is_one_line(tmp_path, capsys, text, words):
    path = tmp_path / "cal.toml"
    if text is None:
        path.mkdir()
    else:
        path.write_text(text)
    assert main(["case", "--out", str(tmp_path / "c"), "--calibration", str(path)]) == 2
    _one_line_error(capsys, *words)


def test_a_corrupt_scene_json_is_one_line(tmp_path, capsys):
    case = tmp_path / "c"
    case.mkdir()
    (case / "scene.json").write_text('{"geometry": {"alpha_deg": 3')
    assert main(["run", str(case)]) == 2
    _one_line_error(capsys, "scene.json: not valid JSON")


def test_a_full_disk_is_one_line(tmp_path, capsys, monkeypatch):
    import errno

    from hopperfoam import pipeline

    def full(scene, out):
        raise OSError(errno.ENOSPC, "No space left on device", str(out))

    monkeypatch.setattr(pipeline.case_mod, "write", full)
    assert main(["case", "--out", str(tmp_path / "c"), "--calibration", "none"]) == 2
    _one_line_error(capsys, "No space left on device", str(tmp_path / "c"), "free space")


def test_case_warns_when_the_run_ends_before_the_steady_window(tmp_path, capsys, monkeypatch):
    from hopperfoam import pipeline

    class Rep:
        cells = 1

    monkeypatch.setattr(pipeline.case_mod, "write", lambda scene, out: (Path(out).mkdir(), Rep())[1])
    assert main(["case", "--out", str(tmp_path / "c"), "--calibration", "none",
                 "--set", "run.end_time_s=0.5"]) == 0
    assert "shorter than the steady window (1.5 s)" in capsys.readouterr().err


def test_report_on_a_corrupt_results_json_is_one_line(tmp_path, capsys):
    case = tmp_path / "sweep" / "alpha90_fine"
    case.mkdir(parents=True)
    (case / "results.json").write_text('{"alpha_deg": 90, "W_g_s": 13')
    assert main(["report", str(tmp_path / "sweep")]) == 2
    _one_line_error(capsys, "results.json: not valid JSON", "hopperfoam analyze")


def test_the_help_examples_parse_into_valid_scenes():
    """Each `hopperfoam all/case` example of --help makes a scene whose run can end
    with a measured W (the old example stopped before the steady window: exit 2)."""
    import shlex

    from hopperfoam.cli import EPILOG, build_parser, layers_from_args

    text = EPILOG.replace("\\\n", " ")
    examples = [ln.split("#")[0].split("&&")[0].strip() for ln in text.splitlines()
                if ln.strip().startswith(("hopperfoam all", "hopperfoam case"))]
    assert examples
    for ex in examples:
        args = build_parser().parse_args(shlex.split(ex)[1:])
        scene = layers_from_args(args).compose()[0]
        assert not scene.run.stop_when_steady or scene.run.end_time_s >= scene.run.min_window_s, ex


def test_resume_with_a_corrupt_run_json_is_one_line(tmp_path, capsys):
    import json

    from hopperfoam.scene import Scene

    case = tmp_path / "c"
    for t in ("0", "0.1"):
        (case / t).mkdir(parents=True)
        (case / t / "U.particles").write_text(TRAILER)
    (case / "scene.json").write_text(json.dumps(Scene().to_dict()))
    (case / "run.json").write_text('{"status": "fail')
    assert main(["run", str(case), "--resume"]) == 2
    _one_line_error(capsys, "run.json: not valid JSON")


@pytest.mark.parametrize("record, text, words", [
    ("run.json", "{}", ["run.json: no status", "not a run record"]),
    ("scene.json", "{}", ["scene.json: no geometry", "not a scene record"]),
])
def test_analyze_with_a_damaged_record(tmp_path, capsys, record, text, words):
    """A damaged run.json or scene.json is refused in one line."""
    import json

    from hopperfoam.scene import Scene

    case = tmp_path / "c"
    case.mkdir()
    (case / "scene.json").write_text(json.dumps(Scene().to_dict()))
    (case / "run.json").write_text(json.dumps({
        "status": "endTime", "reason": "r", "solver": "s", "wall_time_s": 1.0,
        "sim_time_s": 0.1, "time_steps": 1}))
    (case / record).write_text(text)
    assert main(["analyze", str(case)]) == 2
    _one_line_error(capsys, *words)


def test_analyze_writes_a_damaged_results_json_anew(tmp_path, capsys, smoke_run):
    import json
    import shutil

    source, _, results = smoke_run
    case = tmp_path / "c"
    shutil.copytree(source, case)
    (case / "results.json").write_text('{"a": 1, x')
    assert main(["analyze", str(case)]) == 0
    assert "results.json: not valid JSON" in (err := capsys.readouterr().err)
    assert "writes it anew" in err
    assert json.loads((case / "results.json").read_text())["W_g_s"] == results["W_g_s"]


def test_a_re_analysis_that_cannot_fit_the_profiles_keeps_no_stale_fits(tmp_path, capsys,
                                                                        smoke_run):
    # issue 42 item 1: results.json was merged into the old one, so phi_c, a, b and
    # gamma kept their old values beside a new profiles_error; outlet_profile.csv stayed
    import json
    import shutil

    from hopperfoam.layout import OUTLET_CSV

    source, _, results = smoke_run
    if "phi_c" not in results:
        pytest.skip("the smoke run has no outlet fits to go stale")
    case = tmp_path / "c"
    shutil.copytree(source, case)
    assert (case / OUTLET_CSV).exists()
    for mean in case.glob("*/*Mean"):
        mean.unlink()
    assert main(["analyze", str(case)]) == 0
    err = capsys.readouterr().err
    assert "no outlet profiles" in err and "left out of results.json" in err
    new = json.loads((case / "results.json").read_text())
    assert "profiles_error" in new and new["W_g_s"] == results["W_g_s"]
    assert not {"phi_c", "a", "b", "gamma_integral"} & set(new)
    assert not (case / OUTLET_CSV).exists()


@pytest.mark.parametrize("field", ["alpha.particles", "alpha.particlesMean"])
def test_analyze_sets_a_cut_field_aside_and_analyses_the_times_before(tmp_path, capsys,
                                                                      smoke_run, field):
    # issue 42 item 3: `truncate -s 50% C/0.6/alpha.particles; analyze C` was a
    # PyFoamParserError traceback (and the same for a mean field inside the window)
    import json
    import shutil

    from hopperfoam.folder import time_dirs

    source, _, _ = smoke_run
    case = tmp_path / "c"
    shutil.copytree(source, case)
    last = time_dirs(case)[-1]
    f = last / field
    if not f.exists():
        pytest.skip(f"the smoke run wrote no {field} at {last.name}")
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    code = main(["analyze", str(case)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert f"time {last.name} has a file that was not written whole" in err
    assert (case / "corrupt" / last.name / field).exists() and not last.exists()
    assert code == 0, err
    assert json.loads((case / "results.json").read_text())["W_g_s"] > 0


def test_analyze_of_a_series_cut_mid_line_reads_the_whole_lines(tmp_path, capsys, smoke_run):
    # issue 42 item 4: `truncate -s 66% .../surfaceFieldValue.dat` gave a numpy traceback
    import json
    import shutil

    source, _, results = smoke_run
    case = tmp_path / "c"
    shutil.copytree(source, case)
    dat = case / "postProcessing" / "solidsOutlet" / "0" / "surfaceFieldValue.dat"
    text = dat.read_text()
    cut = int(0.66 * len(text))
    while text[cut - 1] == "\n":  # mid-line, as a kill during a write leaves it
        cut -= 1
    dat.write_text(text[:cut])
    whole = sum(1 for line in text[:cut].splitlines()[:-1] if not line.startswith("#"))
    code = main(["analyze", str(case)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "its last line" in err and f"read the {whole} whole lines before it" in err
    if code == 0:  # a window still long enough: W over the lines that are whole
        assert json.loads((case / "results.json").read_text())["W_g_s"] > 0
    else:
        assert code == 2 and "shorter than the steady window" in err


def test_all_resume_on_a_damaged_scene_json_names_it(tmp_path, capsys):
    case = tmp_path / "c"
    (case / "0.1").mkdir(parents=True)
    (case / "scene.json").write_text("{}")
    assert main(["all", "--level", "smoke", "--calibration", "none", "--resume",
                 "--out", str(case)]) == 2
    err = _one_line_error(capsys, "scene.json: no geometry")
    assert "another scene" not in err


def test_a_case_records_each_fields_value_and_source(tmp_path, capsys, monkeypatch):
    """scene.compose: defaults, then the parameter set, then the options, then --set;
    parameters.json names the source of every field, and the case says which layers."""
    import json

    from hopperfoam import pipeline
    from hopperfoam.scene import Scene

    class Rep:
        cells = 1

    monkeypatch.setattr(pipeline.case_mod, "write", lambda scene, out: (Path(out).mkdir(), Rep())[1])
    cal = tmp_path / "cal.toml"
    cal.write_text("[granular]\nFr0_Pa = 0.2\nphi_min = 0.51\n")
    out = tmp_path / "c"
    assert main(["case", "--alpha", "30", "--out", str(out), "--calibration", str(cal),
                 "--set", "granular.phi_min=0.53"]) == 0
    table = json.loads((out / "parameters.json").read_text())
    assert table["granular.Fr0_Pa"] == {"value": 0.2, "source": f"parameter set {cal}"}
    assert table["granular.phi_min"] == {"value": 0.53, "source": "--set"}  # --set wins
    assert table["geometry.alpha_deg"]["source"] == "option"
    assert table["material.e_n"] == {"value": Scene().material.e_n, "source": "default"}
    assert len(table) == sum(len(vars(getattr(Scene(), g))) for g in
                             ("geometry", "material", "granular", "numerics", "run"))
    assert "+ parameter set" in capsys.readouterr().out


def test_no_options_run_the_scene_defaults(tmp_path, monkeypatch):
    """Scene() is what `hopperfoam case` runs with no options: no parameter set is
    layered on unless --calibration names one (validation/prediction/calibrated.toml included)."""
    import json

    from hopperfoam import pipeline
    from hopperfoam.cli import build_parser, layers_from_args
    from hopperfoam.scene import Scene, compose

    class Rep:
        cells = 1

    assert layers_from_args(build_parser().parse_args(["case"])).compose()[0] == Scene()
    assert compose()[0] == Scene()
    written = {}
    monkeypatch.setattr(pipeline.case_mod, "write",
                        lambda scene, out: (written.update(scene=scene), Path(out).mkdir(), Rep())[2])
    assert main(["case", "--out", str(tmp_path / "c")]) == 0
    assert written["scene"] == Scene()
    table = json.loads((tmp_path / "c" / "parameters.json").read_text())
    assert {e["source"] for k, e in table.items() if k not in ("geometry.alpha_deg",
                                                               "numerics.level")} == {"default"}


@pytest.mark.parametrize("args, message", [
    (["-j", "0"], "-j 0: the cases at once must be 1 or more"),
    (["-j", "-1"], "-j -1: the cases at once must be 1 or more"),
    (["--np", "0"], "--np 0: the cores per case must be 1 or more"),
    (["--alpha", "90", "90"], "--alpha 90 90: 90 given twice"),
    (["--alpha", "90", "--R", "0.01", "0.015", "0.01"], "--R 0.01 0.015 0.01: 0.01 given twice"),
])
def test_sweep_refuses_bad_counts_and_repeated_values_at_once(tmp_path, capsys, args, message):
    # issue 28 item 4: -j -1 hung, --np 0 was a ZeroDivisionError, --alpha 90 90 raced
    assert main(["sweep", "--level", "smoke", "--work", str(tmp_path / "w"), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "w").exists()


def test_shape_option_of_one_case_and_of_a_sweep():
    from hopperfoam.cli import build_parser, layers_from_args

    parser = build_parser()
    for argv in (["case", "--shape", "wedge"], ["sweep", "--shape", "wedge"]):
        args = parser.parse_args(argv)
        if argv[0] == "sweep":  # the sweep adds the angle per case
            args.alpha = 30.0
            args.R = None
        scene = layers_from_args(args).compose()[0]
        assert scene.geometry.shape == "wedge"
        assert scene.case_name().endswith("_wedge")
    with pytest.raises(SystemExit):
        parser.parse_args(["case", "--shape", "hexagon"])


@pytest.mark.parametrize("value", ["-1", "nan", "inf", "0"])
def test_box_refuses_a_shear_rate_that_is_not_positive_and_finite(value, tmp_path, capsys):
    # issue 42 item 6: -1 and nan gave a ValueError traceback, inf reached OpenFOAM
    with pytest.raises(SystemExit) as e:
        main(["box", "--gamma-dot", value, "--work", str(tmp_path / "b")])
    assert e.value.code == 2
    assert f"--gamma-dot: '{value}': give a positive finite number" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


@needs_openfoam
def test_a_case_path_with_a_non_ascii_letter_under_the_posix_locale(tmp_path):
    # issue 42 item 7: LC_ALL=POSIX PYTHONUTF8=0 and /tmp/ü/c was a UnicodeDecodeError
    import os
    import subprocess
    import sys

    out = tmp_path / "ü" / "c"
    env = {**os.environ, "LC_ALL": "POSIX", "PYTHONUTF8": "0"}
    exe = Path(sys.executable).with_name("hopperfoam")
    p = subprocess.run([str(exe), "case", "--alpha", "90", "--level", "smoke", "--out", str(out)],
                       env=env, capture_output=True)
    assert p.returncode == 0, p.stderr.decode("utf-8", "replace")[-2000:]
    assert b"Traceback" not in p.stderr and (out / "scene.json").exists()


@needs_openfoam
def test_a_failed_check_mesh_says_why_although_the_case_folder_is_removed(tmp_path, capsys):
    # issue 42 item 10: "checkMesh failed: see .../log.checkMesh" in a folder removed
    out = tmp_path / "c"
    assert main(["case", "--alpha", "90", "--level", "smoke", "--out", str(out),
                 "--set", "geometry.tube_length_m=1e-6"]) == 2
    err = capsys.readouterr().err
    assert "***High aspect ratio cells found" in err and "the case was not written" in err
    assert not out.exists()


def test_an_end_time_openfoam_cannot_read_is_refused_at_input(tmp_path, capsys):
    # issue 42 item 10: run.end_time_s=1e308 reached gmshToFoam's reading of sceneDict
    assert main(["case", "--alpha", "90", "--level", "smoke", "--out", str(tmp_path / "c"),
                 "--set", "run.end_time_s=1e308"]) == 2
    assert "end_time_s = 1e+308 s: beyond 100000 s" in capsys.readouterr().err


def test_the_3d_mesher_message_names_a_fix_every_command_takes(tmp_path, capsys):
    # issue 42 item 13: `sweep --set numerics.mesh_3d=true` said "use --3d", which sweep
    # does not accept
    assert main(["sweep", "--level", "smoke", "--alpha", "90", "--work", str(tmp_path / "w"),
                 "--set", "numerics.mesh_3d=true"]) == 2
    err = capsys.readouterr().err
    assert "--set numerics.mesher=quads" in err and "use --3d" not in err


def test_force_on_a_folder_that_is_not_a_case_says_force_does_not_replace_it(tmp_path, capsys):
    # issue 42 item 13: it said "or --force to replace it" when --force was given
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("x")
    assert main(["case", "--level", "smoke", "--out", str(out), "--force"]) == 2
    err = capsys.readouterr().err
    assert "is not a hopperfoam case" in err and "--force replaces only a case folder" in err
    assert "or --force to replace it" not in err and (out / "thesis.tex").exists()


def test_force_on_a_symlinked_case_names_the_link_and_the_folder(tmp_path, capsys):
    # issue 42 item 13: "Cannot call rmtree on a symbolic link"
    real = tmp_path / "real"
    real.mkdir()
    (real / "scene.json").write_text("{}")
    link = tmp_path / "link"
    link.symlink_to(real)
    assert main(["case", "--level", "smoke", "--out", str(link), "--force"]) == 2
    err = capsys.readouterr().err
    assert "is a symbolic link" in err and f"--out {real}" in err and "rmtree" not in err
    assert (real / "scene.json").exists()


@pytest.mark.parametrize("name", ['it"s', "it's", "a;b", "a{b}"])
def test_a_case_path_openfoam_cannot_name_is_refused_early(tmp_path, capsys, name):
    # issue 42 item 13: a quote or a semicolon reached OpenFOAM as an "invalid fileName"
    out = tmp_path / name / "c"
    assert main(["case", "--level", "smoke", "--out", str(out)]) == 2
    assert "which OpenFOAM cannot take in a file name" in capsys.readouterr().err
    assert not out.exists()


def test_a_relative_start_from_is_stored_resolved(tmp_path, monkeypatch):
    # issue 42 item 13: run.start_from = runs/x was stored as given and failed when read
    # from another folder
    from hopperfoam.scene import compose

    monkeypatch.chdir(tmp_path)
    scene, _ = compose(sets={"run": {"start_from": "runs/x"}})
    assert scene.run.start_from == str(tmp_path / "runs" / "x")


def test_a_lock_path_that_is_a_directory_is_named_with_the_fix(tmp_path, capsys):
    # issue 42 item 13: "Is a directory"
    from hopperfoam.lock import lock_path

    case = tmp_path / "c"
    case.mkdir()
    lock_path(case).mkdir()
    assert main(["analyze", str(case)]) == 2
    err = capsys.readouterr().err
    assert f"{lock_path(case)}, is a directory, not a lock file" in err and "rmdir" in err


def test_vtk_of_a_case_whose_latest_time_is_cut_uses_the_time_before(tmp_path, capsys,
                                                                     smoke_run):
    # issue 42 item 13: `vtk` of a truncated field left a partial VTK/
    import shutil

    from hopperfoam.folder import time_dirs

    source, _, _ = smoke_run
    case = tmp_path / "c"
    shutil.copytree(source, case, ignore=shutil.ignore_patterns("VTK"))
    times = time_dirs(case)
    f = times[-1] / "alpha.particles"
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    assert main(["vtk", str(case)]) == 0
    out = capsys.readouterr().out
    assert f"VTK of t = {times[-2].name} s, the latest time written whole" in out
    assert list((case / "VTK").glob("*.vt*"))
