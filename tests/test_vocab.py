"""One vocabulary module: every option ``Literal`` of roadvib lives in roadvib.vocab, each with
the tuple of its values, and the modules use those types."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path
from typing import Literal, get_args, get_origin

import roadvib
from roadvib import vocab

SRC = Path(roadvib.__file__).parent


def _literal_types() -> dict[str, object]:
    return {n: getattr(vocab, n) for n in vocab.__all__ if get_origin(getattr(vocab, n)) is Literal}


def test_every_literal_has_its_tuple_of_values() -> None:
    types = _literal_types()
    tuples = {n: getattr(vocab, n) for n in vocab.__all__ if isinstance(getattr(vocab, n), tuple)}
    assert len(types) >= 20 and len(tuples) == len(types)
    values = {tuple(get_args(t)) for t in types.values()}
    assert set(tuples.values()) == values  # each tuple is exactly one type's values
    for name, t in types.items():
        assert all(isinstance(v, str) for v in get_args(t)), name
    assert vocab.WEIGHTING_NAMES == ("Wk", "Wd", "We", "Wc", "Wj")
    assert vocab.ON_GAPS == ("error", "keep")
    assert vocab.COHERENCE_MODELS == ("isotropic", "identical", "independent", "measured")


def test_vocab_is_documented_in_its_table() -> None:
    doc = vocab.__doc__ or ""
    for name in _literal_types():
        assert f":data:`{name}`" in doc, name


def test_no_literal_option_type_outside_vocab() -> None:
    found = []
    for path in SRC.rglob("*.py"):
        if path.name == "vocab.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Subscript) and ast.unparse(node.value) in ("Literal", "typing.Literal"):
                found.append(f"{path.relative_to(SRC)}:{node.lineno}: {ast.unparse(node)}")
    assert not found, "put option types in roadvib.vocab: " + "; ".join(found)


def test_the_modules_use_the_vocabulary() -> None:
    from roadvib.decisions.locate import locate
    from roadvib.io.delimited import read_delimited
    from roadvib.profile.quality import handle_gaps
    from roadvib.response.comfort import Comfort, weighted_rms_from_psd

    for fn, param, kind in [(read_delimited, "on_gaps", "OnGaps"), (handle_gaps, "on_gaps", "OnGaps"),
                            (weighted_rms_from_psd, "weighting", "WeightingName"),
                            (locate, "focus", "LocateFocus")]:
        assert inspect.signature(fn).parameters[param].annotation == kind, (fn.__name__, param)
    assert Comfort.__annotations__["method"] == "ComfortMethod"
