"""Shared fixtures: the tiny study built once per test session in a temporary copy of the
repository (tests that only read its results, or dry-run against it, share it); every test's
matplotlib figures closed after it."""

import sys

import pytest

from workflow_helpers import TINY, copy_repo, snakemake


@pytest.fixture(scope="session")
def tiny_study(tmp_path_factory):
    """A repository copy with the tiny study built (``snakemake -c2 --configfile TINY``);
    returns (repo, seconds the build took)."""
    import time

    repo = copy_repo(tmp_path_factory.mktemp("tiny_study"))
    start = time.perf_counter()
    snakemake(repo, "-c2", "--configfile", TINY)
    return repo, time.perf_counter() - start


@pytest.fixture(autouse=True)
def _close_figures():
    """Close the figures a test left open: pyplot keeps them, and its warning at the 21st open
    figure is raised from the plotting module that opens it (an error for rollnoise's)."""
    yield
    pyplot = sys.modules.get("matplotlib.pyplot")
    if pyplot is not None:
        pyplot.close("all")
