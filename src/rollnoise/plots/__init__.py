"""Figures, one module per stage: :mod:`~rollnoise.plots.mesh`, :mod:`~rollnoise.plots.modes`,
:mod:`~rollnoise.plots.campbell`, :mod:`~rollnoise.plots.mobility`,
:mod:`~rollnoise.plots.track`, :mod:`~rollnoise.plots.radiation`, :mod:`~rollnoise.plots.swl`
and :mod:`~rollnoise.plots.studies`. Every public function is ``plot_*``: it takes Datasets
(or tables) and returns a matplotlib Figure. Nothing is imported here, so that a figure rule
depends only on its own stage's module.
"""
