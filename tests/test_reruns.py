"""Exact reruns: after one change, a dry run with every rerun trigger
schedules exactly the jobs the change feeds. The tiny study is built once in a temporary copy
of the repository; each case then changes one thing (an extra config file on top of the tiny
one, or an edited library file, restored afterwards) and inspects the scheduled jobs.

Cases that need a stage not yet in the workflow check the stages present (the rule names of
the absent stages simply never appear) and are extended as stages land.
"""

from __future__ import annotations

import modulefinder
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from workflow_helpers import ROOT, TINY, dry_run

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

# stage rules upstream of the track-side of the chain: a roughness or pad change must not
# schedule any of them
WHEEL_STAGES = {"mesh", "matrices", "modes", "campbell", "mobility"}
# sound power per wheel, its aggregation over wheels (study tables), the total rolling noise
# (wheel + rail + sleepers) and the results summary
SWL_AGGREGATES = {"swl", "swl_study", "total_swl", "results_report"}
# the total rolling noise and its figures: downstream of the rail BEM and of the wheel's SWL
TOTALS = {"total_swl", "figure_total"}


@pytest.fixture(scope="module")
def repo(tiny_study):
    repo, _ = tiny_study
    assert dry_run(repo, "--configfile", TINY) == [], "a finished study must be up to date"
    return repo


def _with_change(repo: Path, name: str, change: dict) -> list:
    extra = repo / f"change_{name}.yaml"
    extra.write_text(yaml.safe_dump(change))
    return dry_run(repo, "--configfile", TINY, extra.name)


def _rules(jobs) -> set[str]:
    return {j.rule for j in jobs}


def _is_figure(job) -> bool:
    return all("/figures/" in p for p in job.output)


def _tiny():
    return yaml.safe_load((Path(__file__).parent / "data/tiny/config.yaml").read_text())


def test_roughness_change_schedules_no_wheel_stage(repo):
    jobs = _with_change(repo, "roughness", {"roughness": {"extrapolation": "slope"}})
    rules = _rules(jobs)
    assert "roughness" in rules
    assert not rules & WHEEL_STAGES, rules
    assert not rules & {"track", "table_track"}, rules
    # the two-dimensional DPRS filter is nonlinear in the roughness: it is recomputed
    assert "contact_filter" in rules, rules
    # everything scheduled is the roughness itself or downstream of it
    allowed = {"roughness", "contact_filter", "response"} | SWL_AGGREGATES
    assert all(j.rule in allowed or _is_figure(j) or "/tables/" in j.output[0] for j in jobs)


def test_roughness_change_reruns_the_totals_never_the_rail_bem(repo):
    rules = _rules(_with_change(repo, "roughness", {"roughness": {"extrapolation": "slope"}}))
    assert "total_swl" in rules, rules
    assert "rail_radiation" in _all_rules(repo) and "rail_radiation" not in rules, rules


def _numeric_leaf(section, path=()):
    """(path, value) of the first number in a config section (depth first)."""
    for key, value in section.items():
        if isinstance(value, dict):
            found = _numeric_leaf(value, (*path, key))
            if found:
                return found
        elif isinstance(value, int | float) and not isinstance(value, bool) and value > 0:
            return (*path, key), value
    return None


def test_rail_profile_change_schedules_the_rail_bem_and_what_follows_only(repo):
    """A change of the rail_radiation section (the rail's cross-section and its BEM): the BEM,
    the totals, their figures and the report; no response, no wheel sound power."""
    section = yaml.safe_load((repo / "config/config.yaml").read_text())["rail_radiation"]
    path, value = _numeric_leaf(section)
    change = {}
    node = change
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value * 1.05 if isinstance(value, float) else value + 1
    jobs = _with_change(repo, "rail_section", {"rail_radiation": change})
    rules = _rules(jobs)
    assert {"rail_radiation", "total_swl", "results_report"} <= rules, rules
    assert all(j.rule in {"rail_radiation", "total_swl", "results_report"} or _is_figure(j)
               for j in jobs), rules
    figures = {p for j in jobs if _is_figure(j) for p in j.output}
    assert figures and all("/figures/total_" in p or "rail_radiation" in p
                           for p in figures), figures


