"""Independent tasks in forked worker processes, one BLAS thread per worker.

A job given ``threads: N`` by Snakemake runs N workers; each limits OpenBLAS to one thread,
because with one process per core further BLAS threads only oversubscribe the cores.
Results come back in the order of the tasks, so what the caller accumulates from them does not
depend on the number of workers.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor


def single_blas_thread() -> None:
    """Limit every loaded OpenBLAS (numpy's and scipy's copies) to one thread (worker
    initialiser). Best effort: libraries without the symbol are left alone."""
    import ctypes

    try:
        with open("/proc/self/maps") as maps:
            paths = {line.split()[-1] for line in maps if "openblas" in line.lower()}
    except OSError:
        return
    names = ("scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
             "openblas_set_num_threads64_", "openblas_set_num_threads")
    for path in paths:
        try:
            library = ctypes.CDLL(path)
        except OSError:
            continue
        for name in names:
            function = getattr(library, name, None)
            if function is not None:
                function(1)
                break


def fork_map(function: Callable, tasks: Sequence, workers: int) -> Iterator:
    """``function(*task)`` for every task, in task order, in ``workers`` forked processes
    (serially in this process for one worker, one task or no ``fork`` start method).

    Yields each result as soon as it and every earlier one are done (for progress messages);
    the arguments and results are pickled, so tasks should be small to send and return.
    """
    if workers <= 1 or len(tasks) <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        for task in tasks:
            yield function(*task)
        return
    with ProcessPoolExecutor(min(workers, len(tasks)),
                             mp_context=multiprocessing.get_context("fork"),
                             initializer=single_blas_thread) as pool:
        futures = [pool.submit(function, *task) for task in tasks]
        for future in futures:
            yield future.result()
