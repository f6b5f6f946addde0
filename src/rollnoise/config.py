"""Study configuration: loading, and the checks a JSON schema cannot express.

The schema (``workflow/schemas/config.schema.yaml``) fixes keys, types and ranges; this module
adds cross-key rules (fmin < fmax, wheel files exist) so that a bad config stops with one
sentence naming the file, the key and the fix, before any job starts.
"""

from __future__ import annotations

import copy
import functools
import os
import re
from collections.abc import Mapping
from pathlib import Path

import yaml

#: libyaml's parser where PyYAML was built with it (same documents, ~10x faster than Python's)
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

MODELS = (
    "nonrotating",
    "moving_load",
    "eulerian",
    "eulerian_stress_stiffening",
    "moving_load_rotating_frame",
)


class ConfigError(ValueError):
    """A configuration value is invalid; the message names file, key and fix."""


def safe_load(text: str):
    """``yaml.safe_load`` with libyaml's parser when available."""
    return yaml.load(text, Loader=_SAFE_LOADER)


def load_yaml(path: str | os.PathLike) -> dict:
    """Read a YAML mapping, with an error naming the file if it is not one.

    Snakemake evaluates the rules' input and params functions for every job, and several of
    them read the wheel profiles and the schema: the parsed file is kept per (path,
    modification time, size), so a file is parsed once per version, and each caller gets its
    own copy."""
    path = Path(path)
    data = _cached_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level")
    return copy.deepcopy(data)


