"""Sensitivity bands ([uncertainty.MODEL]) through the Python API: rubfric.run and
rubfric.dask.run give the band columns of `rubfric run`'s results.csv (mu_low, mu_high,
band_status), cell for cell and bit for bit; run(out=) writes the CLI's run directory.

The reference is the `rubfric` binary, as in test_cli_equality.py. The bands' values
against closed forms and the fit's own prediction band are the engine's tests
(scenario/band_tests.rs); here the question is whether they reach Python unchanged.
"""

import numpy as np
import pytest

import rubfric
import rubfric.dask
from conftest import assert_same_table, read_csv

HEAD = """
compound = "builtin:sbr_tread"
surface = "builtin:asphalt_sharp"
[conditions]
velocities = "1e-6 m/s:1 m/s:13"
temperatures = ["0 C", "20 C", "40 C"]
pressures = ["0.1 MPa", "0.3 MPa"]
"""

# a `rubfric fit --out` file for kluppel-heinrich's b: the linearised band with t(10)
FITTED = """[models.kluppel-heinrich]
b = 30.0
[fit]
residuals = "log"
degrees_of_freedom = 10
correlation_order = ["b"]
[fit.standard_errors]
b = 3.0
[fit.correlation]
b = [1.0]
"""

SCENARIOS = {
    # a linearised band from a fitted file beside a model without a band
    "fitted": HEAD + """
[models.kluppel-heinrich]
b = 30.0
[models.persson]
flash = false
[uncertainty.kluppel-heinrich]
from = "fit.toml"
""",
    # an envelope over a range, on a swept model
    "range": HEAD + """
[models.persson]
flash = false
q1 = "2e5 1/m"
[sweep]
gamma = [0.4, 0.6]
[uncertainty.persson]
q1 = ["1.5e5 1/m", "3e5 1/m"]
""",
}


@pytest.fixture(params=sorted(SCENARIOS))
def scenario(request, tmp_path):
    (tmp_path / "fit.toml").write_text(FITTED)
    path = tmp_path / "scenario.toml"
    path.write_text(SCENARIOS[request.param])
    return path


@pytest.fixture
def cli_run(cli, scenario):
    out = scenario.parent / "cli"
    cli("run", str(scenario), "--out", str(out), partial=True)
    header, body = read_csv(out / "results.csv")
    return out, header, body


def _check_bands(header, body):
    """The band columns are there and hold bands: below and above mu where there is one."""
    m = header.index("mu")  # after the model, the conditions and the swept options
    assert header[m:m + 3] == ["mu", "mu_low", "mu_high"] and header[-1] == "band_status"
    banded = [row for row in body if row[m + 1] != ""]
    for row in banded:
        mu, low, high = float(row[m]), float(row[m + 1]), float(row[m + 2])
        assert low <= mu <= high, row
    assert any(float(row[m + 1]) < float(row[m + 2]) for row in banded), "no band of some width"
    # a row without a band (a model without an uncertainty, a point without a result) has
    # neither end
    assert all((row[m + 1] == "") == (row[m + 2] == "") for row in body)
    return banded


def test_run_gives_the_cli_bands(cli_run):
    _out, header, body = cli_run
    banded = _check_bands(header, body)
    table = rubfric.run(cli_run[0].parent / "scenario.toml", as_arrays=True)
    assert_same_table(table, header, body)
    # as a DataFrame too
    assert_same_table(rubfric.run(cli_run[0].parent / "scenario.toml"), header, body)
    assert len(banded) > len(body) // 3


def test_run_out_writes_the_cli_run_directory(cli_run):
    out, header, body = cli_run
    scenario = out.parent / "scenario.toml"
    mine = out.parent / "py"
    table = rubfric.run(scenario, out=mine, as_arrays=True)
    assert_same_table(table, header, body)
    assert (mine / "results.csv").read_text() == (out / "results.csv").read_text()


def test_dask_gives_the_local_bands(client, cli_run):
    out, header, body = cli_run
    scenario = out.parent / "scenario.toml"
    for tasks in (None, 7):
        table = rubfric.dask.run(scenario, client, tasks=tasks, as_arrays=True)
        assert_same_table(table, header, body)


def test_chunks_without_their_bands_are_refused(scenario):
    plan = rubfric.plan(scenario)
    chunks = plan.evaluate(list(range(plan.chunk_count)))
    assert any(band is not None for _values, _status, band in chunks)
    stripped = [(values, status, None) for values, status, _band in chunks]
    with pytest.raises(ValueError, match="do not fit the plan"):
        plan.table(stripped)
    narrow = [(np.ascontiguousarray(values[:, :-2]), status, band) for values, status, band in chunks]
    with pytest.raises(ValueError, match="do not fit the plan"):
        plan.table(narrow)
