"""Where the imported package lives, for subprocesses that must import the same build.

``PACKAGE_ROOT`` is the folder holding the ``mecanum_adrc`` package the tests import: the
source tree's ``python/`` after ``pip install -e .`` (maturin develop), site-packages after a
wheel install (CI). A subprocess given it as ``PYTHONPATH`` imports the same package with the
same extension, whichever way it was installed.
"""

from __future__ import annotations

from pathlib import Path

import mecanum_adrc

PACKAGE_ROOT = str(Path(mecanum_adrc.__file__).resolve().parent.parent)
