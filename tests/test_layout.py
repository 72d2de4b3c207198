"""The package's layout: module sizes, imports between its modules, what ships in it.

Every module of ``mecanum_adrc`` stays under 900 lines; the package's modules import each other
only at module top (no imports inside functions, so that no import circle hides there) and in no
circle; ``import mecanum_adrc`` does not load matplotlib (an optional plotting dependency, imported
inside the plotting functions only); the NumPy reference implementation is test code, in
``tests/``, not in the package.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import mecanum_adrc

PACKAGE = Path(mecanum_adrc.__file__).parent
MODULES = sorted(PACKAGE.rglob("*.py"))


def _name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_imports(path: Path, tree: ast.Module) -> list[tuple[ast.stmt, str]]:
    """The import statements of ``tree`` (the module ``path``) that name a module of the
    package, with that name."""
    name = _name(path)
    here = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = here.rsplit(".", node.level - 1)[0] if node.level > 1 else here
            target = f"{base}.{node.module}" if node.module else base
            found += [(node, target)] if node.module else []  # from . import x: x only
            found += [(node, f"{target}.{a.name}") for a in node.names]
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
            found += [(node, n) for n in names if n and n.startswith("mecanum_adrc")]
    modules = {_name(p) for p in MODULES}
    return [(node, t) for node, t in found if t in modules]


def test_no_module_is_over_900_lines():
    long = {_name(p): n for p in MODULES if (n := len(p.read_text().splitlines())) > 900}
    assert not long, long


def test_package_modules_import_each_other_at_module_top_and_in_no_circle():
    edges: dict[str, set[str]] = {}
    for path in MODULES:
        tree = ast.parse(path.read_text())
        imports = _package_imports(path, tree)
        allowed = set(tree.body) | _type_checking(tree)
        inner = [(n.lineno, t) for n, t in imports if n not in allowed]
        assert not inner, f"{_name(path)} imports package modules inside functions: {inner}"
        edges[_name(path)] = {t for _, t in imports if t != _name(path)}

    def visit(module: str, stack: list[str]) -> None:
        for target in edges.get(module, ()):
            if target in stack:
                raise AssertionError(f"import circle: {stack[stack.index(target) :] + [target]}")
            visit(target, stack + [target])

    for module in edges:
        visit(module, [module])


def _type_checking(tree: ast.Module) -> set[ast.stmt]:
    """The statements of the ``if TYPE_CHECKING:`` blocks at module top (type-only imports)."""
    blocks = [n for n in tree.body if isinstance(n, ast.If) and "TYPE_CHECKING" in ast.unparse(n)]
    return {stmt for block in blocks for stmt in block.body}


def test_import_does_not_load_matplotlib():
    code = "import sys, mecanum_adrc; print(any(m.startswith('matplotlib') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_reference_implementation_is_test_code():
    assert not (PACKAGE / "reference.py").exists()
    assert (Path(__file__).parent / "reference.py").exists()
