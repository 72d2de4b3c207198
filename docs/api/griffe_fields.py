"""Griffe extension of the docs build: fills the fields ``{name}`` of the docstrings of functions
decorated with ``@documented`` (mecanum_adrc/metrics/_docs.py) from its PARAMETERS table, as the
decorator does at import, so the static reading shows the complete text."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path
from typing import Any

import griffe

_DOCS = Path(__file__).resolve().parents[2] / "python" / "mecanum_adrc" / "metrics" / "_docs.py"


def _parameters() -> dict[str, str]:
    # Loaded by path: _docs.py imports only the standard library, so no extension build needed.
    spec = importlib.util.spec_from_file_location("_mecanum_adrc_metric_docs", _DOCS)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return dict(module.PARAMETERS)


class FillFields(griffe.Extension):
    """Apply ``documented``'s substitution to the decorated functions' docstrings."""

    def __init__(self) -> None:
        self.parameters = _parameters()

    def on_function_instance(self, *, func: griffe.Function, **kwargs: Any) -> None:
        if func.docstring is None:
            return
        if not any(str(d.value).split(".")[-1] == "documented" for d in func.decorators):
            return
        func.docstring.value = re.sub(
            r"\{(\w+)\}", lambda m: self.parameters.get(m[1], m[0]), func.docstring.value
        )
