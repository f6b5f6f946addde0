"""Reports written by the workflow: :mod:`~rollnoise.reports.results` (results.md, the sound
power against the paper) and :mod:`~rollnoise.reports.rotation` (results_rotation.md, the
measured rotation effects). Nothing is imported here, so that a report rule depends only on
its own module."""
