"""Between-workflow cache: a second checkout takes the expensive results of
the first from Snakemake's output cache instead of recomputing them."""

from __future__ import annotations

import re

import pytest

from workflow_helpers import TINY, copy_repo, snakemake

pytestmark = [pytest.mark.workflow, pytest.mark.slow]


def _cached_rules(repo):
    text = "\n".join(p.read_text() for p in (repo / "workflow/rules").glob("*.smk"))
    return set(re.findall(r"^rule (\w+):(?:\n(?!rule ).*)*?\n\s+cache: True", text, re.M))


def test_second_checkout_reuses_cached_results(tmp_path):
    first = copy_repo(tmp_path / "first")
    # the expensive wheel stages must be cached between workflows: removing `cache: True`
    # from either is the regression this test exists for
    assert {"matrices", "modes"} <= _cached_rules(first), _cached_rules(first)
    cache = tmp_path / "cache"
    cache.mkdir()
    checked = [("matrices", "results/straight_web/matrices.nc", "straight_web"),
               ("modes", "results/straight_web/modes.nc", "straight_web")]
    assert "response" in _cached_rules(first)
    checked.append(("response", "results/straight_web/response/100.nc", "100"))
    # (--cache takes optional rule names: targets go first)
    args = (*(path for _, path, _ in checked), "-c2", "--cache", "--configfile", TINY)
    snakemake(first, *args, SNAKEMAKE_OUTPUT_CACHE=str(cache))
    assert any(cache.iterdir()), "the first run must store its cached outputs"

    second = copy_repo(tmp_path / "second")
    proc = snakemake(second, *args, SNAKEMAKE_OUTPUT_CACHE=str(cache))
    for rule, path, log_name in checked:
        # the provenance attribute `created` makes a recomputed file differ: same bytes means
        # the file was copied from the cache, and the rule's script (which writes the log) did
        # not run
        assert (second / path).read_bytes() == (first / path).read_bytes(), rule
        assert (first / f"logs/{rule}/{log_name}.log").read_text()
        log = second / f"logs/{rule}/{log_name}.log"
        assert not log.exists() or not log.read_text(), rule   # snakemake may touch it
    assert "cache" in (proc.stdout + proc.stderr).lower()
