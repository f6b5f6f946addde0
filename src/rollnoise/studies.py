"""Parameter studies: a table of variants (one row each) over dotted config keys.

A study file ``{studies_dir}/{name}.tsv`` is tab-separated with a ``variant`` column (the
variant's name, its results folder ``results/studies/{name}/{variant}/``) and one column per
changed value, named by its dotted key:

- a config key, e.g. ``track.vertical.pad_stiffness`` (must exist in the study config);
- a wheel-profile value, ``wheel.{wheel}.{key...}``, e.g.
  ``wheel.straight_web.dimensions.web_thickness`` overrides ``dimensions.web_thickness`` of
  ``{wheels_dir}/straight_web.yaml`` (any dimension of the profile's kind may be given).

Each row's values replace the base values; everything a variant does not change is shared
with the main study. :func:`load_study` checks the table (one clear :class:`ConfigError` for a
missing ``variant`` column, duplicate or unsafe variant names, unknown keys, or a cell of the
wrong type) before any job runs. The comparison tables of a study's results are
:mod:`rollnoise.study_tables` (this module is light: the Snakefile imports it when it loads).
"""

from __future__ import annotations

import copy
import csv
import dataclasses
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from rollnoise.config import ConfigError, load_yaml

WHEEL_PREFIX = "wheel."
_NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")


@dataclasses.dataclass(frozen=True)
class Study:
    """A loaded study: its name, file, the overrides of each variant (dotted key -> value,
    in table order) and the table line of each variant (for error messages)."""

    name: str
    path: str
    variants: dict[str, dict[str, object]]
    changed: dict[str, dict[str, object]]
    lines: dict[str, int] = dataclasses.field(default_factory=dict)

    def where(self, variant: str) -> str:
        """``{path}, line {line}, variant {variant}``: where a variant's values are written."""
        return f"{self.path}, line {self.lines.get(variant, '?')}, variant {variant}"

    def changes(self, variant: str) -> dict[str, object]:
        """The overrides of ``variant`` that change the base study: config values that differ,
        and profile values that change the wheel's outline (a variant equal to the base study
        shares every result with it)."""
        return self.changed[variant]

    @property
    def keys(self) -> list[str]:
        return list(next(iter(self.variants.values())))

    @property
    def reference(self) -> str:
        """The variant the others are compared with: the first that equals the main study (no
        changes), else the first of the table."""
        return next((v for v in self.variants if not self.changed[v]), next(iter(self.variants)))


def _lookup(data, parts):
    for p in parts:
        if not isinstance(data, Mapping) or p not in data:
            raise KeyError(p)
        data = data[p]
    return data


def _dimension_names(kind: str) -> set[str]:
    from rollnoise import geometry

    cls = geometry.WheelsetDimensions if kind == "wheelset" else geometry.WheelDimensions
    return {f.name for f in dataclasses.fields(cls)}


def _base_value(key: str, config: Mapping, wheels_dir: Path, where: str):
    """The value a dotted ``key`` replaces (``None`` when a profile dimension is defaulted);
    :class:`ConfigError` naming the allowed keys if it names nothing."""
    if key.startswith(WHEEL_PREFIX):
        wheel, _, rest = key[len(WHEEL_PREFIX):].partition(".")
        profile_path = wheels_dir / f"{wheel}.yaml"
        if not wheel or not profile_path.is_file():
            have = ", ".join(sorted(p.stem for p in wheels_dir.glob("*.yaml")))
            raise ConfigError(f"{where}: column '{key}': no wheel profile {profile_path}; "
                              f"allowed: wheel.{{{have}}}.<profile key>")
        profile = load_yaml(profile_path)
        parts = rest.split(".") if rest else []
        if len(parts) == 2 and parts[0] == "dimensions" and profile.get("kind") != "polygon":
            names = _dimension_names(profile.get("kind"))
            if parts[1] not in names:
                raise ConfigError(f"{where}: column '{key}': unknown dimension '{parts[1]}' "
                                  f"of {profile_path}; allowed: {', '.join(sorted(names))}")
            return (profile.get("dimensions") or {}).get(parts[1])
        try:
            return _lookup(profile, parts)
        except KeyError:
            raise ConfigError(f"{where}: column '{key}': {profile_path} has no key '{rest}'; "
                              f"allowed: dimensions.<name> or a top-level key of the "
                              f"profile ({', '.join(sorted(profile))})") from None
    parts = key.split(".")
    try:
        value = _lookup(config, parts)
    except KeyError as missing:
        parent = _lookup(config, parts[: parts.index(missing.args[0])])
        allowed = ", ".join(sorted(parent)) if isinstance(parent, Mapping) else "none"
        raise ConfigError(f"{where}: column '{key}': unknown config key '{missing.args[0]}'; "
                          f"allowed at {'.'.join(parts[:parts.index(missing.args[0])]) or 'top'}"
                          f" level: {allowed} (or wheel.<wheel>.<profile key>)") from None
    if isinstance(value, Mapping):
        raise ConfigError(f"{where}: column '{key}' names a whole section; allowed: a single "
                          f"value inside it ({', '.join(sorted(value))})")
    return value


