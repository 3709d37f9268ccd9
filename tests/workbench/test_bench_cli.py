"""``skisim bench``: pinned JSON keys, --test, --out files, bad [bench] input."""

import json

import xarray as xr
from cli.clihelpers import EXAMPLES, table_ski_config

PINNED = {"center_stiffness_N_per_m", "forebody_stiffness_N_per_m",
          "afterbody_stiffness_N_per_m", "balance", "forebody_torsion_N_m_per_rad",
          "afterbody_torsion_N_m_per_rad", "supports_xi_m", "center_load_xi_m", "clamp_xi_m",
          "forebody_load_xi_m", "afterbody_load_xi_m"}


def test_bench_json_keys(cli):
    status, out, _ = cli("bench", EXAMPLES / "bench_xt165.toml", "--json")
    assert status == 0
    result = json.loads(out)
    assert PINNED <= set(result)
    assert result["balance"] == result["afterbody_stiffness_N_per_m"] / result[
        "forebody_stiffness_N_per_m"]
    assert len(result["supports_xi_m"]) == 2 and len(result["clamp_xi_m"]) == 2


def test_bench_uniform_table_ski(cli, write_config):
    """A uniform table ski (EI = 300 N m^2, 1.6 m) on 0.2/1.4 supports: 48 EI / L^3."""
    cfg = table_ski_config()
    cfg["bench"] = {"supports_xi": [0.2, 1.4], "center_load_xi": 0.8}
    status, out, _ = cli("bench", write_config(cfg), "--json", "--test", "flex")
    assert status == 0
    result = json.loads(out)
    assert abs(result["center_stiffness_N_per_m"] / (48 * 300 / 1.2**3) - 1) < 1e-12
    assert "forebody_torsion_N_m_per_rad" not in result


def test_bench_out_files(cli, tmp_path):
    status, out, _ = cli("bench", EXAMPLES / "bench_xt165.toml", "--out", tmp_path)
    assert status == 0 and "centre spring constant" in out
    ds = xr.load_dataset(tmp_path / "bench.nc")
    assert {"three_point", "cantilever_fore", "cantilever_aft", "torsion_fore",
            "torsion_aft"} <= set(ds.data_vars)
    assert ds["three_point"].attrs["units"] == "m"
    assert (tmp_path / "bench.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "bench.json").read_text())["balance"] > 0


def test_bench_bad_input_exit_2(cli):
    status, _, err = cli("bench", EXAMPLES / "bench_xt165.toml", "--set",
                         "bench.center_load_xi=1.6")
    assert status == 2
    assert err.startswith("error: bench.center_load_xi = 1.6") and err.count("\n") == 1
    status, _, err = cli("bench", EXAMPLES / "bench_xt165.toml", "--set",
                         "bench.supports_xi=[0.5]")
    assert status == 2 and "bench.supports_xi" in err
