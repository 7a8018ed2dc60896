"""CLI start-up benchmark: ``roadvib --help`` and every command's ``--help``.

Target (issue 17, item 6): each help screen in <= 0.25 s, and ``import roadvib.cli``
imports neither numba nor matplotlib (nor numpy or scipy).

Each command runs as a whole process, the way the installed ``roadvib`` script starts it
(``from roadvib.cli import main; sys.exit(main())``), after one warm-up run that also
writes the bytecode caches (``PYTHONDONTWRITEBYTECODE`` is dropped for the children, as an
installed package has its ``.pyc`` files); the commands take turns, run after run, so that
a change in the machine's load hits them alike. Printed: the minimum and the median wall
time of N runs, and the minimum against ``python -c pass`` and ``python -c "import numpy"``
measured in the same run (shared machines: read the ratios).

Run: ``python benchmarks/startup.py [--runs 9] [--only-main]``; ``--quick``: 2 runs of
``--help`` and ``iri --help`` only (CI keeps the script working).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

TARGET_S = 0.25
LAUNCH = "import sys; from roadvib.cli import main; sys.exit(main())"
HEAVY = ("numba", "matplotlib", "scipy", "numpy", "pandas", "pydantic")


def _help_paths() -> list[list[str]]:
    """Every command path of the CLI ([] = the root), from its own command tree."""
    import typer.main

    from roadvib.cli import app

    paths: list[list[str]] = []

    def walk(cmd: object, prefix: list[str]) -> None:
        paths.append(prefix)
        for name, sub in sorted(getattr(cmd, "commands", {}).items()):
            walk(sub, [*prefix, name])

    walk(typer.main.get_command(app), [])
    return paths


def _wall(argv: list[str], env: dict[str, str]) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{argv[3:]} exited {proc.returncode}: {proc.stderr.decode()[-500:]}")
    return dt


def _loaded(code: str, env: dict[str, str]) -> list[str]:
    probe = f"{code}\nimport json, sys\nprint(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=9, help="runs of each command (min and median)")
    ap.add_argument("--only-main", action="store_true", help="only --help and iri --help")
    ap.add_argument("--quick", action="store_true", help="2 runs, --help and iri --help only")
    args = ap.parse_args()
    runs = 2 if args.quick else args.runs
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["COLUMNS"] = "100"

    paths = [[], ["iri"]] if args.quick or args.only_main else _help_paths()
    cmds: dict[str, list[str]] = {
        "python -c pass": [sys.executable, "-c", "pass"],
        'python -c "import numpy"': [sys.executable, "-c", "import numpy"],
    }
    for p in paths:
        cmds[" ".join(["roadvib", *p, "--help"])] = [sys.executable, "-c", LAUNCH, *p, "--help"]
    times: dict[str, list[float]] = {k: [] for k in cmds}
    for argv in cmds.values():  # warm-up: bytecode caches, file system cache
        _wall(argv, env)
    for _ in range(runs):
        for name, argv in cmds.items():
            times[name].append(_wall(argv, env))

    base, npy = min(times["python -c pass"]), min(times['python -c "import numpy"'])
    print(f"whole-process wall time, min and median of {runs} runs, load average {os.getloadavg()[0]:.2f}")
    print(f"{'command':44s} {'min s':>7s} {'median s':>9s} {'/ pass':>7s} {'/ numpy':>8s}")
    for name, ts in times.items():
        print(f"{name:44s} {min(ts):7.3f} {statistics.median(ts):9.3f} {min(ts) / base:7.1f} {min(ts) / npy:8.2f}")

    helps = {k: min(v) for k, v in times.items() if k.startswith("roadvib")}
    slowest = max(helps, key=helps.__getitem__)
    met = helps[slowest] <= TARGET_S
    print(f"target: every help screen <= {TARGET_S} s (min of {runs}): {'met' if met else 'NOT met'}; "
          f"{len(helps)} screens, slowest {slowest} {helps[slowest]:.3f} s "
          f"({helps[slowest] / npy:.2f}x import numpy)")
    after_import = _loaded("import roadvib.cli\nfrom roadvib.cli import app", env)
    after_help = _loaded("import contextlib, io\nfrom roadvib.cli import main\n"
                         "with contextlib.redirect_stdout(io.StringIO()): main(['iri', '--help'])", env)
    print(f"import roadvib.cli loads of {', '.join(HEAVY)}: {', '.join(after_import) or 'none'}")
    print(f"roadvib iri --help loads of them: {', '.join(after_help) or 'none'}")


if __name__ == "__main__":
    main()
