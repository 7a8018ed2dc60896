"""The shared profile-reading options: on every command that reads a profile, every hint an
error prints names an option of that command, and a way past the plausibility refusal."""

from __future__ import annotations

import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import typer

from roadvib.cli import app, main
from roadvib.cli.reading import READ_OPTION_NAMES, ReadOptions
from roadvib.profile.quality import DataWarning

ROOT = typer.main.get_command(app)

#: the commands that read a profile file (the tree must give them all the options)
READERS = {("analyze",), ("info",), ("convert",), ("iri",), ("psd",), ("response",), ("simulate",),
           ("locate",), ("plan",), ("coherence",), ("tune",), ("profilometer", "measure"),
           ("profilometer", "reconstruct")}


def _leaves(cmd: Any, path: tuple[str, ...] = ()) -> list[tuple[tuple[str, ...], Any]]:
    subs = getattr(cmd, "commands", None)
    if subs:
        return [leaf for name, sub in sorted(subs.items()) for leaf in _leaves(sub, (*path, name))]
    return [(path, cmd)]


def _options(cmd: Any) -> set[str]:
    return {o for p in cmd.params for o in (*p.opts, *p.secondary_opts) if o.startswith("--")}


READING = [(path, cmd) for path, cmd in _leaves(ROOT) if "--elevation-unit" in _options(cmd)]


def _argv(path: tuple[str, ...], cmd: Any, profile: Path, tmp: Path) -> list[str]:
    """``path PROFILE`` plus dummy values for the other required parameters."""
    argv = [*path, str(profile)]
    args = [p for p in cmd.params if p.param_type_name == "argument"]
    if args and args[0].nargs == -1:  # several profiles (compare RUN...): two of them
        argv.append(str(profile))
    for p in args[1:]:
        if p.required:
            argv.append(str(tmp / f"{p.name}.csv"))
    for p in cmd.params:
        if p.param_type_name == "option" and p.required:
            argv += [p.opts[0], str(tmp / "out.csv") if p.name == "output" else "-1m,1m"]
    return argv


def test_every_reading_command_has_every_reading_option() -> None:
    found = {path for path, _ in READING}
    assert found >= READERS, READERS - found
    for path, cmd in READING:
        opts = _options(cmd)
        missing = [o for o in READ_OPTION_NAMES if o not in opts]
        # coherence chooses two tracks with --tracks; reconstruct's --resample is the output spacing
        allowed = {("coherence",): ["--track"], ("profilometer", "reconstruct"): []}
        assert missing == allowed.get(path, []), (path, missing)


@pytest.fixture()
def mm_noheader(tmp_path: Path) -> Path:
    """A text file without a header whose elevations are in mm (read as m: too steep)."""
    rng = np.random.default_rng(13)
    x = 0.25 * np.arange(800)
    z = np.cumsum(rng.normal(0.0, 2.0, x.size))  # mm
    f = tmp_path / "mm_noheader.txt"
    f.write_text("".join(f"{a:.2f} {b:.3f}\n" for a, b in zip(x, z, strict=True)))
    return f


def test_hints_name_options_of_the_command(mm_noheader: Path, tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    for path, cmd in READING:
        assert main(_argv(path, cmd, mm_noheader, tmp_path)) == 2, path
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("roadvib: error: "), (path, err)
        named = set(re.findall(r"--[a-z][a-z-]+", err))
        assert "--elevation-unit" in named, (path, err)
        assert named <= _options(cmd), (path, named - _options(cmd))


def test_the_hint_works(mm_noheader: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["iri", str(mm_noheader), "--elevation-unit", "mm", "--format", "json"]) == 0
    assert '"overall_m_per_km"' in capsys.readouterr().out


def _platform_crg(tmp_path: Path) -> Path:
    """An OpenCRG test surface with a real 0.6 m platform (no road has such a step)."""
    from roadvib.io import write_profile
    from roadvib.profile import Profile

    x = 0.05 * np.arange(800)
    z = np.where((x >= 15.0) & (x < 25.0), 0.6, 0.0)
    return write_profile(Profile.from_arrays(z, 0.05, track_names=["centre"]), tmp_path / "platform.crg")


def test_crg_refusal_has_a_way_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # the guards that refuse such a surface come with roadvib.road.plausibility
    pytest.importorskip("roadvib.road.plausibility")
    crg = _platform_crg(tmp_path)
    assert main(["info", str(crg)]) == 2
    err = capsys.readouterr().err
    assert "--accept-implausible" in err
    assert main(["info", str(crg), "--elevation-unit", "mm"]) == 2  # CRG stores metres
    err = capsys.readouterr().err
    assert "drop the option" in err and "--accept-implausible" in err
    with warnings.catch_warnings():  # as outside pytest (whose filter makes warnings errors)
        warnings.simplefilter("always")
        assert main(["info", str(crg), "--accept-implausible", "--format", "json"], plain_warnings=True) == 0
    out, err = capsys.readouterr()
    assert '"n_samples": 800' in out
    lines = err.splitlines()  # the refusal became a warning, one line
    assert len(lines) == 1 and lines[0].startswith("roadvib: warning: ") and "--accept-implausible" in lines[0]


def test_accept_implausible_reads_only_what_the_guards_refuse(tmp_path: Path) -> None:
    from roadvib.errors import InputFileError

    pytest.importorskip("roadvib.road.plausibility")
    crg = _platform_crg(tmp_path)
    with pytest.raises(InputFileError):
        ReadOptions().read(crg)
    with pytest.warns(DataWarning, match="accept-implausible"):
        assert ReadOptions(accept_implausible=True).read(crg).n_samples == 800
    bad = tmp_path / "bad.csv"
    bad.write_text("distance_m,z_m\n0,0\n1,abc\n2,0\n")
    with pytest.raises(InputFileError, match="line 3"):  # other errors stay errors
        ReadOptions(accept_implausible=True).read(bad)
