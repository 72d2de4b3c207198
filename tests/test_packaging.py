"""Packaging: one version source, the license and citation metadata, the abi3 build setting, the
sdist's contents, and the docs site's coverage of the docs pages and the examples."""

from __future__ import annotations

import importlib.metadata
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

import pytest

import mecanum_adrc

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parent.parent
yaml = pytest.importorskip("yaml")


def toml(path: str) -> dict:
    return tomllib.loads((ROOT / path).read_text(encoding="utf-8"))


CARGO_VERSION = toml("Cargo.toml")["workspace"]["package"]["version"]


def test_the_version_has_one_source():
    # pyproject takes it from Cargo (dynamic), the extension is built with CARGO_PKG_VERSION.
    project = toml("pyproject.toml")["project"]
    assert "version" not in project and "version" in project["dynamic"]
    assert toml("crates/adrc-py/Cargo.toml")["package"]["version"] == {"workspace": True}
    assert mecanum_adrc.__version__ == CARGO_VERSION


def test_an_installed_distribution_has_that_version():
    try:
        dist = importlib.metadata.distribution("mecanum-adrc")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("mecanum-adrc is not installed (run from the source tree)")
    assert dist.version == CARGO_VERSION


def test_the_changelog_and_the_citation_name_the_version():
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    assert "## [Unreleased]" in changelog
    assert f"## [{CARGO_VERSION}]" in changelog
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert str(cff["version"]) == CARGO_VERSION


def test_the_citation_has_the_software_and_the_paper():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["license"] == toml("pyproject.toml")["project"]["license"]
    for key in ("title", "authors", "message"):
        assert cff[key]
    (paper,) = cff["references"]
    assert "Peak Response Mitigation" in paper["title"] and "S-Curve" in paper["title"]
    families = [a["family-names"] for a in paper["authors"]]
    assert families == ["Ortiz Hernández", "Rosas Almeida"]


def test_the_license_is_mit_or_apache_with_both_texts():
    project = toml("pyproject.toml")["project"]
    assert project["license"] == "MIT OR Apache-2.0"
    assert toml("Cargo.toml")["workspace"]["package"]["license"] == project["license"]
    assert project["license-files"] == ["LICENSE-MIT", "LICENSE-APACHE"]
    assert "Permission is hereby granted, free of charge" in (ROOT / "LICENSE-MIT").read_text()
    apache = (ROOT / "LICENSE-APACHE").read_text()
    assert "Apache License" in apache and "Version 2.0, January 2004" in apache
    assert "END OF TERMS AND CONDITIONS" in apache


def test_the_binding_is_built_for_the_stable_abi_of_the_oldest_python():
    features = toml("crates/adrc-py/Cargo.toml")["dependencies"]["pyo3"]["features"]
    assert "abi3-py310" in features
    assert toml("pyproject.toml")["project"]["requires-python"] == ">=3.10"


SDIST_MEMBERS = [
    "LICENSE-MIT",
    "LICENSE-APACHE",
    "CHANGELOG.md",
    "CITATION.cff",
    "README.md",
    "mkdocs.yml",
    "docs/model.md",
    "docs/ros2.md",
    "docs/api/core.md",
    "tests/test_packaging.py",
    "tests/reference.py",
    "examples/ros2_style_loop.py",
    "scripts/wheel_smoke.sh",
    "crates/adrc-core/src/lib.rs",
    "crates/adrc-py/src/lib.rs",
    "python/mecanum_adrc/_core.pyi",
    "pyproject.toml",
    "Cargo.toml",
    "Cargo.lock",
]


def maturin() -> str | None:
    return shutil.which("maturin") or shutil.which("maturin", path=str(Path(sys.executable).parent))


@pytest.mark.skipif(maturin() is None, reason="maturin not found")
def test_the_sdist_carries_licenses_docs_tests_and_examples(tmp_path):
    proc = subprocess.run(
        [maturin(), "sdist", "--out", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    (sdist,) = tmp_path.glob("*.tar.gz")
    assert sdist.name == f"mecanum_adrc-{CARGO_VERSION}.tar.gz"
    with tarfile.open(sdist) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    missing = [m for m in SDIST_MEMBERS if m not in names]
    assert not missing, missing
    assert not any(n.startswith(("target/", ".venv/", "site/")) for n in names)
    assert not any(n.endswith(".so") for n in names)


def nav_pages(nav) -> list[str]:
    out = []
    for item in nav:
        for value in item.values() if isinstance(item, dict) else [item]:
            out += nav_pages(value) if isinstance(value, list) else [value]
    return out


def test_the_docs_site_has_every_docs_page_in_its_nav():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    pages = nav_pages(config["nav"])
    on_disk = {p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md")}
    assert set(pages) == on_disk
    assert config["strict"] is True


def test_the_examples_page_shows_every_example():
    page = (ROOT / "docs" / "api" / "examples.md").read_text(encoding="utf-8")
    for path in sorted((ROOT / "examples").glob("*.py")):
        assert f'--8<-- "examples/{path.name}"' in page, path.name
