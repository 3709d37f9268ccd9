"""Issue #11, 4: operating-system and file errors end in one line and exit 2 (a closed stdout:
quietly), never in a traceback; ``turn --out`` on a bad path fails before simulating."""

import subprocess

import pytest
from faults.faulthelpers import EXAMPLES, SEED000, SMALL_STUDY, skisim_command, subprocess_env

from skisim import api

SLEDGE = EXAMPLES / "seed001_sledge.toml"


def one_error_line(status, out, err, *words):
    assert status == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


@pytest.fixture
def files(tmp_path):
    binary = tmp_path / "binary.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    plain = tmp_path / "plain.txt"
    plain.write_text("not a folder\n")
    garbage_study = tmp_path / "garbage_study"
    garbage_study.mkdir()
    (garbage_study / "study.nc").write_bytes(b"\x89HDF\r\n\x1a\n" + bytes(500))
    garbage_run = tmp_path / "garbage_run"
    garbage_run.mkdir()
    (garbage_run / "pressure.nc").write_bytes(b"CDF\x01" + bytes(300))
    text_nc = tmp_path / "text_run"
    text_nc.mkdir()
    (text_nc / "turn.nc").write_text("hello")
    return {"binary": binary, "plain": plain, "garbage_study": garbage_study,
            "garbage_run": garbage_run, "text_run": text_nc, "tmp": tmp_path}


@pytest.mark.parametrize("command", ["pressure", "ski", "model", "turn"])
def test_binary_file_as_config(cli, files, command):
    one_error_line(*cli(command, files["binary"]), "config = ", "binary.toml", "not a text")


def test_binary_file_as_study(cli, files):
    one_error_line(*cli("study", files["binary"], "--out", files["tmp"] / "o"), "study = ",
                   "not a text")


@pytest.mark.parametrize("command,config", [("pressure", SEED000), ("ski", SEED000),
                                            ("turn", SLEDGE), ("study", SMALL_STUDY)])
def test_out_is_an_existing_regular_file(cli, files, command, config):
    one_error_line(*cli(command, config, "--out", files["plain"]), "--out = ",
                   "plain.txt", "existing file")
    assert files["plain"].read_text() == "not a folder\n"


@pytest.mark.parametrize("command,config", [("pressure", SEED000), ("ski", SEED000),
                                            ("turn", SLEDGE), ("study", SMALL_STUDY)])
def test_out_below_dev_null(cli, command, config):
    one_error_line(*cli(command, config, "--out", "/dev/null/sub"), "--out = '/dev/null/sub'",
                   "cannot create")


def test_out_below_a_regular_file(cli, files):
    one_error_line(*cli("pressure", SEED000, "--out", files["plain"] / "sub"), "--out = ",
                   "cannot create")


def test_turn_out_on_an_unwritable_path_fails_before_simulating(cli, monkeypatch):
    def must_not_run(*args, **kwargs):
        raise AssertionError("simulated although --out is unusable")

    monkeypatch.setitem(api.COMMANDS, "turn", must_not_run)
    one_error_line(*cli("turn", SLEDGE, "--out", "/dev/null/sub"), "--out")
    one_error_line(*cli("turn", SLEDGE, "--out", "/proc/version/x"), "--out")


def test_report_out_is_a_directory(cli, clean_study, tmp_path):
    one_error_line(*cli("report", clean_study, "--out", tmp_path), "--out = ",
                   "is a directory")
    assert list(tmp_path.iterdir()) == []


def test_report_out_below_a_regular_file(cli, clean_study, files):
    one_error_line(*cli("report", clean_study, "--out", files["plain"] / "r.html"), "--out")


def test_plot_of_a_plain_file(cli, files):
    one_error_line(*cli("plot", files["plain"]), "STUDY_DIR = ", "not a NetCDF file")


def test_plot_of_a_garbage_study_nc(cli, files):
    one_error_line(*cli("plot", files["garbage_study"]), "STUDY_DIR = ", "NetCDF")


def test_plot_of_a_netcdf_file_that_is_not_a_study(cli, clean_study, tmp_path):
    import xarray as xr

    xr.Dataset({"x": ("t", [1.0, 2.0])}).to_netcdf(tmp_path / "study.nc")
    one_error_line(*cli("plot", tmp_path), "STUDY_DIR = ", "not a skisim study")


def test_plot_out_is_a_file(cli, clean_study, files):
    one_error_line(*cli("plot", clean_study, "--out", files["plain"]), "--out = ")


@pytest.mark.parametrize("name", ["garbage_run", "text_run", "garbage_study"])
def test_report_of_a_garbage_result(cli, files, name):
    one_error_line(*cli("report", files[name]), "DIR = ")


def test_report_of_a_garbage_summary_json(cli, tmp_path):
    status, _, err = cli("pressure", SEED000, "--out", tmp_path / "run")
    assert status == 0, err
    (tmp_path / "run" / "summary.json").write_text("{not json")
    one_error_line(*cli("report", tmp_path / "run"), "DIR = ", "cannot be read")


@pytest.mark.parametrize("scheduler", ["bogus://x", "tcp://", "tcp:/x", "localhost:8786",
                                       "http://host:1"])
def test_bad_scheduler_address(cli, tmp_path, scheduler):
    one_error_line(*cli("study", SMALL_STUDY, "--out", tmp_path / "o", "--scheduler",
                        scheduler), "--scheduler = ")


def test_a_directory_as_config_and_as_study(cli, tmp_path):
    one_error_line(*cli("pressure", tmp_path))
    one_error_line(*cli("study", tmp_path, "--out", tmp_path / "o"), "study = ",
                   "is a directory")


def test_an_os_error_anywhere_is_one_line_and_exit_2(cli, monkeypatch):
    import skisim.commands.pressure as pressure

    def disk_full(*args, **kwargs):
        raise OSError(28, "No space left on device", "/data/run/pressure.nc")

    monkeypatch.setattr(pressure, "solve_and_report", disk_full)
    line = one_error_line(*cli("pressure", SEED000))
    assert line == "error: /data/run/pressure.nc: No space left on device"


@pytest.mark.slow
@pytest.mark.parametrize("argv", [("pressure", SEED000),
                                  ("study", SMALL_STUDY, "--workers", "0", "--no-progress")])
def test_closed_stdout_exits_quietly(tmp_path, argv):
    """``skisim ... | head``: the reader goes away; no traceback, status 141 (SIGPIPE)."""
    argv = [*argv, "--out", tmp_path / "o"]
    proc = subprocess.Popen(skisim_command(*argv), env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # like head exiting before skisim prints
    err = proc.stderr.read().decode()
    code = proc.wait(timeout=300)
    assert code == 141, err
    assert "Traceback" not in err and "BrokenPipe" not in err and "Exception ignored" not in err
