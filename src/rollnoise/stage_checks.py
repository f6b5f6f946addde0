"""Parse-time checks of the track-stage config (run by the workflow before any job)."""

from __future__ import annotations

from collections.abc import Mapping

from rollnoise.contact import check_contact
from rollnoise.roughness import check_wavelength_coverage
from rollnoise.track import check_track


def check_track_stage_config(config: Mapping, source: str = "config") -> None:
    """Track, contact and roughness values, and wavelength coverage of V/f for all speeds."""
    check_track(config["track"], source)
    check_contact(config["contact"], source)
    check_wavelength_coverage(config["roughness"], config["frequency"],
                              config["study"]["speeds_kmh"], source)
