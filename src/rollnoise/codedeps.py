"""Library modules a piece of code depends on, for the workflow's code inputs.

Snakemake's ``code`` rerun trigger watches only a rule's script file, not the library modules
the script calls. :func:`script_modules` finds the rollnoise modules a script imports and
closes them over the imports between rollnoise modules (parsed with :mod:`ast`, never
imported; imports inside functions included), so that editing any module a rule's script
reaches reruns exactly that rule.

Modules are named relative to the package: ``"fe"`` (``fe.py``), ``"plots.track"``
(``plots/track.py``), ``"plots"`` (``plots/__init__.py``) and ``"__init__"`` for the package
itself. A submodule brings its parent packages, as Python imports them first.

:func:`compile_bytecode` writes the package's bytecode when the workflow loads, so that the
jobs' interpreters read it even where imports write none.
"""

from __future__ import annotations

import ast
import functools
import os
from collections.abc import Iterable, Iterator
from pathlib import Path

PACKAGE = "rollnoise"


def _statement_nodes(tree: ast.AST) -> Iterator[ast.stmt]:
    """Every statement of a module, nested ones (in functions, classes, branches, ``with`` and
    ``try`` blocks) included: imports are statements, so expressions need no visit (the whole
    tree has about ten times as many nodes)."""
    todo = list(getattr(tree, "body", []))
    while todo:
        node = todo.pop()
        yield node
        for field in ("body", "orelse", "finalbody", "handlers", "cases"):
            todo.extend(getattr(node, field, ()))


def _statements(source: str, package: str = PACKAGE,
                context: str = "") -> Iterator[tuple[str, tuple[str, ...]]]:
    """(module, names) of each import of a ``package`` module in ``source``: the module
    relative to the package (``""``: the package itself) and the names a from-import takes
    from it. ``context`` is the package the source belongs to, for relative imports."""
    for node in _statement_nodes(ast.parse(source)):
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == package:
                    yield ".".join(parts[1:]), ()
        elif isinstance(node, ast.ImportFrom):
            module = (node.module or "").split(".") if node.module else []
            if node.level == 0:
                if not module or module[0] != package:
                    continue
                base = module[1:]
            else:
                ctx = context.split(".") if context else []
                up = node.level - 1
                if up > len(ctx):
                    continue
                base = ctx[:len(ctx) - up] + module
            yield ".".join(base), tuple(alias.name for alias in node.names)


def imported_modules(source: str, package: str = PACKAGE, context: str = "") -> set[str]:
    """Names of ``package`` modules imported anywhere in ``source`` (``"__init__"`` for the
    package itself): ``import rollnoise.x``, ``from rollnoise import x``,
    ``from rollnoise.x import y`` and, inside the package, ``from . import x``. A name taken
    from a subpackage (``from rollnoise.x import y``) is listed as ``x``;
    :func:`module_closure` finds out whether ``x.y`` is a module of its own."""
    found = set()
    for base, names in _statements(source, package, context):
        found.add("__init__")
        if base:
            found.add(base)
        else:  # from rollnoise import x, y  /  from . import x
            found.update(names)
    return found


def module_file(package_dir: str | os.PathLike, module: str) -> Path | None:
    """The file of ``module`` in ``package_dir`` (a module or a subpackage's ``__init__``),
    or None if it is none (a name such as ``__version__``)."""
    root = Path(package_dir)
    if module == "__init__":
        path = root / "__init__.py"
        return path if path.is_file() else None
    parts = module.split(".")
    for path in (root.joinpath(*parts[:-1], f"{parts[-1]}.py"),
                 root.joinpath(*parts, "__init__.py")):
        if path.is_file():
            return path
    return None


def _with_parents(module: str) -> list[str]:
    parts = module.split(".")
    return [".".join(parts[:i]) for i in range(1, len(parts) + 1)]


def _resolve(package_dir: str, statements) -> set[str]:
    """The modules that import statements load (a from-import of a submodule loads it)."""
    found = set()
    for base, names in statements:
        found.update({"__init__", base} - {""})  # any import of the package loads __init__
        for name in names:
            candidate = f"{base}.{name}" if base else name
            if module_file(package_dir, candidate) is not None:
                found.add(candidate)
    return {m for name in found for m in (_with_parents(name) if name != "__init__"
                                          else [name])
            if module_file(package_dir, m) is not None}


@functools.cache
def _direct(package_dir: str, module: str) -> frozenset[str]:
    path = module_file(package_dir, module)
    if path is None:
        return frozenset()
    if module == "__init__":
        context = ""
    elif path.name == "__init__.py":
        context = module
    else:
        context = module.rpartition(".")[0]
    return frozenset(_resolve(package_dir, _statements(path.read_text(), context=context)))


def module_closure(modules: Iterable[str], package_dir: str | os.PathLike) -> list[str]:
    """Sorted names of ``modules`` (with their parent packages) and every package module they
    import, transitively.

    Raises ``ValueError`` for a listed module that has no file in ``package_dir``.
    """
    package_dir = str(package_dir)
    todo = list(dict.fromkeys(modules))
    for m in todo:
        if module_file(package_dir, m) is None:
            raise ValueError(f"no module {m} in {package_dir}")
    todo = [p for m in todo for p in (_with_parents(m) if m != "__init__" else [m])]
    seen: set[str] = set()
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        todo += [d for d in _direct(package_dir, m) if d not in seen]
    return sorted(seen)


def script_modules(script: str | os.PathLike, package_dir: str | os.PathLike) -> list[str]:
    """Sorted names of the package modules a script (outside the package) imports, closed
    over their own imports (:func:`module_closure`)."""
    package_dir = str(package_dir)
    direct = _resolve(package_dir, _statements(Path(script).read_text()))
    return module_closure(sorted(direct), package_dir)


def script_files(script: str | os.PathLike, package_dir: str | os.PathLike) -> list[str]:
    """The files of :func:`script_modules`, as paths under ``package_dir``."""
    return [str(module_file(package_dir, m)) for m in script_modules(script, package_dir)]


def compile_bytecode(package_dir: str | os.PathLike | None = None) -> bool:
    """Write the missing or stale bytecode (``__pycache__``) of every module below
    ``package_dir`` (default: the rollnoise package that is running), as a first import would.

    Each job is a new interpreter. Where imports write no bytecode (PYTHONDONTWRITEBYTECODE,
    set in many container images), every job would compile from source each rollnoise module
    it imports: about a tenth of a response job's 1 s start-up. Compiled once before the
    jobs, they read it. A package directory that cannot be written is left as it is. Returns
    whether every module compiled."""
    import compileall

    directory = Path(package_dir) if package_dir is not None else Path(__file__).parent
    return bool(compileall.compile_dir(directory, quiet=2))