def _parse_cell(text: str, base, where: str, key: str):
    """A cell as the type of the value it replaces (numbers stay numbers)."""
    if isinstance(base, bool):
        if text.lower() in ("true", "false"):
            return text.lower() == "true"
        raise ConfigError(f"{where}: column '{key}': '{text}' is not allowed; allowed: true, "
                          "false")
    if base is None or isinstance(base, int | float):
        try:
            value = int(text) if isinstance(base, int) and re.fullmatch(r"-?\d+", text) \
                else float(text)
        except ValueError:
            raise ConfigError(f"{where}: column '{key}': '{text}' is not a number; allowed: "
                              "numbers (e.g. 2.5e+8)") from None
        if not np.isfinite(value):
            raise ConfigError(f"{where}: column '{key}': '{text}' is not allowed; allowed: "
                              "finite numbers")
        return value
    if isinstance(base, list):
        raise ConfigError(f"{where}: column '{key}' names a list; allowed: single values")
    return text


def load_study(path: str | os.PathLike, config: Mapping,
               wheels_dir: str | os.PathLike = "config/wheels") -> Study:
    """Read and check a study table; see the module docstring."""
    path, wheels_dir = Path(path), Path(wheels_dir)
    try:
        with open(path, newline="") as fh:
            reader = csv.reader(fh, delimiter="\t")
            numbered = [(reader.line_num, r) for r in reader
                        if r and not r[0].lstrip().startswith("#")]   # (line in the file, row)
            rows = [r for _, r in numbered]
    except FileNotFoundError:
        raise ConfigError(f"{path}: study file not found") from None
    if not rows or rows[0][0].strip() != "variant":
        raise ConfigError(f"{path}: the first column must be 'variant' (tab-separated; one row "
                          "a variant, the other columns dotted config keys)")
    header = [h.strip() for h in rows[0]]
    if len(header) < 2 or len(rows) < 2:
        raise ConfigError(f"{path}: needs at least one dotted-key column and one variant row")
    if len(set(header)) != len(header):
        dup = sorted({h for h in header if header.count(h) > 1})
        raise ConfigError(f"{path}: column(s) {', '.join(dup)} appear twice; allowed: each "
                          "key once")
    base = {key: _base_value(key, config, wheels_dir, str(path)) for key in header[1:]}
    variants: dict[str, dict] = {}
    lines: dict[str, int] = {}
    for line, row in numbered[1:]:
        where = f"{path}, line {line}"
        cells = [c.strip() for c in row]
        if len(cells) != len(header):
            raise ConfigError(f"{where}: {len(cells)} cells for {len(header)} columns; allowed:"
                              " one cell per column (tab-separated)")
        name = cells[0]
        if not _NAME.match(name):
            raise ConfigError(f"{where}: variant name '{name}' is not allowed; allowed: "
                              "letters, digits and _ . + - (it names a folder)")
        if name in variants:
            raise ConfigError(f"{where}: duplicate variant name '{name}'; allowed: each "
                              "variant name once")
        variants[name] = {key: _parse_cell(cell, base[key], where, key)
                          for key, cell in zip(header[1:], cells[1:], strict=True)}
        lines[name] = line
    changed = {v: _changes(o, base, wheels_dir, f"{path}, variant {v}")
               for v, o in variants.items()}
    return Study(path.stem, str(path), variants, changed, lines)


def _same_profile(a, b) -> bool:
    return (a.name == b.name and a.edge_tags == b.edge_tags
            and a.clamped_edges == b.clamped_edges and np.array_equal(a.vertices, b.vertices)
            and a.contact_point == b.contact_point and a.web_centre_point == b.web_centre_point)


