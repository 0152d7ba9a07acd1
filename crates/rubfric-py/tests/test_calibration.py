"""rubfric.build_master_curve and rubfric.fit against `rubfric material build` and
`rubfric fit`: the same inputs give the same files (byte for byte) and the same numbers
(to the last bit, through the CLI's --json), and the results are right on their own terms
(the master curve of sweeps generated from a known compound gives that compound back; a
fit of noisy data generated with known parameters gives them back within 2 sigma)."""

import json
import os
import pickle

import numpy as np
import pandas as pd
import pytest

import rubfric

from conftest import assert_same_table, read_csv

TAU = 2.0 * np.pi
COMPOUND = rubfric.Compound.builtin("sbr_tread")
ROAD = rubfric.Surface.builtin("asphalt_sharp")


def sweeps_frame():
    """Sweeps of the built-in sbr_tread at 15 temperatures (-20 C to 50 C) x 5 frequencies
    (0.1 to 100 Hz), computed by the engine through Compound.modulus."""
    rows = []
    for i in range(15):
        t = 253.15 + 5.0 * i
        f = np.logspace(-1, 2, 5)
        m = COMPOUND.modulus(f, np.full(5, t))
        for fk, mk in zip(f, m):
            rows.append((t, float(fk), float(mk.real), float(mk.imag)))
    return pd.DataFrame(rows, columns=["temperature_k", "frequency_hz", "storage_modulus_pa", "loss_modulus_pa"])


@pytest.fixture(scope="module")
def sweeps_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweeps") / "sweeps.csv"
    sweeps_frame().to_csv(path, index=False, float_format=lambda x: repr(float(x)))
    return path


