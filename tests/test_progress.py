import logging

from rollnoise.progress import each, job_logger, peak_memory_mb, timed


def test_progress_lines_and_timing(tmp_path):
    path = tmp_path / "job.log"
    log = job_logger(str(path), "test")
    with timed(log, "work"):
        assert list(each(log, [10, 20, 30, 40], "chunk", every=2)) == [10, 20, 30, 40]
    logging.shutdown()
    lines = path.read_text().splitlines()
    chunks = [line for line in lines if " chunk " in line]
    assert [c.split(" chunk ")[1].split(",")[0] for c in chunks] == ["1/4 (10)", "2/4 (20)",
                                                                       "4/4 (40)"]
    assert "work: started" in lines[0] and "work: done in" in lines[-1]
    assert "peak memory" in lines[-1] and peak_memory_mb() > 1


def test_every_workflow_script_logs_through_script_logger():
    """One log helper: every script of the workflow opens its rule's log with script_logger."""
    from pathlib import Path

    scripts = sorted((Path(__file__).parents[1] / "workflow/scripts").glob("*.py"))
    assert scripts
    missing = [p.name for p in scripts if "script_logger(" not in p.read_text()]
    assert not missing, missing
    assert not [p.name for p in scripts if "open(sm.log" in p.read_text()
                or "logging.basicConfig" in p.read_text()]