def _changes(overrides: Mapping, base: Mapping, wheels_dir: Path, where: str) -> dict:
    from rollnoise.geometry import profile_from_mapping

    out = {k: v for k, v in overrides.items() if not k.startswith(WHEEL_PREFIX) and v != base[k]}
    wheels = {k[len(WHEEL_PREFIX):].split(".")[0] for k in overrides if k.startswith(WHEEL_PREFIX)}
    for wheel in sorted(wheels):
        path = wheels_dir / f"{wheel}.yaml"
        profile = load_yaml(path)
        new = merge_profile(profile, profile_overrides(overrides, wheel))
        if not _same_profile(profile_from_mapping(profile, str(path), wheel),
                             profile_from_mapping(new, f"{where} ({path})", wheel)):
            out.update({k: v for k, v in overrides.items()
                        if k.startswith(f"{WHEEL_PREFIX}{wheel}.")})
    return out


def _set(data: dict, parts: list[str], value) -> None:
    for p in parts[:-1]:
        data = data.setdefault(p, {})
    data[parts[-1]] = value


def variant_config(config: Mapping, overrides: Mapping) -> dict:
    """The study config with a variant's config-key overrides applied (profile keys ignored)."""
    out = copy.deepcopy(dict(config))
    for key, value in overrides.items():
        if not key.startswith(WHEEL_PREFIX):
            _set(out, key.split("."), value)
    return out


def profile_overrides(overrides: Mapping, wheel: str) -> dict:
    """The nested profile mapping a variant overrides for ``wheel`` (empty: profile as is)."""
    out: dict = {}
    prefix = f"{WHEEL_PREFIX}{wheel}."
    for key, value in overrides.items():
        if key.startswith(prefix):
            _set(out, key[len(prefix):].split("."), value)
    return out


def merge_profile(profile: Mapping, overrides: Mapping) -> dict:
    """``profile`` with the nested ``overrides`` written over it."""
    out = copy.deepcopy(dict(profile))
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = merge_profile(out[key], value)
        else:
            out[key] = value
    return out


def touches(overrides_by_variant: Mapping[str, Mapping], keys: list[str], wheel=None) -> bool:
    """Whether a study changes any config key under one of the dotted prefixes ``keys``
    (``"wheel"``: a profile value of ``wheel``)."""
    for overrides in overrides_by_variant.values():
        for key in overrides:
            for k in keys:
                if k == "wheel":
                    if wheel is not None and key.startswith(f"{WHEEL_PREFIX}{wheel}."):
                        return True
                elif key == k or key.startswith(k + "."):
                    return True
    return False


# --- planning: which stages a variant recomputes, and where each of its files is ---------

#: stage of a study -> the upstream stages whose files it reads ("profile": the wheel profile)
STUDY_STAGES = {
    "profile": (), "mesh": ("profile",), "matrices": ("mesh",), "modes": ("mesh", "matrices"),
    "track": (), "rigid_body": ("mesh",), "radiation": ("mesh", "modes"), "roughness": (),
    "contact_filter": ("roughness",),
    "response": ("modes", "rigid_body", "contact_filter", "roughness"),
    "swl": ("response", "radiation"),
    "rail_radiation": (),
    # one file over the study's wheels: their swl and responses (StudyPlan.total_wheels)
    "total_swl": ("swl", "response", "rail_radiation"),
}
#: stage -> its file, relative to a results folder
STUDY_FILES = {"profile": "wheels/{wheel}.yaml", "mesh": "{wheel}/mesh.nc",
               "matrices": "{wheel}/matrices.nc", "modes": "{wheel}/modes.nc",
               "track": "track.nc", "rigid_body": "{wheel}/rigid_body.nc",
               "radiation": "{wheel}/radiation.nc", "roughness": "roughness.nc",
               "contact_filter": "contact_filter.nc", "response": "{wheel}/response/{speed}.nc",
               "swl": "{wheel}/swl.nc", "rail_radiation": "rail_radiation.nc",
               "total_swl": "total_swl.nc"}


