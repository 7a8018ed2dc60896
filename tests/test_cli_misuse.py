"""Every misuse of every command: one line ``roadvib: error: …`` on stderr, exit 2, no traceback.

The cases are generated from the CLI's own command tree (``typer.main.get_command``), so a
new command or option is covered without editing this file. Misuse classes: unknown
option, missing argument, extra argument, unknown command (with "did you mean"), bad
choice (``--format``), bad value (a number option given text). Exit 1 stays "problems found".
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
import typer

from roadvib.cli import app, main

ROOT = typer.main.get_command(app)
REAL = str(Path(__file__).parent / "data" / "real" / "sorel-iri-profile" / "profile_1.txt")


def _leaves(cmd: Any, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any]]:
    subs = getattr(cmd, "commands", None)
    if subs:
        return [leaf for name, sub in sorted(subs.items()) for leaf in _leaves(sub, (*path, name))]
    return [(path, cmd)]


def _groups(cmd: Any, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any]]:
    subs = getattr(cmd, "commands", None)
    if not subs:
        return []
    return [(path, cmd)] + [g for name, sub in sorted(subs.items()) for g in _groups(sub, (*path, name))]


LEAVES = _leaves(ROOT)
GROUPS = _groups(ROOT)


def _long(p: Any) -> str | None:
    return next((o for o in p.opts if o.startswith("--")), None)


def _is_number(p: Any) -> bool:
    """An int or float option (typer 0.2x: ``type_descriptor``; older typer: click's ``type``)."""
    if getattr(p, "is_flag", False):
        return False
    desc = getattr(p, "type_descriptor", None)
    if desc is not None:
        return desc.annotation in (int, float, int | None, float | None)
    return getattr(getattr(p, "type", None), "name", "") in ("integer", "float")


def _filled(path: tuple[str, ...], cmd: Any, tmp: Path) -> list[str]:
    """argv with every required parameter given a well-formed dummy value."""
    argv = list(path)
    for p in cmd.params:
        if not p.required:
            continue
        value = str(tmp / f"{p.name}.csv") if p.param_type_name == "argument" or p.name in ("output", "outdir") \
            else "-1m,1m"
        argv += [value] if p.param_type_name == "argument" else [p.opts[0], value]
    return argv


def _cases(tmp: Path) -> list[tuple[str, list[str], str]]:
    """(class, argv, text the message must contain) for every command and misuse class."""
    cases: list[tuple[str, list[str], str]] = []
    for path, cmd in LEAVES:
        name = " ".join(path)
        filled = _filled(path, cmd, tmp)
        cases.append(("unknown option", [*filled, "--no-such-option"], "No such option"))
        if any(p.required for p in cmd.params):
            cases.append(("missing argument", list(path), "Missing"))
        args = [p for p in cmd.params if p.param_type_name == "argument"]
        if all(p.nargs == 1 for p in args):
            extra = [*filled] + [str(tmp / "x.csv") for p in args if not p.required]
            cases.append(("extra argument", [*extra, "surplus1", "surplus2"], "unexpected extra argument"))
        typo = path[-1][:-1] + path[-1][-1] * 2  # e.g. "analyzee"
        cases.append(("unknown command", [*path[:-1], typo], f"Did you mean '{path[-1]}'"))
        fmt = next((p for p in cmd.params if _long(p) == "--format"), None)
        if fmt is not None:
            cases.append(("bad choice", [*filled, "--format", "yaml"], "'yaml' is not one of"))
        num = next((p for p in cmd.params if p.param_type_name == "option" and _is_number(p)), None)
        unit = next((p for p in cmd.params if p.param_type_name == "option"
                     and p.metavar in ("SPEED", "SPEEDS", "LENGTH", "DX")), None)
        if num is not None:
            cases.append(("bad value", [*filled, _long(num) or num.opts[0], "notanumber"], "Invalid value"))
        elif unit is not None:  # a speed or length our parsers read, on a real profile
            argv = [REAL if a.endswith(("profile.csv", "file.csv", "src.csv", "readings.csv")) else a
                    for a in filled]
            cases.append(("bad value", [*argv, _long(unit), "fast"], f"{_long(unit)}: cannot read 'fast'"))
        elif any(p.name in ("vehicle", "name") for p in cmd.params):  # a vehicle that does not exist
            opt = next(p for p in cmd.params if p.name in ("vehicle", "name"))
            bad_vehicle = ["no_such_car"] if opt.param_type_name == "argument" else [_long(opt), "no_such_car"]
            cases.append(("bad value", [*filled, *bad_vehicle], "no built-in vehicle 'no_such_car'"))
        assert name
    for path, _grp in GROUPS:
        cases.append(("unknown command", [*path, "no-such-command"], "No such command"))
    return cases


def test_misuse_matrix(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cases = _cases(tmp_path)
    classes = {c for c, _, _ in cases}
    assert classes == {"unknown option", "missing argument", "extra argument", "unknown command",
                       "bad choice", "bad value"}
    assert len(LEAVES) >= 21 and len(cases) >= 100, (len(LEAVES), len(cases))
    bad = []
    for cls, argv, must in cases:
        rc = main(argv)
        out, err = capsys.readouterr()
        lines = [ln for ln in err.splitlines() if ln.strip()]
        ok = (rc == 2 and len(lines) == 1 and lines[0].startswith("roadvib: error: ") and must in lines[0]
              and "Traceback" not in err and out == "")
        if not ok:
            bad.append((cls, argv, rc, err[-300:], out[-100:]))
    assert not bad, bad
    print(f"misuse matrix: {len(LEAVES)} commands, {len(cases)} cases")


def test_misuse_matrix_counts(tmp_path: Path) -> None:
    """The matrix covers every command for the classes that apply to all of them."""
    cases = _cases(tmp_path)
    per_class: dict[str, int] = {}
    for cls, _, _ in cases:
        per_class[cls] = per_class.get(cls, 0) + 1
    assert per_class["unknown option"] == len(LEAVES)
    assert per_class["unknown command"] == len(LEAVES) + len(GROUPS)
    assert per_class["bad choice"] == sum(any(_long(p) == "--format" for p in c.params) for _, c in LEAVES)


def test_group_without_command_prints_help(capsys: pytest.CaptureFixture[str]) -> None:
    for path, _grp in GROUPS:
        assert main(list(path)) == 0
        out, err = capsys.readouterr()
        assert "Usage:" in out and err == ""


def test_unquoted_classes_value_says_to_quote(capsys: pytest.CaptureFixture[str]) -> None:
    # the documented `--classes 1:very good,2:good` typed without quotes
    assert main(["iri", "survey.csv", "--classes", "1:very", "good,2:good"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "quote" in err and "(good,2:good)" in err


def test_help_has_no_python_type_names(capsys: pytest.CaptureFixture[str]) -> None:
    for path, _ in LEAVES + GROUPS:
        assert main([*path, "--help"]) == 0
        out = capsys.readouterr().out
        found = re.findall(r"<(?:bool|str|int|float|path|list\[[^]]*\])>", out)
        assert not found, (path, found)


def test_format_choices_are_per_command(capsys: pytest.CaptureFixture[str]) -> None:
    for path, cmd in LEAVES:
        fmt = next((p for p in cmd.params if _long(p) == "--format"), None)
        if fmt is None:
            continue
        offered = fmt.metavar.split("|")
        assert main([*path, "--format", "yaml"]) == 2
        err = capsys.readouterr().err
        assert "is not one of " + ", ".join(offered) in err, (path, err)


def test_output_is_dash_o_everywhere() -> None:
    for path, cmd in LEAVES:
        for p in cmd.params:
            if "-o" in p.opts:
                assert "--output" in p.opts, path
            assert "--outdir" not in p.opts or "--output" in p.opts, path


def test_speed_defaults_to_the_design_speed() -> None:
    for path, cmd in LEAVES:
        p = next((p for p in cmd.params if _long(p) == "--speed"), None)
        if p is None:
            continue
        assert not p.required, path
        assert "120 km/h" in (p.help or "") or "120km/h" in (p.help or ""), path


@pytest.mark.parametrize(("argv", "named"), [
    (["response", "--iso-class", "Q"], "--iso-class: unknown ISO 8608 class 'Q'"),
    (["generate", "--iso-class", "C", "--length", "-5km", "-o", "x.csv"], "--length: length must be > 0"),
    (["response", "--iso-class=Q"], "--iso-class: unknown"),
])
def test_a_bad_value_names_the_option_as_typed(argv: list[str], named: str, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str],
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """A compute function's ParameterError("iso_class", …) reaches the user as the option
    they typed (--iso-class), not the Python parameter name."""
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("roadvib: error: " + named), err
    assert "Traceback" not in err


def test_output_suffix_chooses_the_format(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``-o x.json`` / ``-o x.csv`` without --format writes that format (a table is for the
    terminal); another suffix is refused with a hint."""
    import json

    assert main(["response", "--iso-class", "C", "-o", str(tmp_path / "r.json")]) == 0
    assert json.loads((tmp_path / "r.json").read_text())["road"] == "ISO 8608 class C"
    assert main(["response", "--iso-class", "C", "-o", str(tmp_path / "r.csv")]) == 0
    assert (tmp_path / "r.csv").read_text().splitlines()[0] == "speed_km_h,output,unit,rms"
    capsys.readouterr()
    assert main(["response", "--iso-class", "C", "-o", str(tmp_path / "r.txt")]) == 2
    assert "file name ending in .json or .csv" in capsys.readouterr().err
    assert not (tmp_path / "r.txt").exists()


def test_coherence_of_a_one_track_profile_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    from roadvib.data import example_profile_path

    assert main(["coherence", str(example_profile_path())]) == 2
    err = capsys.readouterr().err
    assert "has one track" in err and "needs a profile with two tracks" in err, err
