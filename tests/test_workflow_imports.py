"""The modules the Snakefile imports when it loads (config checks, slices, study plans, code
inputs) stay light: numpy at most, no xarray, pandas, scipy or matplotlib, so a dry run and
every job's DAG build do not pay for them (about 2 s of CPU a Snakemake invocation)."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("xarray", "pandas", "scipy", "matplotlib")
IMPORT = re.compile(r"^(?:from (rollnoise[\w.]*) import ([\w, ]+)|import (rollnoise[\w.]*))", re.M)


def workflow_modules() -> list[str]:
    """The rollnoise modules imported at top level by the Snakefile and its rule files."""
    files = [ROOT / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    found = set()
    for match in (m for f in files for m in IMPORT.finditer(f.read_text())):
        if match.group(1) == "rollnoise":          # from rollnoise import studies as ...
            found |= {f"rollnoise.{n.split()[0]}" for n in match.group(2).split(",")}
        else:
            found.add(match.group(1) or match.group(3))
    return sorted(found)


def loaded_after(modules) -> list[str]:
    code = "import sys\n" + "".join(f"import {m}\n" for m in modules) + (
        f"print(' '.join(m for m in {HEAVY!r} if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, env={"PYTHONPATH": str(ROOT / "src")})
    return proc.stdout.split()


def test_the_snakefile_imports_no_heavy_package():
    modules = workflow_modules()
    assert {"rollnoise.config", "rollnoise.studies", "rollnoise.stage_checks",
            "rollnoise.rail_profile"} <= set(modules)
    assert loaded_after(modules) == []


def test_the_check_detects_a_heavy_import():
    assert loaded_after(["rollnoise.datasets"]) == ["xarray", "pandas"]
