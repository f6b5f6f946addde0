"""A bad config stops before any job with one sentence naming the file, the key and the
allowed values: rollnoise.config directly, then `snakemake -n` on a
repository copy."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from rollnoise.config import ConfigError, ConfigSources, check_config, load_yaml, validate_config
from workflow_helpers import ROOT, TINY, copy_repo, snakemake

SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"

# (name, change merged over the tiny config, key named in the message, allowed values named)
BAD = [
    ("unknown_key", {"frequency": {"maxhz": 3000.0}}, "frequency.maxhz", "max_hz"),
    ("unknown_top_key", {"speeds_kmh": [100]}, "speeds_kmh", "study"),
    ("wrong_type", {"harmonics": {"max": "two"}}, "harmonics.max", "integer"),
    ("yaml_exponent", {"material": {"youngs_modulus": "2.1e11"}}, "material.youngs_modulus",
     "2.1e+11"),
    ("zero_speed", {"study": {"speeds_kmh": [0, 100]}}, "study.speeds_kmh[0]", "> 0"),
    ("negative_speed", {"study": {"speeds_kmh": [100, -50]}}, "study.speeds_kmh[1]", "> 0"),
    ("fmin_above_fmax", {"frequency": {"min_hz": 3000.0}}, "frequency.min_hz", "min_hz < max_hz"),
    ("zero_step", {"frequency": {"step_hz": 0.0}}, "frequency.step_hz", "> 0"),
    ("unknown_grid", {"frequency": {"grid": "logarithmic"}}, "frequency.grid", "adaptive"),
    ("quadrature_points", {"frequency": {"adaptive": {"points_per_bandwidth": 0}}},
     "frequency.adaptive.points_per_bandwidth", ">= 1"),
    ("quadrature_width", {"frequency": {"adaptive": {"max_width": 0.5}}},
     "frequency.adaptive.max_width", "<= 0.25"),
    ("quadrature_key", {"frequency": {"adaptive": {"points": 4}}},
     "frequency.adaptive.points", "points_per_decade"),
    ("damping_one", {"damping": {"n1": 1.0}}, "damping.n1", "< 1"),
    ("damping_negative", {"damping": {"n0": -0.01}}, "damping.n0", ">= 0"),
    ("negative_harmonics", {"harmonics": {"max": -1}}, "harmonics.max", ">= 0"),
    ("sleeper_face_zero", {"track": {"sleeper_radiation": {"width": 0.0}}},
     "track.sleeper_radiation.width", "> 0"),
    ("missing_wheel", {"study": {"wheels": ["no_such_wheel"]}}, "study.wheels[0]",
     "straight_web"),
    ("unknown_model", {"study": {"models": ["eulerian", "lagrangian"]}}, "study.models[1]",
     "moving_load_rotating_frame"),
    ("basis_below_analysis_range", {"modes": {"fmax_hz": 1500.0}}, "modes.fmax_hz",
     "modes.fmax_hz >= frequency.max_hz"),
    # files the config names: checked before any job (a missing input would otherwise let
    # Snakemake keep an old output), the message names the key and the path
    ("missing_roughness_file", {"roughness": {"spectrum": "file", "file": "no_such.csv"}},
     "roughness.file", "'no_such.csv': no such file"),
    ("null_roughness_file", {"roughness": {"spectrum": "file", "file": None}},
     "roughness.file", "null"),
    ("missing_wheel_roughness", {"roughness": {"wheel_file": "no_such_wheel.csv"}},
     "roughness.wheel_file", "'no_such_wheel.csv': no such file"),
    ("roughness_file_is_a_folder", {"roughness": {"spectrum": "file", "file": "config"}},
     "roughness.file", "'config': not a file"),
    ("missing_radiation_table", {"radiation": {"table": "no_such.csv"}}, "radiation.table",
     "'no_such.csv': no such file"),
    ("missing_contact_filter_table", {"contact": {"filter": {"table": "no_such.csv"}}},
     "contact.filter.table", "'no_such.csv': no such file"),
    ("missing_study_table", {"studies": ["no_such_study"]}, "studies[0]",
     "no_such_study.tsv': no such file"),
]


def _merge(base: dict, change: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in change.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _tiny_config() -> dict:
    base = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    return _merge(base, yaml.safe_load((ROOT / TINY).read_text()))


def _check(config, sources):
    validate_config(config, SCHEMA, sources)
    check_config(config, sources)


@pytest.mark.parametrize(("name", "change", "key", "allowed"), BAD, ids=[b[0] for b in BAD])
def test_check_names_file_key_and_allowed(tmp_path, monkeypatch, name, change, key, allowed):
    monkeypatch.chdir(ROOT)
    bad = tmp_path / f"{name}.yaml"
    bad.write_text(yaml.safe_dump(change))
    config = _merge(_tiny_config(), change)
    sources = ConfigSources(["config/config.yaml", TINY, bad])
    with pytest.raises(ConfigError) as err:
        _check(config, sources)
    message = str(err.value)
    assert message.startswith(f"{bad}: "), message  # the file that set the bad value
    assert key in message and allowed in message, message
    assert "\n" not in message


def test_valid_configs_pass(monkeypatch):
    monkeypatch.chdir(ROOT)
    for files in (["config/config.yaml"], ["config/config.yaml", TINY],
                  ["config/config.yaml", "config/quick.yaml"]):
        config = {}
        for f in files:
            config = _merge(config, yaml.safe_load(Path(f).read_text()))
        _check(config, ConfigSources(files))


def test_sources_name_the_last_file_that_sets_a_key(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.yaml").write_text("x: {y: 1, z: 2}\n")
    (tmp_path / "b.yaml").write_text("x: {y: 3}\n")
    sources = ConfigSources([tmp_path / "a.yaml", tmp_path / "b.yaml"], {"w": 1})
    assert sources.where(["x", "y"]) == "b.yaml"
    assert sources.where(["x", "z"]) == "a.yaml"
    assert sources.where(["x", "q"]) == "b.yaml"   # parent set last in b
    assert sources.where(["w"]) == "command line --config"


# --- the same through snakemake: one message, no job, no results --------------------------

THROUGH_SNAKEMAKE = {"unknown_key", "wrong_type", "zero_speed", "fmin_above_fmax",
                     "missing_wheel", "unknown_model", "missing_roughness_file",
                     "missing_radiation_table"}


@pytest.fixture(scope="module")
def repo(tmp_path_factory):
    return copy_repo(tmp_path_factory.mktemp("config_repo"))


@pytest.mark.workflow
@pytest.mark.parametrize(("name", "change", "key", "allowed"),
                         [b for b in BAD if b[0] in THROUGH_SNAKEMAKE],
                         ids=[b[0] for b in BAD if b[0] in THROUGH_SNAKEMAKE])
def test_snakemake_stops_before_any_job(repo, name, change, key, allowed):
    bad = repo / f"{name}.yaml"
    bad.write_text(yaml.safe_dump(change))
    proc = snakemake(repo, "-n", "--configfile", TINY, bad.name, check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    lines = [line for line in text.splitlines() if key in line]
    assert len(lines) == 1, text           # one message ...
    assert lines[0].startswith(f"{bad.name}: ") and allowed in lines[0], lines[0]
    assert "Building DAG" not in text and "rule " not in text, text   # ... before any job
    assert not (repo / "results").exists() and not (repo / "logs").exists()


@pytest.mark.workflow
@pytest.mark.parametrize("name", ["missing_roughness_file", "missing_radiation_table"])
def test_missing_file_stops_even_with_old_results(tiny_study, name):
    """With a complete earlier study in results/, a config naming a missing file still stops
    at parse time (Snakemake alone would keep the old roughness.nc and run on with it)."""
    repo, _ = tiny_study
    _, change, key, allowed = next(b for b in BAD if b[0] == name)
    assert (repo / "results/roughness.nc").is_file()
    bad = repo / f"{name}.yaml"
    bad.write_text(yaml.safe_dump(change))
    try:
        proc = snakemake(repo, "-n", "--configfile", TINY, bad.name, check=False)
    finally:
        bad.unlink()
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text
    lines = [line for line in text.splitlines() if key in line]
    assert len(lines) == 1 and lines[0].startswith(f"{bad.name}: ") and allowed in lines[0], text
    assert "Building DAG" not in text and "rule " not in text, text


def test_load_yaml_reads_a_changed_file_again_and_returns_independent_copies(tmp_path):
    """The parsed-file cache is keyed by modification time and size: an edited file is parsed
    again, and a caller that changes its mapping does not change the next caller's."""
    path = tmp_path / "profile.yaml"
    path.write_text("kind: straight_web\nradius: [0.46, 0.44]\n")
    first = load_yaml(path)
    first["radius"].append(0.1)
    assert load_yaml(path) == {"kind": "straight_web", "radius": [0.46, 0.44]}
    path.write_text("kind: wheelset\nradius: [0.5]\n")
    assert load_yaml(path) == {"kind": "wheelset", "radius": [0.5]}


@pytest.mark.parametrize("text, needle", [("kind: [unclosed\n", "not valid YAML"),
                                          ("- a list\n", "expected a mapping")])
def test_load_yaml_errors_name_the_file(tmp_path, text, needle):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=needle) as info:
        load_yaml(path)
    assert str(path) in str(info.value)
    with pytest.raises(ConfigError, match="file not found"):
        load_yaml(tmp_path / "missing.yaml")
