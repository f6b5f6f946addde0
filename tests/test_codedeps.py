"""rollnoise.codedeps: the module closure behind the workflow's code inputs, and the
library's bytecode written before the jobs."""

import importlib.util
import os
from pathlib import Path

import pytest

from rollnoise.codedeps import (
    compile_bytecode,
    imported_modules,
    module_closure,
    script_files,
    script_modules,
)
from workflow_helpers import TINY, copy_repo, snakemake


def test_import_forms():
    src = """
import numpy as np
import rollnoise.alpha
from rollnoise import beta, gamma as g
from rollnoise.delta import thing
from other.rollnoise import nothing
def lazy():
    from rollnoise import epsilon
"""
    assert imported_modules(src) == {"__init__", "alpha", "beta", "gamma", "delta", "epsilon"}
    assert imported_modules("from . import zeta\nfrom .eta import x\n") == {
        "__init__", "zeta", "eta"}
    assert imported_modules("import numpy\n") == set()


def test_imports_in_every_kind_of_block_are_found():
    """Imports nested in classes, branches, loops, with, try (body, handlers, else, finally)
    and match cases: every statement block is searched, not only the module's top level."""
    src = """
class A:
    def method(self):
        if x:
            from rollnoise import a1
        else:
            from rollnoise import a2
for i in y:
    while z:
        import rollnoise.a3
    else:
        import rollnoise.a4
with open(p) as f:
    from rollnoise import a5
try:
    from rollnoise import a6
except ImportError:
    from rollnoise import a7
else:
    from rollnoise import a8
finally:
    from rollnoise import a9
match v:
    case 1:
        from rollnoise import a10
async def g():
    async with h:
        from rollnoise import a11
"""
    assert imported_modules(src) == {"__init__", *(f"a{k}" for k in range(1, 12))}


def test_closure_is_transitive_and_ignores_names(tmp_path):
    pkg = tmp_path / "rollnoise"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("__version__ = '0'\n")
    (pkg / "a.py").write_text("from rollnoise import b\n")
    (pkg / "b.py").write_text("from rollnoise.c import f\nfrom rollnoise import __version__\n")
    (pkg / "c.py").write_text("import math\n")
    (pkg / "d.py").write_text("from rollnoise import a\n")     # cycle back through a
    (pkg / "a.py").write_text("from rollnoise import b, d\n")
    assert module_closure(["a"], pkg) == ["__init__", "a", "b", "c", "d"]
    assert module_closure(["c"], pkg) == ["c"]
    with pytest.raises(ValueError, match="no module"):
        module_closure(["missing"], pkg)


def test_subpackages_and_scripts(tmp_path):
    """A submodule brings its parent packages; relative imports inside a subpackage resolve
    against it; a from-import of a submodule names the submodule, of a name its module."""
    pkg = tmp_path / "rollnoise"
    (pkg / "plots").mkdir(parents=True)
    (pkg / "__init__.py").write_text("__version__ = '0'\n")
    (pkg / "plots/__init__.py").write_text('"""Figures."""\n')
    (pkg / "plots/track.py").write_text("from . import style\nfrom ..bands import octave\n")
    (pkg / "plots/style.py").write_text("import math\n")
    (pkg / "plots/swl.py").write_text("from .style import COLOURS\n")
    (pkg / "bands.py").write_text("import numpy\n")
    (pkg / "fe.py").write_text("from rollnoise.plots.swl import plot\n")
    assert module_closure(["plots.track"], pkg) == ["__init__", "bands", "plots",
                                                    "plots.style", "plots.track"]
    assert module_closure(["fe"], pkg) == ["__init__", "fe", "plots", "plots.style",
                                           "plots.swl"]
    script = tmp_path / "figure.py"
    script.write_text("from rollnoise import plots\nfrom rollnoise.plots import track\n"
                      "from rollnoise import __version__\nimport numpy\n")
    assert script_modules(script, pkg) == ["__init__", "bands", "plots", "plots.style",
                                           "plots.track"]
    assert script_files(script, pkg)[-1] == str(pkg / "plots/track.py")
    (tmp_path / "plain.py").write_text("import numpy\n")
    assert script_modules(tmp_path / "plain.py", pkg) == []


def _current_bytecode(module: Path) -> bool:
    """Whether ``module`` has bytecode that an import would use: the source's mtime and size
    in the header of its ``__pycache__`` file (timestamp invalidation)."""
    cached = Path(importlib.util.cache_from_source(str(module)))
    if not cached.exists():
        return False
    header, stat = cached.read_bytes()[:16], module.stat()
    return (int.from_bytes(header[8:12], "little") == int(stat.st_mtime) & 0xFFFFFFFF
            and int.from_bytes(header[12:16], "little") == stat.st_size & 0xFFFFFFFF)


def test_compile_bytecode_writes_missing_and_stale_bytecode(tmp_path):
    package = tmp_path / "pkg"
    (package / "sub").mkdir(parents=True)
    modules = [package / "__init__.py", package / "a.py", package / "sub" / "b.py"]
    for module in modules:
        module.write_text("X = 1\n")
    assert not any(_current_bytecode(m) for m in modules)
    assert compile_bytecode(package)
    assert all(_current_bytecode(m) for m in modules)
    modules[1].write_text("X = 22\n")                       # edited: its bytecode is stale
    os.utime(modules[1], (1e9, 1e9))
    assert not _current_bytecode(modules[1])
    assert compile_bytecode(package)
    assert all(_current_bytecode(m) for m in modules)
    (package / "bad.py").write_text("def (\n")
    assert not compile_bytecode(package)                   # a syntax error is reported


def test_workflow_compiles_the_library_where_imports_write_no_bytecode(tmp_path):
    """With PYTHONDONTWRITEBYTECODE set, loading the workflow (a dry run) leaves every module
    of the copy's package with current bytecode, so the jobs do not compile it again."""
    repo = copy_repo(tmp_path / "repo")
    modules = sorted((repo / "src" / "rollnoise").rglob("*.py"))
    assert modules and not any(_current_bytecode(m) for m in modules)
    snakemake(repo, "-n", "--configfile", TINY, PYTHONDONTWRITEBYTECODE="1")
    assert [m for m in modules if not _current_bytecode(m)] == []
