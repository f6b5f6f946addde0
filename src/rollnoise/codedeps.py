"""Library modules a piece of code depends on, for the workflow's code inputs.

Snakemake's ``code`` rerun trigger watches only a rule's script file, not the library modules
the script calls. Rules therefore list the rollnoise modules they use directly; this module
closes that list over the imports between rollnoise modules (parsed with :mod:`ast`, never
imported), so editing any module a rule reaches reruns exactly that rule.
"""

from __future__ import annotations

import ast
import functools
import os
from collections.abc import Iterable
from pathlib import Path

PACKAGE = "rollnoise"


def imported_modules(source: str, package: str = PACKAGE) -> set[str]:
    """Names of ``package`` modules imported anywhere in ``source`` (``"__init__"`` for the
    package itself): ``import rollnoise.x``, ``from rollnoise import x``,
    ``from rollnoise.x import y`` and, inside the package, ``from . import x``."""
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == package:
                    found.add("__init__")
                    if len(parts) > 1:
                        found.add(parts[1])
        elif isinstance(node, ast.ImportFrom):
            parts = (node.module or "").split(".") if node.module else []
            if node.level == 0 and (not parts or parts[0] != package):
                continue
            found.add("__init__")
            sub = parts[1:] if node.level == 0 else parts
            if sub:
                found.add(sub[0])
            else:  # from rollnoise import x, y  /  from . import x
                found.update(alias.name for alias in node.names)
    return found


@functools.cache
def _direct(package_dir: str, module: str) -> frozenset[str]:
    path = Path(package_dir) / f"{module}.py"
    if not path.is_file():
        return frozenset()  # a name imported from __init__ (e.g. __version__), not a module
    return frozenset(imported_modules(path.read_text()))


def module_closure(modules: Iterable[str], package_dir: str | os.PathLike) -> list[str]:
    """Sorted names of ``modules`` and every package module they import, transitively.

    Raises ``ValueError`` for a listed module that has no file in ``package_dir``.
    """
    package_dir = str(package_dir)
    todo = list(dict.fromkeys(modules))
    for m in todo:
        if not (Path(package_dir) / f"{m}.py").is_file():
            raise ValueError(f"code(): no module {package_dir}/{m}.py (fix the rule's code list)")
    seen: set[str] = set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo += [d for d in _direct(package_dir, m)
                 if d not in seen and (Path(package_dir) / f"{d}.py").is_file()]
    return sorted(seen)
