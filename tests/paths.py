"""Where the imported package lives, for subprocesses that must import the same build; and
the project's scripts (``scripts/*.py``) loaded as modules.

``PACKAGE_ROOT`` is the folder holding the ``mecanum_adrc`` package the tests import: the
source tree's ``python/`` after ``pip install -e .`` (maturin develop), site-packages after a
wheel install (CI). A subprocess given it as ``PYTHONPATH`` imports the same package with the
same extension, whichever way it was installed.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import mecanum_adrc

PACKAGE_ROOT = str(Path(mecanum_adrc.__file__).resolve().parent.parent)

SCRIPTS = Path(__file__).resolve().parent.parent / "scripts"


def load_script(name: str) -> ModuleType:
    """``scripts/<name>.py`` imported as the module ``name`` (registered in ``sys.modules``)."""
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module