def test_added_speed_reruns_that_speeds_responses_and_the_totals(repo):
    jobs = _speed_jobs(repo)
    rules = _rules(jobs)
    assert "total_swl" in rules and "rail_radiation" not in rules, rules
    assert {j.wildcards["speed"] for j in jobs if j.rule == "response"} == {"150"}


def test_sleeper_face_change_reruns_only_the_totals(repo):
    jobs = _with_change(repo, "sleeper", {"track": {"sleeper_radiation": {"width": 0.3}}})
    rules = _rules(jobs)
    assert "total_swl" in rules, rules
    assert all(j.rule in {"total_swl", "results_report"} or _is_figure(j) for j in jobs), rules


def test_pad_stiffness_schedules_track_and_downstream_only(repo):
    track = _tiny().get("track", {})
    vertical = {**track.get("vertical", {}), "pad_stiffness": 1.0e+8}
    jobs = _with_change(repo, "pad", {"track": {**track, "vertical": vertical}})
    rules = _rules(jobs)
    assert {"track", "table_track"} <= rules
    assert not rules & WHEEL_STAGES, rules
    assert not rules & {"roughness", "contact_filter"}, rules
    allowed = {"track", "table_track", "response"} | SWL_AGGREGATES
    assert all(j.rule in allowed or _is_figure(j) or "/tables/" in j.output[0] for j in jobs)


def _speed_jobs(repo):
    study = _tiny()["study"]
    speeds = sorted({*study["speeds_kmh"], 150})
    return _with_change(repo, "speed", {"study": {**study, "speeds_kmh": speeds}})


def test_added_speed_schedules_only_that_speeds_wheel_jobs(repo):
    jobs = _speed_jobs(repo)
    rules = _rules(jobs)
    assert not rules & {"mesh", "matrices", "modes", "campbell", "radiation"}, rules
    # track, contact filter and roughness do not depend on the speed list
    assert not rules & {"track", "contact_filter", "roughness", "table_track"}, rules
    # the response job evaluates its speed's wheel models itself: no mobility file is made
    # for a study speed (only Fig. 5's, at 350 km/h, which does not change)
    assert "mobility" in _all_rules(repo)
    assert not [j for j in jobs if j.rule == "mobility"], rules
    # the rest: aggregations over speeds (SWL, tables) and figures
    others = [j for j in jobs if "speed" not in j.wildcards]
    assert all(j.rule in SWL_AGGREGATES or _is_figure(j) or "/tables/" in j.output[0]
               or "wheel" in j.wildcards for j in others), others
    assert not any(j.rule in WHEEL_STAGES for j in others)


def test_added_speed_schedules_only_that_speeds_response(repo):
    responses = [j for j in _speed_jobs(repo) if j.rule == "response"]
    assert {j.wildcards["speed"] for j in responses} == {"150"}, responses


def test_damping_change_schedules_the_responses_and_the_mobility_file(repo):
    damping = {**yaml.safe_load((repo / "config/config.yaml").read_text())["damping"]}
    damping = {key: (2 * value if isinstance(value, float) else value)
               for key, value in damping.items()}
    rules = _rules(_with_change(repo, "damping", {"damping": damping}))
    # the wheel models feed the response jobs directly (their config slice includes damping)
    assert {"response", "mobility", "swl"} <= rules, rules
    assert not rules & {"mesh", "matrices", "modes", "campbell", "radiation", "track",
                        "roughness", "contact_filter"}, rules


def test_material_change_schedules_everything_from_matrices(repo):
    material = {**yaml.safe_load((repo / "config/config.yaml").read_text())["material"],
                "density": 7800.0}
    jobs = _with_change(repo, "material", {"material": material})
    rules = _rules(jobs)
    assert "mesh" not in rules
    present = _all_rules(repo)
    downstream = {"matrices", "modes", "campbell", "mobility", "response", "swl"} & present
    assert downstream <= rules, downstream - rules
    assert not rules & {"roughness"}, rules


# --- code edits: the rules a module edit reruns are those whose script imports it ----------

