"""The config slice of each workflow stage, defined once.

A stage rule passes ``params.config_slice = SLICES[stage](config, wheel)`` to its script and
records it in its dataset (rollnoise.datasets provenance): a change of any value in the slice
reruns the stage, and nothing else does. A parameter study calls the same function with a
variant's config, so a variant recomputes a stage exactly when its slice differs from the main
study's (rollnoise.studies.StudyPlan); the two can never disagree.

Every function takes ``(config, wheel)`` (``wheel`` is None for the stages of the whole study)
and returns a new mapping of plain config values.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from rollnoise.config import rigid_body_params


def _pick(config: Mapping, *keys: str) -> dict:
    return {key: config[key] for key in keys}


def mesh(config: Mapping, wheel: str | None = None) -> dict:
    """Mesh density (the profile is the rule's input file)."""
    return _pick(config, "mesh")


def matrices(config: Mapping, wheel: str | None = None) -> dict:
    """Material of the FE matrices."""
    return _pick(config, "material")


def modes(config: Mapping, wheel: str | None = None) -> dict:
    """Harmonics and the upper frequency of the modal basis."""
    return _pick(config, "harmonics", "modes")


def rigid_body(config: Mapping, wheel: str | None = None) -> dict:
    """Density of the rigid-body mass and roll inertia of a mesh."""
    return _pick(config, "material")


def campbell(config: Mapping, wheel: str | None = None) -> dict:
    """Speeds of the Campbell diagram and the critical-speed search."""
    return {"study": {"campbell_speeds_kmh": config["study"]["campbell_speeds_kmh"]},
            "campbell": config.get("campbell", {})}


def mobility(config: Mapping, wheel: str | None = None) -> dict:
    """The wheel models of ``wheel``: models, damping and its wheelset rigid-body terms (the
    mobility and response rules alike)."""
    return {"study": {"models": config["study"]["models"]}, "damping": config["damping"],
            "wheelset_rigid_body": rigid_body_params(config, wheel)}


#: the config values the BEM reads: air, mesh density, the harmonics and the analysis range.
#: Not radiation.model: the efficiencies (eq. 36) and the modal radiation resistance come from
#: the same solve, so choosing between them reruns only the responses and the sound power.
RADIATION_KEYS = {"radiation": ("air_density", "sound_speed", "elements_per_wavelength"),
                  "harmonics": ("max",), "frequency": ("min_hz", "max_hz")}


def radiation(config: Mapping, wheel: str | None = None) -> dict:
    """The BEM's values (:data:`RADIATION_KEYS` that the config gives)."""
    return {section: {key: config[section][key] for key in keys if key in config[section]}
            for section, keys in RADIATION_KEYS.items()}


#: track keys only the total-noise stage reads (the sleepers' radiating face): left out of the
#: track, table and response slices, so that changing them reruns the totals only
TOTAL_ONLY_TRACK_KEYS = ("sleeper_radiation",)


def _track_section(config: Mapping) -> dict:
    """The ``track`` section without :data:`TOTAL_ONLY_TRACK_KEYS`."""
    return {key: value for key, value in config["track"].items()
            if key not in TOTAL_ONLY_TRACK_KEYS}


def track(config: Mapping, wheel: str | None = None) -> dict:
    """Rail, pads, sleepers and contact (track.nc)."""
    return {"track": _track_section(config), **_pick(config, "contact", "material", "frequency")}


def table_track(config: Mapping, wheel: str | None = None) -> dict:
    """The track parameters of Table 1."""
    return {"track": _track_section(config)}


def rail_radiation(config: Mapping, wheel: str | None = None) -> dict:
    """The rail BEM's values: its section, the air and the analysis range (the band centres).
    Not the track: the efficiencies are tabulated over k_x/k, so a track change never reruns
    the BEM."""
    rad = config.get("radiation", {})
    return {"rail_radiation": config.get("rail_radiation", {}),
            "radiation": {k: rad[k] for k in ("air_density", "sound_speed") if k in rad},
            "frequency": {k: config["frequency"][k] for k in ("min_hz", "max_hz")}}


def roughness(config: Mapping, wheel: str | None = None) -> dict:
    """The roughness spectra."""
    return _pick(config, "roughness")


def contact_filter(config: Mapping, wheel: str | None = None) -> dict:
    """Contact patch and filter method (the roughness is the rule's input file)."""
    return _pick(config, "contact", "material")


def response(config: Mapping, wheel: str | None = None) -> dict:
    """Frequencies, track, contact and the radiation model of the coupled response, with the
    wheel models of ``wheel`` (:func:`mobility`)."""
    return {"frequency": config["frequency"], "track": _track_section(config),
            **_pick(config, "contact", "material"),
            "radiation": {"model": config["radiation"].get("model", "efficiency")},
            **mobility(config, wheel)}


def swl(config: Mapping, wheel: str | None = None) -> dict:
    """Radiation, frequencies and the speeds whose responses the sound power sums."""
    return {"radiation": config["radiation"], "frequency": config["frequency"],
            "study": {"speeds_kmh": config["study"]["speeds_kmh"]}}


def total_swl(config: Mapping, wheel: str | None = None) -> dict:
    """The whole track (the sleepers' face; the rail waves that pick the rail efficiency's
    wavenumber ratio) and the air of the total rolling noise."""
    rad = config["radiation"]
    return {"track": config["track"],
            "radiation": {k: rad[k] for k in ("air_density", "sound_speed") if k in rad}}


#: stage -> its slice function
SLICES: dict[str, Callable[[Mapping, str | None], dict]] = {
    f.__name__: f for f in (mesh, matrices, modes, rigid_body, campbell, mobility, radiation,
                            rail_radiation, track, table_track, roughness, contact_filter,
                            response, swl, total_swl)}


def config_slice(stage: str, config: Mapping, wheel: str | None = None) -> dict:
    """``SLICES[stage](config, wheel)``."""
    return SLICES[stage](config, wheel)
