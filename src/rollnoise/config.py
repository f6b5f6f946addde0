"""Study configuration: loading, and the checks a JSON schema cannot express.

The schema (``workflow/schemas/config.schema.yaml``) fixes keys, types and ranges; this module
adds cross-key rules (fmin < fmax, wheel files exist) so that a bad config stops with one
sentence naming the file, the key and the fix, before any job starts.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import yaml

MODELS = (
    "nonrotating",
    "moving_load",
    "eulerian",
    "eulerian_stress_stiffening",
    "moving_load_rotating_frame",
)


class ConfigError(ValueError):
    """A configuration value is invalid; the message names file, key and fix."""


def load_yaml(path: str | os.PathLike) -> dict:
    """Read a YAML mapping, with an error naming the file if it is not one."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys at the top level")
    return data


def check_config(config: Mapping, source: str = "config") -> None:
    """Cross-key checks of a schema-valid config; raise :class:`ConfigError` on the first."""
    study = config["study"]
    for model in study.get("models", ()):
        if model not in MODELS:
            raise ConfigError(
                f"{source}: study.models: unknown model '{model}'; allowed: {', '.join(MODELS)}")
    freq = config.get("frequency", {})
    if freq and not freq["min_hz"] < freq["max_hz"]:
        raise ConfigError(
            f"{source}: frequency.min_hz ({freq['min_hz']}) must be below frequency.max_hz "
            f"({freq['max_hz']})")
    wheels_dir = Path(config.get("wheels_dir", "config/wheels"))
    for wheel in study["wheels"]:
        if not (wheels_dir / f"{wheel}.yaml").is_file():
            have = sorted(p.stem for p in wheels_dir.glob("*.yaml"))
            raise ConfigError(
                f"{source}: study.wheels: no profile '{wheels_dir / (wheel + '.yaml')}'; "
                f"available: {', '.join(have) or 'none'} (add the file or fix the name)")
