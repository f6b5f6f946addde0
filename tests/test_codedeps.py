"""rollnoise.codedeps: the module closure behind the workflow's code inputs."""

import pytest

from rollnoise.codedeps import imported_modules, module_closure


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
