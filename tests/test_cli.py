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