def _rule_scripts(repo: Path) -> dict[str, Path]:
    """rule name -> script file, read from the rule files (``use rule A as B`` inherits)."""
    scripts, aliases = {}, {}
    for smk in sorted((repo / "workflow/rules").glob("*.smk")):
        text = smk.read_text()
        for block in re.split(r"^(?=rule |use rule )", text, flags=re.MULTILINE):
            head = re.match(r"rule (\w+):", block)
            alias = re.match(r"use rule (\w+) as (\w+)", block)
            script = re.search(r"script:\s*\n\s*[\"']([^\"']+)[\"']", block)
            if head and script:
                scripts[head.group(1)] = (smk.parent / script.group(1)).resolve()
            elif alias:
                aliases[alias.group(2)] = alias.group(1)
    scripts.update({b: scripts[a] for b, a in aliases.items() if a in scripts})
    return scripts


def _all_rules(repo: Path) -> set[str]:
    return set(_rule_scripts(repo))


def _loaded_modules(repo: Path, scripts: dict[str, Path]) -> dict[str, tuple[set, set]]:
    """rule -> (eager, reachable) rollnoise modules of its script, from two independent
    references: ``eager`` is what Python's import machinery loads when the script's imports run
    (``sys.modules`` afterwards; rollnoise modules are unloaded between scripts, third-party
    ones stay to save time); ``reachable`` adds imports inside functions, found by the standard
    library's bytecode scanner ``modulefinder``."""
    code = ("import ast, sys\n"
            "for path in sys.argv[1:]:\n"
            "    for m in [m for m in sys.modules if m.split('.')[0] == 'rollnoise']:\n"
            "        del sys.modules[m]\n"
            "    for node in ast.parse(open(path).read()).body:\n"
            "        if isinstance(node, (ast.Import, ast.ImportFrom)):\n"
            "            exec(compile(ast.Module([node], []), path, 'exec'), {})\n"
            "    print(' '.join(m[len('rollnoise.'):] for m in sys.modules\n"
            "                   if m.startswith('rollnoise.')) or '-')")
    unique = sorted(set(scripts.values()))
    proc = subprocess.run([sys.executable, "-c", code, *map(str, unique)], cwd=repo,
                          capture_output=True, text=True, check=True,
                          env={"PYTHONPATH": str(repo / "src"), "MPLBACKEND": "Agg"})
    per_script = {}
    for script, line in zip(unique, proc.stdout.splitlines(), strict=True):
        eager = set(line.split()) - {"-"}
        finder = modulefinder.ModuleFinder(path=[str(repo / "src")])
        finder.run_script(str(script))
        reachable = {m[len("rollnoise."):] for m in finder.modules if m.startswith("rollnoise.")}
        per_script[script] = (eager, reachable | eager)
    out = {rule: per_script[script] for rule, script in scripts.items()}
    return out


@pytest.fixture(scope="module")
def declared(repo):
    """rule -> its input files, for every job of the tiny study (forced dry run)."""
    return {j.rule: set(j.input) for j in dry_run(repo, "--configfile", TINY, "--forceall")}


@pytest.fixture(scope="module")
def loaded(repo, declared):
    scripts = _rule_scripts(repo)
    return _loaded_modules(repo, {rule: scripts[rule] for rule in declared})


def _module_file(module: str) -> str:
    """src/rollnoise/... file of a dotted module name ("plots.track": plots/track.py)."""
    path = Path("src/rollnoise", *module.split("."))
    return str(path / "__init__.py") if (ROOT / path).is_dir() else f"{path}.py"


def _edit_and_dry_run(repo: Path, module: str):
    path = repo / _module_file(module)
    original = path.read_bytes()
    try:
        path.write_bytes(original + b"\n# an edit that changes the file's content\n")
        return dry_run(repo, "--configfile", TINY)
    finally:
        path.write_bytes(original)