def _cached_yaml(path: Path):
    """The parsed content of the YAML file ``path``, shared by every caller (not a copy), with
    an error naming the file if it is missing or not YAML."""
    try:
        stat = path.stat()
        return _parsed_yaml(str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None


@functools.lru_cache(maxsize=256)
def _parsed_yaml(path: str, mtime_ns: int, size: int):
    return safe_load(Path(path).read_text())


def _source(source, parts) -> str:
    return source.where(parts) if hasattr(source, "where") else str(source)


def check_config(config: Mapping, source="config") -> None:
    """Cross-key checks of a schema-valid config; raise :class:`ConfigError` on the first.

    ``source`` is a file name or a :class:`ConfigSources` (then the file that set the key is
    named).
    """
    study = config["study"]
    for i, model in enumerate(study.get("models", ())):
        if model not in MODELS:
            raise ConfigError(
                f"{_source(source, ['study', 'models', i])}: study.models[{i}] = '{model}' is "
                f"not a model; allowed: {', '.join(MODELS)}")
    for key in ("speeds_kmh", "campbell_speeds_kmh"):
        for i, v in enumerate(study.get(key, ())):
            low = 0 if key == "speeds_kmh" else -1
            if isinstance(v, bool) or not isinstance(v, int | float) or not v > low:
                raise ConfigError(
                    f"{_source(source, ['study', key, i])}: study.{key}[{i}] = {v!r} is not "
                    f"allowed; allowed: numbers {'>' if low == 0 else '>='} 0 (km/h)")
    freq = config.get("frequency", {})
    if freq and not freq["min_hz"] < freq["max_hz"]:
        raise ConfigError(
            f"{_source(source, ['frequency', 'min_hz'])}: frequency.min_hz ({freq['min_hz']}) "
            f"must be below frequency.max_hz ({freq['max_hz']}); allowed: min_hz < max_hz")
    if freq and not freq["step_hz"] > 0:
        raise ConfigError(f"{_source(source, ['frequency', 'step_hz'])}: frequency.step_hz = "
                          f"{freq['step_hz']} is not allowed; allowed: numbers > 0 (Hz)")
    fmax = config.get("modes", {}).get("fmax_hz")
    if freq and fmax is not None and not fmax >= freq["max_hz"]:
        raise ConfigError(
            f"{_source(source, ['modes', 'fmax_hz'])}: modes.fmax_hz = {fmax} is below "
            f"frequency.max_hz = {freq['max_hz']}: the modal basis would not reach the analysis "
            f"range; allowed: modes.fmax_hz >= frequency.max_hz (1.5 x recommended)")
    wheels_dir = Path(config.get("wheels_dir", "config/wheels"))
    for i, wheel in enumerate(study["wheels"]):
        if not (wheels_dir / f"{wheel}.yaml").exists():
            have = sorted(p.stem for p in wheels_dir.glob("*.yaml"))
            raise ConfigError(
                f"{_source(source, ['study', 'wheels', i])}: study.wheels[{i}] = '{wheel}' has "
                f"no profile file {wheels_dir / (wheel + '.yaml')}; allowed: "
                f"{', '.join(have) or 'none'} (add the file or fix the name)")
    rb = config.get("wheelset_rigid_body") or {}
    fallback = rb.get("without_wheelset") or {}
    missing = [k for k in RIGID_BODY_KEYS if rb.get(k) is None and fallback.get(k) is None]
    clamped = [w for w in rb.get("apply_to", []) if w in study["wheels"]]
    if clamped and missing and wheelset_wheel(config) is None:
        raise ConfigError(
            f"{_source(source, ['wheelset_rigid_body', missing[0]])}: wheelset_rigid_body."
            f"{missing[0]} is null (take it from the mesh of the study's wheelset) but "
            f"study.wheels has no profile of kind wheelset and without_wheelset gives none; "
            f"allowed: a number, or a wheelset profile in study.wheels")
    check_config_files(config, source)


def config_files(config: Mapping) -> list[tuple[list, str, str]]:
    """Every file the config names, as (key path, file path, what the file must be).

    These are the files the rules read as inputs: wheel profiles under ``wheels_dir``, the
    tables of the listed ``studies`` under ``studies_dir``, the roughness spectra (the main one
    with ``roughness.spectrum: file``), the contact filter table, the radiation efficiency
    table and the rail profile of ``rail_radiation``. Paths are relative to the working
    directory of the workflow.
    """
    out = []
    wheels_dir = Path(config.get("wheels_dir", "config/wheels"))
    for i, wheel in enumerate(config.get("study", {}).get("wheels", ())):
        out.append((["study", "wheels", i], str(wheels_dir / f"{wheel}.yaml"),
                    "wheel profile (YAML)"))
    studies_dir = Path(config.get("studies_dir", "config/studies"))
    for i, name in enumerate(config.get("studies", ())):
        out.append((["studies", i], str(studies_dir / f"{name}.tsv"),
                    "parameter-study table (TSV)"))
    rough = config.get("roughness", {})
    if rough.get("spectrum") == "file":          # the file is read only then
        out.append((["roughness", "file"], rough.get("file"),
                    "roughness spectrum CSV (wavelength_m,level_db)"))
    if rough.get("wheel_file"):
        out.append((["roughness", "wheel_file"], rough["wheel_file"],
                    "roughness spectrum CSV (wavelength_m,level_db)"))
    table = config.get("contact", {}).get("filter", {}).get("table")
    if table:
        out.append((["contact", "filter", "table"], table,
                    "contact filter CSV (wavelength_m,filter_db)"))
    table = config.get("radiation", {}).get("table")
    if table:
        out.append((["radiation", "table"], table,
                    "radiation efficiency CSV (n,frequency_hz,sigma_radial,sigma_axial)"))
    if "rail_radiation" in config:
        profile = (config["rail_radiation"] or {}).get("profile", "config/rails/60E1.csv")
        out.append((["rail_radiation", "profile"], profile, "rail profile CSV (y_m,z_m,tag)"))
    return out


def check_config_files(config: Mapping, source="config") -> None:
    """Raise one :class:`ConfigError` for the first file named by the config that is missing,
    not a file or unreadable, naming the config file, the key and the path.

    The workflow runs this at parse time, before any job: a rule whose input file is missing
    would otherwise keep an existing output from an earlier run (a missing ``roughness.file``
    would silently reuse the old ``roughness.nc``).
    """
    for parts, path, what in config_files(config):
        key = _as_path(parts)
        where = f"{_source(source, parts)}: {key}"
        if path is None:
            raise ConfigError(f"{where} is null but roughness.spectrum is 'file'; give the path "
                              f"of a {what}, or use roughness.spectrum: iso3095_2013")
        file = Path(path)
        problem = None
        if not file.exists():
            problem = "no such file"
        elif not file.is_file():
            problem = "not a file"
        else:
            try:
                with open(file, "rb") as fh:
                    fh.read(1)
            except OSError as exc:
                problem = f"cannot read the file ({exc.strerror})"
        if problem:
            raise ConfigError(
                f"{where} = '{path}': {problem} ({file.resolve()}); give the path of a readable "
                f"{what}, relative to the workflow directory {Path.cwd()}")


#: rigid-body values of ``wheelset_rigid_body`` that the wheelset mesh provides when null
RIGID_BODY_KEYS = ("mass", "roll_inertia")


def wheelset_wheel(config: Mapping) -> str | None:
    """The first wheel of ``study.wheels`` whose profile is of kind ``wheelset``, or None."""
    wheels_dir = Path(config.get("wheels_dir", "config/wheels"))
    for wheel in config["study"]["wheels"]:
        path = wheels_dir / f"{wheel}.yaml"
        if path.is_file() and _profile_kind(path) == "wheelset":
            return wheel
    return None


def _profile_kind(path: Path):
    """The ``kind`` of a wheel profile file, without the copy of the whole profile that
    :func:`load_yaml` gives each caller (the rules' input functions ask for every job)."""
    data = _cached_yaml(path)
    return data.get("kind") if isinstance(data, dict) else None


def rigid_body_params(config: Mapping, wheel: str) -> dict | None:
    """The ``wheelset_rigid_body`` slice for the wheel models of ``wheel`` (without
    ``apply_to``), or None if the wheel gets no rigid-body terms (the free wheelset, or not in
    apply_to). A study without a wheelset profile takes a null mass or roll inertia from
    ``without_wheelset`` (recorded as ``source``)."""
    rb = config.get("wheelset_rigid_body")
    if not rb or wheel not in rb.get("apply_to", []):
        return None
    out = {k: v for k, v in rb.items() if k not in ("apply_to", "without_wheelset")}
    fallback = rb.get("without_wheelset") or {}
    missing = [k for k in RIGID_BODY_KEYS if out.get(k) is None]
    if missing and wheelset_wheel(config) is None and all(
            fallback.get(k) is not None for k in missing):
        out.update({k: fallback[k] for k in missing})
        out["source"] = "config without_wheelset (the study has no wheelset profile)"
    return out


def rigid_body_mesh_wheel(config: Mapping, wheel: str) -> str | None:
    """The wheel whose ``rigid_body.nc`` (mass and roll inertia from its mesh) the mobility of
    ``wheel`` reads: the study's wheelset when ``wheel`` gets rigid-body terms and mass or
    roll_inertia is null; None when the config gives both (an explicit override) or the wheel
    gets none."""
    rb = rigid_body_params(config, wheel)
    if rb is None or all(rb.get(k) is not None for k in RIGID_BODY_KEYS):
        return None
    return wheelset_wheel(config)


def radiation_wheel(config: Mapping, wheel: str) -> str:
    """The wheel whose ``radiation.nc`` the sound power of ``wheel`` uses: its own for modal
    radiation (the modal radiation resistance belongs to its own modes), else
    ``radiation.efficiencies_from`` (default: its own)."""
    rad = config.get("radiation", {})
    if rad.get("model", "efficiency") == "modal":
        return wheel
    return rad.get("efficiencies_from", {}).get(wheel, wheel)


def borrows_efficiencies(config: Mapping, wheel: str) -> bool:
    """Whether ``radiation.efficiencies_from`` gives ``wheel`` another wheel's efficiencies."""
    return config.get("radiation", {}).get("efficiencies_from", {}).get(wheel, wheel) != wheel


def own_radiation(config: Mapping, wheel: str) -> bool:
    """The wheel's own BEM is needed: modal radiation, or no other wheel's efficiencies
    borrowed (the wheelset's BEM is the most expensive job of the study)."""
    modal = config.get("radiation", {}).get("model", "efficiency") == "modal"
    return modal or not borrows_efficiencies(config, wheel)


def _as_path(parts) -> str:
    """Dotted key of a JSON path: ('study', 'speeds_kmh', 1) -> 'study.speeds_kmh[1]'."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _defines(data, parts) -> bool:
    for p in parts:
        if isinstance(data, Mapping) and p in data:
            data = data[p]
        elif isinstance(data, list) and isinstance(p, int) and p < len(data):
            data = data[p]
        else:
            return False
    return True


class ConfigSources:
    """The config files merged into the study config, to name the one a key came from.

    Snakemake loads the Snakefile's ``configfile`` first and then every ``--configfile`` on top
    (later files win), so the last file that defines a key is the one to fix.
    """

    def __init__(self, files=(), overrides: Mapping | None = None):
        self.files = list(dict.fromkeys(_relative(str(f)) for f in files))  # a file once
        self.data = {}
        for f in self.files:
            try:
                self.data[f] = safe_load(Path(f).read_text()) or {}
            except (OSError, yaml.YAMLError):
                self.data[f] = {}
        self.overrides = dict(overrides or {})

    def __str__(self) -> str:
        return ", ".join(self.files) or "config"

    def where(self, parts) -> str:
        """The file (or ``--config``) that sets the key at ``parts``; its parent if none does."""
        parts = list(parts)
        while parts:
            if _defines(self.overrides, parts):
                return "command line --config"
            for f in reversed(self.files):
                if _defines(self.data[f], parts):
                    return f
            parts.pop()
        return str(self)


def _relative(path) -> str:
    rel = os.path.relpath(path)
    return str(path) if rel.startswith("..") else rel


def _schema_at(schema: Mapping, root: Mapping) -> Mapping:
    ref = schema.get("$ref")
    if isinstance(ref, str) and ref.startswith("#/"):
        target = root
        for key in ref[2:].split("/"):
            target = target[key]
        return {**target, **{k: v for k, v in schema.items() if k != "$ref"}}
    return schema


def _description(root: Mapping, schema_path: list):
    """The innermost ``description`` on the way to a failing schema keyword (``$ref``s and
    array ``items`` followed), so a bad list item is described by its list."""
    node, desc = root, root.get("description")
    for step in schema_path:
        node = _schema_at(node, root) if isinstance(node, Mapping) else node
        try:
            node = node[step]
        except (KeyError, IndexError, TypeError):
            break
        if isinstance(node, Mapping):
            node = _schema_at(node, root)
            if isinstance(node.get("description"), str):
                desc = node["description"]
    return desc if desc is not root.get("description") else None


def _explain(error, root: Mapping) -> tuple[list, str]:
    """(key path, one sentence) for a jsonschema validation error."""
    parts = list(error.absolute_path)
    key = _as_path(parts)
    value = error.instance
    schema = _schema_at(error.schema, root) if isinstance(error.schema, Mapping) else {}
    kind = error.validator
    arg = error.validator_value
    desc = _description(root, list(error.schema_path)[:-1])
    about = f" ({desc})" if isinstance(desc, str) and kind not in ("additionalProperties",
                                                                   "required") else ""
    if kind == "additionalProperties":
        allowed = sorted(schema.get("properties", {}))
        extra = sorted(set(value) - set(allowed)) if isinstance(value, Mapping) else []
        name = extra[0] if extra else "?"
        where = f"{key}." if parts else ""
        return parts + [name], (f"{where}{name}: unknown key; allowed keys"
                                f"{' in ' + key if parts else ''}: {', '.join(allowed)}")
    if kind == "required":
        missing = [k for k in arg if not isinstance(value, Mapping) or k not in value]
        name = missing[0] if missing else "?"
        return parts, (f"{key + '.' if parts else ''}{name}: required key is missing; give it "
                       f"(required in {key}: {', '.join(arg)})")
    if kind == "type":
        types = arg if isinstance(arg, list) else [arg]
        hint = ""
        if isinstance(value, str) and {"number", "integer"} & set(types):
            if re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+", value.strip()):
                hint = " (YAML reads this as text: write a dot and a signed exponent, e.g. 2.1e+11)"
            elif re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)", value.strip()):
                hint = " (write the number without quotes)"
        return parts, (f"{key} = {value!r} has the wrong type; allowed: "
                       f"{' or '.join(types)}{about}{hint}")
    if kind == "enum":
        return parts, f"{key} = {value!r} is not allowed; allowed: {', '.join(map(str, arg))}"
    bounds = {"exclusiveMinimum": "> {}", "minimum": ">= {}", "exclusiveMaximum": "< {}",
              "maximum": "<= {}"}
    if kind in bounds:
        allowed = [bounds[k].format(schema[k]) for k in bounds if k in schema]
        return parts, f"{key} = {value!r} is out of range; allowed: {' and '.join(allowed)}{about}"
    if kind == "minItems":
        return parts, f"{key} is empty; give at least {arg} item(s){about}"
    if kind == "uniqueItems":
        return parts, f"{key} = {value!r} has repeated items; allowed: each value once{about}"
    if kind == "pattern":
        return parts, f"{key} = {value!r} is not allowed; allowed: names matching {arg}{about}"
    return parts, f"{key}: {error.message}{about}"


def validate_config(config: Mapping, schema_path: str | os.PathLike,
                    sources: ConfigSources | None = None) -> None:
    """Check ``config`` against the JSON schema; raise :class:`ConfigError` with one sentence
    naming the config file, the key and the allowed values for the first problem found."""
    import jsonschema

    schema = load_yaml(schema_path)
    validator = jsonschema.Draft202012Validator(schema)
    error = jsonschema.exceptions.best_match(validator.iter_errors(dict(config)))
    if error is None:
        return
    parts, sentence = _explain(error, schema)
    where = sources.where(parts) if sources is not None else "config"
    raise ConfigError(f"{where}: {sentence}")
