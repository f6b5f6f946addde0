"""Parse-time checks of the track-stage config (run by the workflow before any job)."""

from __future__ import annotations

from collections.abc import Mapping

from rollnoise.contact import check_contact
from rollnoise.contact_filter import check_contact_filter, check_dprs_coverage
from rollnoise.roughness import check_wavelength_coverage
from rollnoise.track import check_track


def check_track_stage_config(config: Mapping, source: str = "config") -> None:
    """Track, contact, contact filter (and its table file) and roughness values, wavelength
    coverage of V/f for all speeds, and the DPRS grids' coverage of the roughness bands."""
    check_track(config["track"], source)
    check_contact(config["contact"], source)
    check_contact_filter(config["contact"], source)
    check_dprs_coverage(config["contact"], config["roughness"], source)
    check_wavelength_coverage(config["roughness"], config["frequency"],
                              config["study"]["speeds_kmh"], source)