@pytest.mark.parametrize("module", ["bands", "contact", "geometry", "fe"])
def test_module_edit_reruns_exactly_the_rules_that_import_it(repo, declared, loaded, module):
    target = _module_file(module)
    declaring = {rule for rule, inputs in declared.items() if target in inputs}
    eager_users = {rule for rule, (eager, _) in loaded.items() if module in eager}
    any_users = {rule for rule, (_, reachable) in loaded.items() if module in reachable}
    assert eager_users, f"no rule of the tiny study uses rollnoise.{module}?"
    # every rule that loads the module declares it; none declares it without reaching it
    assert eager_users <= declaring, eager_users - declaring
    assert declaring <= any_users, declaring - any_users
    jobs = _edit_and_dry_run(repo, module)
    assert {j.rule for j in jobs if target in j.input} == declaring
    # everything else scheduled is downstream of a job that uses the module
    assert all("updated by another job" in j.reason for j in jobs if target not in j.input)


def test_every_script_rule_declares_datasets(declared, loaded):
    """datasets (NetCDF writing) is declared by every rule whose script loads it (the code
    inputs are derived from the scripts' imports, rollnoise.codedeps)."""
    assert {rule for rule, (eager, _) in loaded.items() if "datasets" in eager} <= \
        {rule for rule, inputs in declared.items() if "src/rollnoise/datasets.py" in inputs}


@pytest.mark.parametrize("module", ["plots.mesh", "plots.track"])
def test_plotting_edit_reruns_only_figures(repo, module):
    jobs = _edit_and_dry_run(repo, module)
    assert jobs, f"editing rollnoise.{module} must rerun its figures"
    assert all(_is_figure(j) for j in jobs), [j.rule for j in jobs if not _is_figure(j)]


# --- the rail BEM: its profile reruns it and its figure only; nothing upstream of the noise
# on the wheel or track side reruns it (the efficiencies are tabulated over k_x/k) -----------

RAIL_BEM = {"rail_radiation", "figure_rail_radiation"}


def test_rail_radiation_profile_change_reruns_only_the_rail_bem(repo):
    original = repo / "config/rails/60E1.csv"
    text = original.read_text()
    changed = text.replace("0.00825,0.12200,web", "0.00850,0.12200,web")
    assert changed != text
    (repo / "config/rails/changed.csv").write_text(changed)
    jobs = _with_change(repo, "rail_profile",
                        {"rail_radiation": {"profile": "config/rails/changed.csv"}})
    # results_report names the config files in its params: the extra file reruns it (and
    # it reports the totals); the totals follow the rail's efficiencies
    assert _rules(jobs) - {"results_report"} == RAIL_BEM | TOTALS, _rules(jobs)
    # editing the profile file itself (an input of the rule) reruns exactly the rail BEM and
    # what follows it
    before = original.read_bytes()
    try:
        original.write_text(changed)
        assert _rules(dry_run(repo, "--configfile", TINY)) - {"results_report"} == \
            RAIL_BEM | TOTALS
    finally:
        original.write_bytes(before)


def test_rail_radiation_not_rerun_by_roughness_track_wheel_or_speed_changes(repo):
    track = _tiny().get("track", {})
    material = {**yaml.safe_load((repo / "config/config.yaml").read_text())["material"],
                "density": 7800.0}
    changes = {
        "roughness": {"roughness": {"extrapolation": "slope"}},
        "pad": {"track": {**track, "vertical": {**track.get("vertical", {}),
                                                "pad_stiffness": 1.0e+8}}},
        "material": {"material": material},
        "speed": {"study": {**_tiny()["study"], "speeds_kmh": [100, 150, 200]}},
        "wheel_radiation": {"radiation": {"elements_per_wavelength": 8}},
    }
    for name, change in changes.items():
        rules = _rules(_with_change(repo, f"rail_{name}", change))
        assert rules, name
        assert not rules & RAIL_BEM, (name, rules)
    wheel = repo / "tests/data/tiny/wheels/straight_web.yaml"
    before = wheel.read_bytes()
    try:
        wheel.write_bytes(before + b"\n# an edit of the wheel profile file\n")
        rules = _rules(dry_run(repo, "--configfile", TINY))
        assert "mesh" in rules and not rules & RAIL_BEM, rules
    finally:
        wheel.write_bytes(before)
