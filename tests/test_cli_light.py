"""The CLI starts light: its import and every help screen load no numerical back end.

Each check runs in a fresh interpreter (a subprocess), so that modules imported by other
tests do not count. numpy, scipy, numba, matplotlib and pandas are imported by the
commands that use them, not by ``import roadvib.cli`` nor by ``--help``; a help screen
also loads neither pydantic (Typer's value coercion, needed only for given values) nor
markdown-it/pygments (rich's Markdown and Traceback, unused by roadvib's help). Timings
are in ``benchmarks/startup.py``, not here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

HEAVY = ("numpy", "scipy", "numba", "matplotlib", "pandas", "pyarrow")
HELP_EXTRA = ("pydantic", "markdown_it", "pygments")


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    """``python ARGS`` in a fresh interpreter."""
    env = {**os.environ, "COLUMNS": "100"}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=120, env=env)


def _loaded_after(code: str, names: tuple[str, ...]) -> list[str]:
    """The top-level packages among ``names`` that are imported after running ``code``."""
    probe = (
        f"{code}\n"
        "import json, sys\n"
        "top = {m.partition('.')[0] for m in sys.modules}\n"
        f"print(json.dumps([n for n in {names!r} if n in top]))\n"
    )
    out = _run("-c", probe)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_import_roadvib_cli_and_its_app_loads_no_numerical_back_end() -> None:
    assert _loaded_after("import roadvib.cli\nfrom roadvib.cli import app, main", HEAVY) == []


def test_import_roadvib_loads_no_numerical_back_end() -> None:
    assert _loaded_after("import roadvib", (*HEAVY, "typer", "rich")) == []


def test_every_help_screen_renders_and_loads_no_numerical_back_end() -> None:
    code = (
        "import contextlib, io, typer.main\n"
        "from roadvib.cli import app, main\n"
        "paths = []\n"
        "def walk(cmd, prefix):\n"
        "    paths.append(prefix)\n"
        "    for name, sub in sorted(getattr(cmd, 'commands', {}).items()):\n"
        "        walk(sub, [*prefix, name])\n"
        "walk(typer.main.get_command(app), [])\n"
        "assert len(paths) > 20, paths\n"
        "for p in paths:\n"
        "    out = io.StringIO()\n"
        "    with contextlib.redirect_stdout(out):\n"
        "        rc = main([*p, '--help'])\n"
        "    assert rc == 0 and 'Usage: roadvib' in out.getvalue(), (p, rc, out.getvalue())\n"
        "    assert ('Options' in out.getvalue()), (p, out.getvalue())\n"
    )
    assert _loaded_after(code, (*HEAVY, *HELP_EXTRA)) == []


def test_a_group_without_its_command_prints_its_help_lightly() -> None:
    code = (
        "import contextlib, io\n"
        "from roadvib.cli import main\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out):\n"
        "    rc = main(['vehicle'])\n"
        "assert rc == 0 and 'Usage: roadvib vehicle' in out.getvalue() and 'list' in out.getvalue()\n"
    )
    assert _loaded_after(code, (*HEAVY, *HELP_EXTRA)) == []


def test_python_dash_m_roadvib_is_the_command_line() -> None:
    out = _run("-m", "roadvib", "iri", "--help")
    assert out.returncode == 0, out.stderr
    assert "Usage: roadvib iri" in out.stdout and "--segment" in out.stdout


def test_rich_markdown_imported_after_help_is_the_real_module() -> None:
    code = (
        "import contextlib, io\n"
        "from roadvib.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['--help'])\n"
        "import rich.markdown, rich.traceback, typer.rich_utils\n"
        "md = typer.rich_utils.Markdown('*x*')\n"
        "assert type(md) is rich.markdown.Markdown, type(md)\n"
        "assert rich.markdown.__file__ and rich.traceback.Traceback.from_exception\n"
        "assert typer.rich_utils.Traceback.from_exception == rich.traceback.Traceback.from_exception\n"
    )
    out = _run("-c", code)
    assert out.returncode == 0, out.stderr
