"""docs/experiment.md's tables are generated (scripts/experiment_tables.py) and committed as
generated: regenerate them and compare."""

from __future__ import annotations

import json

import pytest
from paths import load_script

tables = load_script("experiment_tables")


@pytest.mark.parametrize("name", ["wheeled", "paper", "shaping"])
def test_committed_tables_match_the_generated_ones(name) -> None:
    """The default plant, ``--plant paper`` and the shaping runs, run now, give the page's
    tables cell for cell (``scripts/experiment_tables.py --write`` regenerates them)."""
    committed = tables.committed(tables.DOC.read_text())
    generated = tables.TABLES[name](tables.compare_json(name))
    assert generated == committed[name]


def test_tables_come_from_the_json(tmp_path) -> None:
    """A table is a function of the compare JSON alone: a changed number in the JSON shows up in
    its cell, formatted with three significant digits, and the paper's values stay in
    brackets."""
    doc = tables.compare_json("paper")
    doc["profiles"]["cubic"]["metrics"]["rmse"]["x"] = 1.23456e-4
    doc["paper"]["rmse"]["cubic"]["x"] = 3.1448e-5
    text = tables.paper_table(json.loads(json.dumps(doc)))
    row = next(r for r in text.splitlines() if r.startswith("| RMSE x"))
    assert row.split(" | ")[3] == "1.23e-4"
    wheeled = tables.wheeled_table(doc)
    row = next(r for r in wheeled.splitlines() if r.startswith("| RMSE x"))
    assert row.split(" | ")[3] == "1.23e-4 [3.14e-5]"


def test_format_and_replace() -> None:
    assert [tables.fmt(x) for x in (0.0, 0.0944, 128.4, 8.973e-4, 0.00364, None)] == [
        "0",
        "0.0944",
        "128",
        "8.97e-4",
        "3.64e-3",
        "-",
    ]
    page = "a\n<!-- BEGIN GENERATED paper -->\nold\n<!-- END GENERATED paper -->\nb\n"
    page += "<!-- BEGIN GENERATED wheeled -->\n<!-- END GENERATED wheeled -->\n"
    page += "<!-- BEGIN GENERATED shaping -->\nx\n<!-- END GENERATED shaping -->\n"
    new = tables.replace(page, {"paper": "| new |", "wheeled": "| w |", "shaping": "| s |"})
    assert tables.committed(new) == {"paper": "| new |", "wheeled": "| w |", "shaping": "| s |"}
    assert new.startswith("a\n") and "\nb\n" in new
    with pytest.raises(ValueError, match="paper"):
        tables.committed("no markers")
