"""rubfric.run(scenario, out=...) writes the run directory `rubfric run --out` writes (by
the CLI's own code): the same results.csv byte for byte, the same summary.json but for its
timings, the same plots and report, a manifest, and the CLI's rules for an existing
directory (refused without force; force replaces only what a run wrote; a folder that never
held a run is refused even with force)."""

import json
import os
import subprocess

import pytest

import rubfric

from conftest import assert_same_table, cli_path, read_csv

# The CLI's example with fewer points (two temperatures, 21 velocities), SVG plots and the
# report, so the whole run directory is compared in a few seconds.
SCENARIO = """
title = "run directory test"
compound = "builtin:sbr_tread"

[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
self_affine = { hurst = 0.86, c0 = "6.75e-16 m^4", q0 = "1.62e3 1/m", q1 = "1e6 1/m" }

[conditions]
velocities = "1e-6 m/s:1 m/s:21"
temperatures = ["20 C", "40 C"]
pressures = ["0.3 MPa"]

[models.persson]
[models.kluppel-heinrich]

[output]
formats = ["svg"]
report = true
"""

TIMINGS = ("wall_seconds", "compute_seconds")


def files_under(root):
    found = []
    for folder, _, names in os.walk(root):
        for n in names:
            found.append(os.path.relpath(os.path.join(folder, n), root))
    return sorted(found)


def summary_without_timings(path):
    summary = json.loads(path.read_text())
    for key in TIMINGS:
        assert summary["timing"][key] > 0
        del summary["timing"][key]
    return summary


def cli_fails(*args):
    done = subprocess.run([cli_path(), *args], capture_output=True, text=True)
    assert done.returncode == 1, done.stderr
    prefix = "rubfric: error: "
    assert done.stderr.startswith(prefix), done.stderr
    return done.stderr[len(prefix):].strip()


def test_run_directory_equals_the_clis(cli, tmp_path):
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(SCENARIO)
    cli_dir, py_dir = tmp_path / "cli-run", tmp_path / "py-run"
    cli("run", str(scenario), "--out", str(cli_dir))
    table = rubfric.run(scenario, out=py_dir)

    assert files_under(py_dir) == files_under(cli_dir)
    names = files_under(cli_dir)
    for expected in ("results.csv", "summary.json", "index.html"):
        assert expected in names
    assert any(n.startswith("plots") and n.endswith(".svg") for n in names)
    assert any("manifest" in n for n in names), names
    # results.csv byte for byte, the returned table cell for cell
    assert (py_dir / "results.csv").read_bytes() == (cli_dir / "results.csv").read_bytes()
    header, body = read_csv(cli_dir / "results.csv")
    assert_same_table(table, header, body)
    # summary.json but for its timings
    assert summary_without_timings(py_dir / "summary.json") == summary_without_timings(cli_dir / "summary.json")
    # the plots byte for byte
    for n in names:
        if n.startswith("plots"):
            assert (py_dir / n).read_bytes() == (cli_dir / n).read_bytes(), n


def test_run_directory_rules_are_the_clis(tmp_path):
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(SCENARIO)
    out = tmp_path / "run"
    rubfric.run(scenario, out=out)
    first = (out / "results.csv").read_bytes()
    # a second run into the same directory: refused, with the CLI's message
    expected = cli_fails("run", str(scenario), "--out", str(out))
    with pytest.raises(ValueError) as e:
        rubfric.run(scenario, out=out)
    assert str(e.value) == expected
    # force replaces the run's outputs, and only them
    (out / "notes.txt").write_text("mine")
    rubfric.run(scenario, out=out, force=True)
    assert (out / "results.csv").read_bytes() == first
    assert (out / "notes.txt").read_text() == "mine"
    # a resumed complete run changes nothing and still returns the table
    table = rubfric.run(scenario, out=out, resume=True, as_arrays=True)
    assert len(table["mu"]) == 2 * 2 * 21
    # a folder that never held a run is refused even with force
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "data.csv").write_text("1,2\n")
    expected = cli_fails("run", str(scenario), "--out", str(foreign), "--force")
    with pytest.raises(ValueError) as e:
        rubfric.run(scenario, out=foreign, force=True)
    assert str(e.value) == expected
    assert files_under(foreign) == ["data.csv"]
    with pytest.raises(ValueError, match="one or the other"):
        rubfric.run(scenario, out=out, force=True, resume=True)


def test_a_dict_scenario_writes_the_same_results(tmp_path):
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(SCENARIO)
    as_dict = {
        "compound": "builtin:sbr_tread",
        "surface": {"kluppel": {"fractal_dimension": 2.14, "xi_perp": "0.81 mm", "xi_par": "3.87 mm"}},
        "conditions": {"velocities": "1e-6 m/s:1 m/s:21", "temperatures": ["20 C", "40 C"],
                       "pressures": ["0.3 MPa"]},
        "models": {"kluppel-heinrich": {}},
    }
    rubfric.run(as_dict, out=tmp_path / "dict-run")
    rubfric.run(scenario, out=tmp_path / "file-run")
    header, body = read_csv(tmp_path / "dict-run" / "results.csv")
    full_header, full_body = read_csv(tmp_path / "file-run" / "results.csv")
    model = full_header.index("model")
    kh = [r for r in full_body if r[model] == "kluppel-heinrich"]
    assert len(body) == len(kh) == 2 * 21
    # the same points of the same model: the same numbers
    common = [c for c in header if c in full_header]
    for row, ref in zip(body, kh):
        for c in common:
            assert row[header.index(c)] == ref[full_header.index(c)], c
    summary = json.loads((tmp_path / "dict-run" / "summary.json").read_text())
    assert summary["scenario"]["source"] == "scenario"
