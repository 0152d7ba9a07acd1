"""rubfric.friction and rubfric.run give the CLI's table, every column to the last bit.

The reference is the `rubfric` binary itself (`rubfric friction --out`, `rubfric run`),
an independent path through the CLI's flag parsing, scenario generation and CSV writer.
"""

import numpy as np
import pytest

import rubfric
from conftest import DATA, assert_same_table, read_csv

TEMPERATURES = ["0 C", "20 C", "45 C"]
PRESSURES = ["0.1 MPa", "0.3 MPa"]


@pytest.fixture(scope="module")
def inputs():
    return rubfric.Compound.builtin("sbr_tread"), rubfric.Surface.builtin("asphalt_sharp")


CASES = [
    # (model, CLI flags, Python options)
    ("persson", [], {}),
    ("persson", ["--flash"], {"flash": True}),
    ("persson", ["--flash", "--q1", "3e5 1/m", "--option", "correction=wang-muser"],
     {"flash": True, "q1": "3e5 1/m", "correction": "wang-muser"}),
    ("persson", ["--no-flash", "--gamma", "0.6"], {"flash": False, "gamma": 0.6}),
    ("kluppel-heinrich", [], {}),
    ("kluppel-heinrich", ["--option", "b=1.3", "--option", "adhesion=none"], {"b": 1.3, "adhesion": "none"}),
]


@pytest.mark.parametrize("model,flags,options", CASES, ids=[f"{m} {' '.join(f)}" for m, f, _ in CASES])
def test_friction_equals_cli(cli, tmp_path, inputs, model, flags, options):
    out = tmp_path / "cli.csv"
    # Klüppel-Heinrich gives statuses on this grid (0 C, 0.1 MPa above ~0.1 m/s: mu_H above
    # the profile's slope in contact), and exit status 3 with them
    cli("friction", "--model", model, "--compound", "builtin:sbr_tread", "--surface", "builtin:asphalt_sharp",
        "--temperature", ",".join(TEMPERATURES), "--pressure", ",".join(PRESSURES),
        "--velocities", "1e-6:10:36", *flags, "--out", str(out), partial=model == "kluppel-heinrich")
    header, body = read_csv(out)
    compound, surface = inputs
    # the CLI's grid is temperature, pressure, velocity (fastest): the same order as the
    # C-order broadcast of T[:, None, None], p[None, :, None], v[None, None, :]
    t = np.array([rubfric.quantity(x, "temperature") for x in TEMPERATURES])[:, None, None]
    p = np.array([rubfric.quantity(x, "pressure") for x in PRESSURES])[None, :, None]
    table = rubfric.friction(model, compound, surface, "1e-6:10:36", t, p, **options)
    assert_same_table(table, header, body)
    assert (table["status"] == "").any()
    # the same points given as numbers read from the CLI's file, as dict of arrays
    v = np.array([float(r[0]) for r in body[:36]])
    arrays = rubfric.friction(model, compound, surface, v[None, None, :], t, p, as_arrays=True, **options)
    assert_same_table(arrays, header, body)


def test_points_in_any_order_are_the_same_points(cli, tmp_path, inputs):
    """A point's numbers do not depend on the sweep it is computed in: the CLI's rows,
    shuffled and given as one flat list of points, come back shuffled the same way."""
    out = tmp_path / "cli.csv"
    cli("friction", "--model", "persson", "--compound", "builtin:sbr_tread", "--surface",
        "builtin:asphalt_sharp", "--temperature", "10C,30C", "--pressure", "0.2 MPa",
        "--velocities", "1e-5:3:40", "--flash", "--out", str(out))
    header, body = read_csv(out)
    order = np.random.default_rng(7).permutation(len(body))
    rows = [body[i] for i in order]
    v = np.array([float(r[0]) for r in rows])
    t = np.array([float(r[1]) for r in rows])
    p = np.array([float(r[2]) for r in rows])
    compound, surface = inputs
    table = rubfric.friction("persson", compound, surface, v, t, p, flash=True, as_arrays=True)
    assert_same_table(table, header, rows)


def test_run_of_a_dict_equals_the_file(tmp_path):
    scenario = {
        "compound": "builtin:sbr_tread",
        "surface": {"kluppel": {"fractal_dimension": 2.14, "xi_perp": "0.81 mm", "xi_par": "3.87 mm"}},
        "conditions": {"velocities": "1e-4 m/s:1 m/s:9", "temperatures": ["20 C"], "pressures": ["0.3 MPa"]},
        "models": {"kluppel-heinrich": {}},
        "sweep": {"b": [0.8, 1.2]},
    }
    path = tmp_path / "s.toml"
    path.write_text(rubfric._native.toml_text(scenario))
    a = rubfric.run(scenario, as_arrays=True)
    b = rubfric.run(path, as_arrays=True)
    assert list(a) == list(b) and "b" in a
    for name in a:
        assert np.array_equal(a[name], b[name], equal_nan=a[name].dtype != object), name
    assert len(a["mu"]) == 18