def same_bits(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and bool((a.view(np.uint64) == b.view(np.uint64)).all())


@pytest.mark.parametrize("law", ["wlf", "arrhenius", "free"])
def test_master_curve_equals_the_cli(cli, tmp_path, sweeps_file, law):
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli_toml = tmp_path / "cli" / "sbr.toml"
    done = cli("material", "build", str(sweeps_file), "--reference-temperature", "20C", "--shift", law,
               "--out", str(cli_toml), "--json")
    report = json.loads(done.stdout)
    py_toml = tmp_path / "py" / "sbr.toml"
    mc = rubfric.build_master_curve(sweeps_file, "20 C", shift=law, out=py_toml)

    # the files, byte for byte
    written = sorted(os.listdir(tmp_path / "cli"))
    assert written == sorted(os.listdir(tmp_path / "py"))
    assert ("sbr.shift.csv" in written) == (law == "free")
    for name in written:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert mc.compound_toml == cli_toml.read_text()
    # the numbers, to the last bit
    assert same_bits(mc.temperatures, report["temperatures_k"])
    assert same_bits(mc.log10_shift_factor, report["log10_shift_factor"])
    assert mc.reference_temperature == report["reference_temperature_k"]
    assert len(mc.pairs) == len(report["pairs"])
    for p, q in zip(mc.pairs, report["pairs"]):
        assert p == q
    expected = dict(report["shift"])
    if law == "free":
        expected.pop("table")
    assert mc.shift == expected
    assert mc.warnings == report["warnings"]

    # the compound in memory is the compound the CLI wrote: the same friction, bit for bit
    from_file = rubfric.Compound.from_toml(cli_toml)
    kwargs = dict(velocity=np.logspace(-6, 1, 12)[None, :], temperature=np.array([[283.15], [303.15]]),
                  pressure="0.3 MPa", as_arrays=True)
    a = rubfric.friction("persson", mc.compound, ROAD, **kwargs)
    b = rubfric.friction("persson", from_file, ROAD, **kwargs)
    assert list(a) == list(b)
    for k in a:
        if a[k].dtype == object:
            assert list(a[k]) == list(b[k]), k
        else:
            assert same_bits(a[k], b[k]), k


def test_master_curve_gives_the_generating_compound_back(sweeps_file):
    mc = rubfric.build_master_curve(sweeps_file, "20 C")
    # over the measured span (-20 C at 0.1 Hz to 50 C at 100 Hz, reduced to 20 C)
    f = np.logspace(-2, 5, 71)
    built = mc.compound.modulus(f, np.full(f.size, 293.15))
    truth = COMPOUND.modulus(f, np.full(f.size, 293.15))
    assert np.max(np.abs(built.real / truth.real - 1)) < 0.02
    assert np.max(np.abs(built.imag / truth.imag - 1)) < 0.02
    t = np.array([273.15, 313.15])
    assert np.all(np.abs(mc.compound.shift(t) - COMPOUND.shift(t)) < 0.02 * np.abs(COMPOUND.shift(t)))
    assert mc.shift["c1_standard_error"] > 0 and mc.shift["c2_standard_error_k"] > 0
    assert mc.warnings == []


def test_a_dataframe_and_a_dict_are_read_as_the_file(sweeps_file):
    from_file = rubfric.build_master_curve(sweeps_file, 293.15)
    frame = sweeps_frame()
    for table in (frame, {k: frame[k].to_numpy() for k in frame.columns}):
        mc = rubfric.build_master_curve(table, "20 C")
        assert mc.master_csv == from_file.master_csv
        # the built compound travels (Dask workers): its tables go with it, as bytes
        again = pickle.loads(pickle.dumps(mc.compound))
        assert same_bits(again.modulus([1.0, 1e3], [280.0, 300.0]).view(np.float64),
                         mc.compound.modulus([1.0, 1e3], [280.0, 300.0]).view(np.float64))
        assert mc.shift == from_file.shift
        assert same_bits(mc.log10_shift_factor, from_file.log10_shift_factor)
    # other unit headers: T in C, moduli in MPa
    other = pd.DataFrame({
        "T [C]": frame["temperature_k"] - 273.15,
        "f [Hz]": frame["frequency_hz"],
        "E' [MPa]": frame["storage_modulus_pa"] / 1e6,
        "E'' [MPa]": frame["loss_modulus_pa"] / 1e6,
    })
    mc = rubfric.build_master_curve(other, "20 C")
    assert abs(mc.shift["c1"] / from_file.shift["c1"] - 1) < 1e-6


def test_build_refuses_to_replace_files_without_force(tmp_path, sweeps_file):
    out = tmp_path / "c.toml"
    rubfric.build_master_curve(sweeps_file, "20 C", out=out)
    before = out.read_text()
    with pytest.raises(ValueError, match="exists; use force=True"):
        rubfric.build_master_curve(sweeps_file, "30 C", out=out)
    assert out.read_text() == before
    rubfric.build_master_curve(sweeps_file, "30 C", out=out, force=True)
    assert out.read_text() != before


def cli_error(cli_path, *args):
    import subprocess

    done = subprocess.run([cli_path, *args], capture_output=True, text=True)
    assert done.returncode == 1, done.stderr
    prefix = "rubfric: error: "
    assert done.stderr.startswith(prefix), done.stderr
    return done.stderr[len(prefix):].strip()


def test_bad_sweeps_raise_the_engines_message(tmp_path):
    from conftest import cli_path

    bad = tmp_path / "no_loss.csv"
    bad.write_text("temperature_k,frequency_hz,storage_modulus_pa\n253.15,1,1e6\n")
    expected = cli_error(cli_path(), "material", "build", str(bad), "--reference-temperature", "20C",
                         "--out", str(tmp_path / "x.toml"))
    with pytest.raises(ValueError) as e:
        rubfric.build_master_curve(bad, "20 C")
    assert str(e.value) == expected
    assert "no_loss.csv" in str(e.value)
    with pytest.raises(ValueError, match="not one of wlf, arrhenius, free"):
        rubfric.build_master_curve(bad, "20 C", shift="williams")
    with pytest.raises(ValueError, match="phase tolerance"):
        rubfric.build_master_curve(sweeps_frame(), "20 C", phase_tolerance=-1.0)
    with pytest.raises(ValueError, match="reference_temperature"):
        rubfric.build_master_curve(sweeps_frame(), "20 parsecs")
    with pytest.raises(ValueError, match="a free \\(tabulated\\) shift needs the reference inside"):
        rubfric.build_master_curve(sweeps_frame(), "90 C", shift="free")
    with pytest.raises(ValueError, match="differ in length"):
        rubfric.build_master_curve({"temperature_k": [1.0, 2.0], "frequency_hz": [1.0]}, "20 C")


# ---------------------------------------------------------------- fit

TRUTH = {"b": 30.0, "affine_factor": 1.3}


@pytest.fixture(scope="module")
def mu_file(tmp_path_factory):
    """Klüppel-Heinrich mu at 20 and 40 C from 1e-3 to 0.1 m/s with b = 30, s = 1.3 (the
    engine test's truth), noise-free, as a results-like CSV. (The engine's tests fit noisy
    data and check the 2 sigma coverage; here the fit must give the truth back to the
    optimiser's tolerance.)"""
    v = np.logspace(-3, -1, 8)
    table = rubfric.friction("kluppel-heinrich", COMPOUND, ROAD, velocity=v[None, :],
                             temperature=np.array([293.15, 313.15])[:, None], pressure=3e5,
                             as_arrays=True, strict=True, **TRUTH)
    mu = table["mu"]
    frame = pd.DataFrame({
        "velocity_m_per_s": table["velocity_m_per_s"],
        "temperature_k": table["temperature_k"],
        "pressure_pa": table["pressure_pa"],
        "mu": mu,
    })
    path = tmp_path_factory.mktemp("mu") / "mu.csv"
    frame.to_csv(path, index=False, float_format=lambda x: repr(float(x)))
    return path, frame


def test_fit_equals_the_cli_and_gives_the_truth_back(cli, tmp_path, mu_file):
    path, frame = mu_file
    cli_out = tmp_path / "cli.toml"
    done = cli("fit", "--model", "kluppel-heinrich", "--compound", "builtin:sbr_tread", "--surface",
               "builtin:asphalt_sharp", "--data", str(path), "--parameters", "b,affine_factor",
               "--option", "b=60", "--option", "affine_factor=1.05", "--option", "max_height=3",
               "--bounds", "b=1:500", "--bounds", "affine_factor=1:3",
               "--out", str(cli_out), "--json")
    report = json.loads(done.stdout)
    py_out = tmp_path / "py.toml"
    f = rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, str(path), ["b", "affine_factor"],
                    bounds={"b": (1, 500), "affine_factor": ("1", "3")}, out=py_out,
                    b=60, affine_factor=1.05, max_height=3)
    assert py_out.read_text() == cli_out.read_text()
    assert f.fitted_toml == cli_out.read_text()
    for p, q in zip(f.parameters, report["parameters"]):
        assert p == q
    assert f.correlation == report["correlation"]
    for key in ("chi_square", "degrees_of_freedom", "reduced_chi_square", "rms_residual", "evaluations"):
        assert getattr(f, key) == report[key], key
    assert same_bits(f.residuals, report["residuals"])
    assert same_bits(f.fitted_mu, report["fitted_mu"])
    assert f.not_identifiable == {}
    # an independent fact: the parameters that made the (noise-free) data come back
    for name, truth in TRUTH.items():
        assert abs(f.values[name] / truth - 1) < 1e-4, (name, f.values[name])
    # [models.kluppel-heinrich] of the fitted TOML is a scenario's model table
    table = f.fitted_toml.split("\n[fit]")[0]
    assert "[models.kluppel-heinrich]" in table

    # the same data as a DataFrame: the same fit (only the data's name differs)
    g = rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, frame, "b,affine_factor",
                    bounds={"b": (1, 500), "affine_factor": (1, 3)}, b=60, affine_factor=1.05, max_height=3)
    assert g.values == f.values and g.standard_errors == f.standard_errors
    assert g.fitted_toml == f.fitted_toml.replace(f'data = "{path}"', 'data = "data table"')


