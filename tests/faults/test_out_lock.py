"""A single run's --out folder is locked while the command runs (issue 11: "an output folder in
use is locked"): a second run refuses at once with one exit-2 line; bad input leaves no folder."""

import json

from faults.faulthelpers import SEED000

from skisim.io.atomic import LOCK_NAME, lock_folder


def test_a_pressure_run_into_a_folder_in_use_refuses_and_writes_nothing(cli, tmp_path):
    out = tmp_path / "run"
    with lock_folder(out, option="--out", command="skisim turn (the test)"):
        status, stdout, err = cli("pressure", SEED000, "--json", "--out", out)
        assert status == 2 and stdout == ""
        (line,) = err.strip().splitlines()
        assert line.startswith("error: --out = ") and "in use by skisim pid" in line
        assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME]   # nothing of ours written
    status, stdout, err = cli("pressure", SEED000, "--json", "--out", out)
    assert status == 0, err
    assert json.loads(stdout)["certified"] is True
    names = {p.name for p in out.iterdir()}
    assert {"pressure.nc", "summary.json"} <= names and LOCK_NAME not in names   # released


def test_bad_input_leaves_no_output_folder_behind(cli, tmp_path):
    out = tmp_path / "never"
    status, _, err = cli("pressure", SEED000, "--set", "load.Fz=abc", "--out", out)
    assert status == 2 and "load.Fz" in err
    assert not out.exists()


def test_an_existing_folder_is_kept_when_the_run_fails(cli, tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    status, _, _ = cli("pressure", SEED000, "--set", "load.Fz=abc", "--out", out)
    assert status == 2 and out.is_dir() and not any(out.iterdir())
