"""The ``>>>`` examples in roadvib's docstrings run, and print what they show.

Every module under ``roadvib`` whose source holds an example is collected, except
``roadvib.cli`` (its commands are run through ``main()`` by the CLI tests). Examples run
with the module's globals (numpydoc's convention: ``np`` is numpy), numpy's default print
options, ``ELLIPSIS`` and ``NORMALIZE_WHITESPACE``, in a temporary working folder, with
matplotlib on its non-interactive Agg backend. A module whose examples need an optional
extra that is not installed (matplotlib, pandas) is skipped, naming the extra.
"""

from __future__ import annotations

import doctest
import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import roadvib

SRC = Path(roadvib.__file__).resolve().parent
OPTIONAL = {"matplotlib", "pandas"}
"""Top-level packages of the optional extras (``plot``, ``pandas``)."""

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _modules_with_examples() -> list[str]:
    names = []
    for path in sorted(SRC.rglob("*.py")):
        parts = ["roadvib", *path.relative_to(SRC).with_suffix("").parts]
        if parts[1:2] == ["cli"] or ">>>" not in path.read_text(encoding="utf-8"):
            continue
        if parts[-1] == "__init__":
            parts.pop()
        names.append(".".join(parts))
    return names


MODULES = _modules_with_examples()


class _Runner(doctest.DocTestRunner):
    """Records which optional extra an example failed to import."""

    missing: set[str]

    def report_unexpected_exception(self, out, test, example, exc_info):  # type: ignore[override]
        exc = exc_info[1]
        if isinstance(exc, ModuleNotFoundError) and (exc.name or "").split(".")[0] in OPTIONAL:
            self.missing.add(exc.name.split(".")[0])
        super().report_unexpected_exception(out, test, example, exc_info)


def test_examples_are_collected():
    # the collection itself must not silently come back empty or miss a known example
    assert {"roadvib.units", "roadvib.road.roughness", "roadvib.analysis"} <= set(MODULES)
    assert not any(m.startswith("roadvib.cli") for m in MODULES)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    if importlib.util.find_spec("matplotlib") is not None:
        import matplotlib

        matplotlib.use("Agg")
    module = importlib.import_module(name)
    tests = [t for t in doctest.DocTestFinder().find(module) if t.examples]
    assert tests, f"{name} has '>>>' in its source but no example doctest finds"
    runner = _Runner(optionflags=FLAGS)
    runner.missing = set()
    report: list[str] = []
    try:
        with np.printoptions(precision=8, threshold=1000, edgeitems=3, linewidth=75, suppress=False,
                             nanstr="nan", infstr="inf", sign="-", floatmode="maxprec", legacy=False):
            for t in tests:
                runner.run(t, out=report.append)
    finally:
        if "matplotlib.pyplot" in sys.modules:
            import matplotlib.pyplot as plt

            plt.close("all")
    if runner.missing:
        pytest.skip(f"examples of {name} need the optional {', '.join(sorted(runner.missing))}")
    assert runner.failures == 0, "".join(report)