def test_fit_bad_input_raises_the_engines_message(tmp_path, mu_file):
    from conftest import cli_path

    path, frame = mu_file
    bad = tmp_path / "bad.csv"
    bad.write_text("velocity_m_per_s,mu\n1e-3,0.5\n1e-2,-0.5\n")
    base = ["fit", "--model", "kluppel-heinrich", "--compound", "builtin:sbr_tread", "--surface",
            "builtin:asphalt_sharp", "--temperature", "20C", "--pressure", "0.3MPa"]
    expected = cli_error(cli_path(), *base, "--data", str(bad), "--parameters", "b", "--option", "b=40")
    with pytest.raises(ValueError) as e:
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, bad, ["b"], temperature="20 C", pressure="0.3 MPa", b=40)
    assert str(e.value) == expected
    with pytest.raises(ValueError, match="give the start value of b"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"])
    with pytest.raises(ValueError, match="has no option 'q2'"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"], b=40, q2=1)
    with pytest.raises(ValueError, match="has a temperature column"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"], temperature="20 C", b=40)
    with pytest.raises(ValueError, match="no pressure column"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, bad, ["b"], temperature="20 C", b=40)
    with pytest.raises(ValueError, match="inverted"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"], bounds={"b": (500, 1)}, b=40)
    with pytest.raises(ValueError, match="not among the parameters"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"], bounds={"affine_factor": (1, 2)}, b=40)
    with pytest.raises(ValueError, match="not one of log, linear"):
        rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, path, ["b"], residuals="square", b=40)
    with pytest.raises(ValueError, match="unknown model|no model"):
        rubfric.fit("kluppel", COMPOUND, ROAD, path, ["b"], b=40)


def test_a_flat_parameter_is_not_identifiable_as_in_the_cli(cli, tmp_path):
    """With the micro-texture crossover at 1 nm (below every excited length), the micro
    fractal dimension has no effect on mu: the fit names it, gives it no number, and
    leaves it out of [models], as `rubfric fit` does."""
    data = tmp_path / "flat.csv"
    data.write_text("velocity_m_per_s,mu\n1e-3,0.5\n3e-3,0.6\n1e-2,0.7\n3e-2,0.8\n1e-1,0.9\n")
    cli_out = tmp_path / "cli.toml"
    done = cli("fit", "--model", "kluppel-heinrich", "--compound", "builtin:sbr_tread", "--surface",
               "builtin:asphalt_sharp", "--data", str(data), "--temperature", "20C", "--pressure", "0.3MPa",
               "--parameters", "b,micro_fractal_dimension", "--option", "b=30",
               "--option", "micro_fractal_dimension=2.3", "--option", "crossover_length=1 nm",
               "--bounds", "micro_fractal_dimension=2.01:2.99", "--out", str(cli_out), "--json")
    report = json.loads(done.stdout)
    f = rubfric.fit("kluppel-heinrich", COMPOUND, ROAD, str(data), ["b", "micro_fractal_dimension"],
                    temperature="20 C", pressure="0.3 MPa", b=30, micro_fractal_dimension=2.3,
                    crossover_length="1 nm", bounds={"micro_fractal_dimension": (2.01, 2.99)})
    assert f.fitted_toml == cli_out.read_text()
    assert f.parameters == report["parameters"]
    assert list(f.not_identifiable) == ["micro_fractal_dimension"]
    assert "do not depend on it" in f.not_identifiable["micro_fractal_dimension"]
    assert "micro_fractal_dimension" not in f.values and "b" in f.values
    assert f.correlation[1] == [None, None]
    assert "micro_fractal_dimension =" not in f.fitted_toml.split("\n[fit]")[0]
