"""Progress and timing lines for a workflow job's log file (``logs/...``).

Every workflow script logs through :func:`script_logger`. Rules with ``cache: True`` cannot
have a ``benchmark:`` file (Snakemake forbids it), so their scripts record wall time and peak
memory here instead; long loops (speeds, harmonics, frequency chunks) report how far they
are::

    log = script_logger(snakemake)        # the rule's log file, named by rule and wildcards
    with timed(log, "pole-residue models"):
        for n in each(log, harmonics, "harmonic"):
            ...
"""

from __future__ import annotations

import contextlib
import logging
import resource
import sys
import time
from collections.abc import Iterable, Iterator


def job_logger(path: str, name: str, capture_warnings: bool = False,
               mode: str = "a") -> logging.Logger:
    """A logger writing timestamped lines to ``path`` (the rule's log file, opened with
    ``mode``); with ``capture_warnings``, Python warnings are written there too."""
    log = logging.getLogger(f"rollnoise.job.{name}")
    log.setLevel(logging.INFO)
    log.propagate = False
    loggers = [log]
    if capture_warnings:
        logging.captureWarnings(True)
        loggers.append(logging.getLogger("py.warnings"))
    handler = logging.FileHandler(path, mode=mode)
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s: %(message)s",
                                           "%Y-%m-%dT%H:%M:%S"))
    for logger in loggers:
        for h in list(logger.handlers):
            logger.removeHandler(h)
            h.close()
        logger.addHandler(handler)
    return log


def script_logger(snakemake) -> logging.Logger:
    """The logger of a workflow script: its rule's log file (``log:``, first entry), named by
    the rule and its wildcards, with Python warnings; a rerun starts the file afresh."""
    name = " ".join([snakemake.rule, *map(str, snakemake.wildcards)])
    return job_logger(snakemake.log[0], name, capture_warnings=True, mode="w")


def cpu_seconds() -> float:
    """CPU time (user + system) this process has used so far, s. Read first thing in a script,
    it is the job's start-up: the interpreter, Snakemake's script preamble and the imports."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def peak_memory_mb() -> float:
    """Peak resident memory of this process, MB (ru_maxrss: kB on Linux, bytes on macOS)."""
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return rss / (1024 * 1024) if sys.platform == "darwin" else rss / 1024


@contextlib.contextmanager
def timed(log: logging.Logger, what: str) -> Iterator[None]:
    """Log ``what`` with its wall time and the peak memory when the block ends."""
    start = time.perf_counter()
    log.info("%s: started", what)
    yield
    log.info("%s: done in %.2f s, peak memory %.0f MB", what, time.perf_counter() - start,
             peak_memory_mb())


def each(log: logging.Logger, items: Iterable, what: str, every: int = 1) -> Iterator:
    """Yield from ``items``, logging ``what i/N (value)`` every ``every`` items."""
    items = list(items)
    start = time.perf_counter()
    for i, item in enumerate(items, start=1):
        if i == 1 or i % every == 0 or i == len(items):
            log.info("%s %d/%d (%s), %.1f s", what, i, len(items), item,
                     time.perf_counter() - start)
        yield item
