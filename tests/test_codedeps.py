"""rollnoise.codedeps: the module closure behind the workflow's code inputs."""

import pytest

from rollnoise.codedeps import imported_modules, module_closure, script_files, script_modules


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