class StudyPlan:
    """The parameter studies of a config: each variant's config, the stages it recomputes and
    the file of every stage a variant job reads.

    A variant recomputes a stage when the stage's config slice (rollnoise.slices, the very
    function its rule passes as params) differs from the main study's, when it changes the
    wheel profile (stage ``profile``), or when it recomputes an upstream stage; every other
    file is the main study's.
    """

    def __init__(self, config: Mapping, studies: Mapping[str, Study], results: str = "results"):
        self.base, self.studies, self.results = config, dict(studies), results
        self.wheels_dir = config.get("wheels_dir", "config/wheels")
        self._configs: dict[tuple[str, str], dict] = {}
        self._touched: dict[tuple, bool] = {}

    def config(self, study: str | None = None, variant: str | None = None) -> Mapping:
        """The config of ``variant`` of ``study`` (the main config for ``None``)."""
        if study is None:
            return self.base
        if (study, variant) not in self._configs:
            self._configs[study, variant] = variant_config(
                self.base, self.studies[study].variants[variant])
        return self._configs[study, variant]

    def _upstream_wheel(self, study, variant, stage, up, wheel):
        """The wheel of upstream stage ``up`` of ``stage`` for ``wheel`` (None: no input)."""
        from rollnoise.config import radiation_wheel, rigid_body_mesh_wheel

        if (stage, up) == ("swl", "radiation"):
            return radiation_wheel(self.config(study, variant), wheel)
        if (stage, up) == ("response", "rigid_body"):
            return rigid_body_mesh_wheel(self.config(study, variant), wheel)
        return wheel

    def touches(self, study: str, variant: str, stage: str, wheel: str | None = None) -> bool:
        """Whether ``variant`` of ``study`` changes anything ``stage`` (for ``wheel``) reads."""
        key = (study, variant, stage, wheel)
        if key not in self._touched:
            self._touched[key] = self._touches(study, variant, stage, wheel)
        return self._touched[key]

    def _touches(self, study, variant, stage, wheel):
        from rollnoise.slices import SLICES

        if stage == "profile":
            return touches({variant: self.studies[study].changes(variant)}, ["wheel"], wheel)
        if SLICES[stage](self.config(study, variant), wheel) != SLICES[stage](self.base, wheel):
            return True
        if stage == "total_swl":      # any wheel of the total counts
            return self.touches(study, variant, "rail_radiation") or any(
                self.touches(study, variant, up, w) for up in ("swl", "response")
                for w in self.total_wheels(study, variant, self.base["study"]["wheels"]))
        for up in STUDY_STAGES[stage]:
            up_wheel = self._upstream_wheel(study, variant, stage, up, wheel)
            if up_wheel is None and wheel is not None:
                continue  # a wheel stage without this input (no rigid-body file)
            if self.touches(study, variant, up, up_wheel):
                return True
        return False

    def path(self, stage: str, study: str | None = None, variant: str | None = None,
             wheel: str | None = None, speed: str | None = None) -> str:
        """The file of ``stage`` a job of ``variant`` reads: the variant's own if the variant
        changes the stage, else the main study's (``study`` None: the main study's)."""
        rel = STUDY_FILES[stage].format(wheel=wheel, speed=speed)
        if study is not None and self.touches(study, variant, stage, wheel):
            return f"{self.results}/studies/{study}/{variant}/{rel}"
        if stage == "profile":
            return os.path.join(self.wheels_dir, f"{wheel}.yaml")
        return f"{self.results}/{rel}"

    def compared(self, study: str, wheel: str) -> list[str]:
        """The variants of ``study`` whose sound power of ``wheel`` is compared: all but a
        modal-radiation variant of a wheel that borrows another wheel's efficiencies (its
        modal radiation resistance would need the wheel's own BEM, the costliest job of a
        study; set radiation.efficiencies_from: {} to compare it too)."""
        from rollnoise.config import borrows_efficiencies

        def modal(conf):
            return conf["radiation"].get("model", "efficiency") == "modal"

        return [v for v in self.studies[study].variants
                if not (modal(self.config(study, v))
                        and borrows_efficiencies(self.config(study, v), wheel))]

    def response_wheels(self, study: str, variant: str, wheels) -> list[str]:
        """The wheels of ``wheels`` whose responses ``variant`` recomputes: those whose
        response it changes and whose sound power the study compares (:meth:`compared`; no
        other stage reads a variant's responses)."""
        return [w for w in wheels if self.touches(study, variant, "response", w)
                and variant in self.compared(study, w)]

    def total_wheels(self, study: str | None, variant: str | None, wheels) -> list[str]:
        """The wheels of ``wheels`` in the total rolling noise of ``variant`` (all of them for
        the main study, ``study`` None): those whose sound power the study compares."""
        if study is None:
            return list(wheels)
        return [w for w in wheels if variant in self.compared(study, w)]

    def totals(self, study: str) -> list[tuple[str, str]]:
        """[(variant, total_swl.nc)] of every variant of ``study``."""
        return [(v, self.path("total_swl", study, v)) for v in self.studies[study].variants]

    def comparison(self, study: str, wheels) -> list[tuple[str, str, str]]:
        """[(variant, wheel, swl.nc)] compared for ``study``, in table order per variant."""
        return [(v, wheel, self.path("swl", study, v, wheel))
                for v in self.studies[study].variants for wheel in wheels
                if v in self.compared(study, wheel)]
