"""Issue #11, 3: a killed ``skisim study`` takes its workers with it; Ctrl-C exits within 2 s
and keeps every finished case; a re-run resumes from the cache."""

import json
import re
import signal
import time

import pytest
from faults.faulthelpers import (
    alive,
    assert_same_study,
    big_study,
    children,
    records,
    run_skisim,
    start_skisim,
    wait_for,
)

from skisim.studies.cache import check_record


def _start_and_wait_for_cases(study, out, workers=2):
    proc = start_skisim("study", study, "--out", out, "--no-progress", "--workers", workers)
    try:
        wait_for(lambda: len(records(out)) >= 3 or proc.poll() is not None, 240,
                 what="the first finished cases")
    except AssertionError:
        proc.kill()
        raise
    assert proc.poll() is None, "the study finished before the fault: make it larger"
    return proc


def _all_records_intact(out):
    found = records(out)
    for path in found:
        assert check_record(path.parent, path.stem) == (check_record(path.parent,
                                                                     path.stem)[0], None)
        assert check_record(path.parent, path.stem)[0] is not None
    return found


@pytest.mark.slow
def test_workers_exit_by_themselves_when_the_study_is_killed(tmp_path):
    study = big_study(tmp_path / "big.toml", n_forces=40)
    out = tmp_path / "out"
    proc = _start_and_wait_for_cases(study, out)
    workers = children(proc.pid)
    assert len(workers) >= 2
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    proc.communicate()
    killed_at = time.monotonic()
    wait_for(lambda: not any(alive(pid) for pid in workers), 5.0,
             what=f"worker processes {workers} to exit after their parent was killed")
    print(f"workers gone {time.monotonic() - killed_at:.2f} s after SIGKILL")
    _all_records_intact(out)  # nothing half-written
    # the lock died with its owners: the same study resumes
    result = run_skisim("study", study, "--out", out, "--no-progress", "--workers", "2",
                        "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["n_cached"] > 0 and summary["n_failed"] == 0
    assert summary["n_cached"] + summary["n_computed"] == summary["n_cases"]


@pytest.mark.slow
def test_ctrl_c_exits_within_2_s_keeps_finished_cases_and_resumes(tmp_path):
    study = big_study(tmp_path / "big.toml", n_forces=40)
    out = tmp_path / "out"
    proc = _start_and_wait_for_cases(study, out)
    workers = children(proc.pid)
    before = len(records(out))
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    code = proc.wait(timeout=30)
    elapsed = time.monotonic() - sent
    _, err = proc.communicate()
    print(f"exit {elapsed:.2f} s after SIGINT")
    assert code == 130, err
    assert elapsed < 2.0
    assert "Traceback" not in err
    assert "interrupted" in err and "run the same command again to resume" in err
    assert not any(alive(pid) for pid in workers)
    kept = _all_records_intact(out)
    assert len(kept) >= before  # every case finished before the signal is kept
    done = int(re.search(r"(\d+) of \d+ cases done", err).group(1))
    assert done == len(kept)  # what the message says is what is on disk
    result = run_skisim("study", study, "--out", out, "--no-progress", "--workers", "2",
                        "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["n_cached"] == len(kept)
    assert summary["n_computed"] == summary["n_cases"] - len(kept)
    clean = run_skisim("study", study, "--out", tmp_path / "clean", "--no-progress",
                       "--workers", "2")
    assert clean.returncode == 0, clean.stderr
    assert_same_study(out / "study.nc", tmp_path / "clean" / "study.nc")
