"""gouge.theory against `gouge theory` on the same parameter points (the CLI's CSV carries 15
significant digits, so agreement is asserted to rtol 1e-12), plus broadcasting and errors."""
import numpy as np
import pytest

import gouge
from conftest import cli_table, gouge_cli

RTOL = 1e-12  # CSV has 15 significant digits; the inputs are read back from it too


def assert_columns(py, cli, names, rtol=RTOL):
    for n in names:
        np.testing.assert_allclose(np.ravel(py[n]), cli[n], rtol=rtol, atol=0, err_msg=n)


def test_closure_matches_cli_on_a_grid():
    # Short decimals, so both sides start from the same doubles (and take the same Brent steps).
    I = np.array([1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 0.2, 0.5])
    Delta = np.array([1e-4, 1e-3])
    cli = cli_table("closure", "--I", ",".join(map(repr, I)), "--Delta", "1e-4,1e-3", "--chi-c", "0.02")
    # The CLI varies I fastest: Delta along axis 0, I along axis 1 of the broadcast.
    py = gouge.theory.closure(I[None, :], Delta=Delta[:, None], chi_c=0.02)
    assert py["chi"].shape == (2, 13)
    assert_columns(py, cli, ["s", "chi", "L_T", "R", "delta_f"])
    np.testing.assert_array_equal(np.ravel(py["iterations"]), cli["iterations"])
    assert py["iterations"].dtype == np.int64


def test_finite_size_matches_cli():
    cli = cli_table("finite-size", "--I", "1e-7:1e-1:9log", "--theta-s", "-0.4", "--C", "2")
    py = gouge.theory.finite_size(cli["I"], theta_s=-0.4, C=2)
    assert_columns(py, cli, ["s", "chi"])


def test_noise_matches_cli():
    cli = cli_table("noise", "--I", "1e-8:1e-1:8log", "--V", "1e-6,1e-5")
    py = gouge.theory.noise(cli["I"], V=cli["V"])
    assert_columns(py, cli, ["s", "R_tot", "R", "R_ext", "chi", "L_T", "delta_f", "I_dagger"])


def test_yield_threshold_matches_cli():
    cli = cli_table("noise", "--yield", "--delta-mu", "1e-4:1e-2:5log", "--mu-c", "0.25", "--b", "0.4",
                    "--chi-c", "0.001")
    py = gouge.theory.yield_threshold(cli["delta_mu"], mu_c=0.25, b=0.4, chi_c=0.001)
    assert_columns(py, cli, ["V_yield", "chi_yield"])


@pytest.mark.parametrize("model,extra", [("closure", []), ("finite-size", ["--chi-c", "0.01"]),
                                         ("noise", ["--V", "1e-5"]), ("fit", ["--a1", "1e-4"])])
def test_mu_matches_cli_for_every_chi_model(model, extra):
    cli = cli_table("mu", "--chi", model, "--I", "1e-6:1e-1:11log", "--g", "exponential", *extra)
    kw = {extra[0][2:].replace("-", "_"): float(extra[1])} if extra else {}
    py = gouge.theory.mu(cli["I"], chi=model, g="exponential", **kw)
    assert_columns(py, cli, ["s", "chi", "g", "mu"])


def test_flow_curve_matches_cli_summary():
    cli = cli_table("mu", "--summary", "--chi", "noise", "--V", "0,1e-6,1e-5")
    py = gouge.theory.flow_curve(chi="noise", V=cli["V"])
    assert_columns(py, cli, ["I_barrier", "mu_barrier", "I_star", "mu_star", "Delta_mu_hyst", "mu_static",
                             "mu_start", "mu_stop", "mu_rest", "hysteresis_width", "I_start", "I_drop"])
    np.testing.assert_array_equal(py["regime"], cli["regime"])
    np.testing.assert_array_equal(py["n_extrema"], cli["n_extrema"])
    for flag in ["has_creep_maximum", "has_minimum", "Delta_mu_hyst_defined", "has_start_jump", "drops_to_creep"]:
        np.testing.assert_array_equal(py[flag], cli[flag] == 1, err_msg=flag)


def test_loop_trace_and_summary_match_cli():
    cli = cli_table("loop", "--rate", "1e-3")
    py = gouge.theory.loop(rate=1e-3)
    assert_columns(py, cli, ["t", "mu_app", "I"])
    np.testing.assert_array_equal(py["flowing"], cli["flowing"] == 1)
    summary = cli_table("loop", "--summary", "--rate", "1e-3,1e-2")
    ps = gouge.theory.loop_summary(rate=summary["rate"])
    assert_columns(ps, summary, ["mu_start", "mu_stop", "width", "predicted_mu_static", "predicted_mu_stop"])
    assert ps["mu_start"][0] == pytest.approx(py["mu_start"], rel=RTOL)


def test_closed_forms():
    e = gouge.theory.exponents(np.array([-1 / 3, -0.5]))
    np.testing.assert_allclose(e["alpha"], [2 / 5, 1 / 3], rtol=1e-15)  # (1+θ)/(2+θ), exact up to rounding
    np.testing.assert_allclose(e["beta"], [3 / 5, 2 / 3], rtol=1e-15)
    s = np.logspace(-3, 3, 7)
    chi = gouge.theory.chi_fit_form(s, a1=1e-4, a2=0.5, a3=0.4, a4=2)["chi"]
    np.testing.assert_allclose(chi, np.sqrt(1e-4 + 0.5 * s**0.8) / (1 + 2 * s**0.4), rtol=1e-13)


def test_broadcasting_shapes_and_scalars():
    r = gouge.theory.closure(np.full((3, 1, 4), 1e-3), Delta=np.array([1e-4, 1e-3])[:, None], Q=[1, 2, 3, 4])
    assert r["chi"].shape == (3, 2, 4)
    # Along Q (last axis) only Q changes: chi must follow Q s^2 alone (footnote to Eqs. 9-12).
    one = gouge.theory.closure(1e-3, Delta=1e-3, Q=3)
    assert isinstance(one["chi"], np.floating)
    assert one["chi"] == r["chi"][0, 1, 2]
    empty = gouge.theory.closure(np.array([]))
    assert empty["chi"].shape == (0,)


def test_errors_name_the_parameter_as_the_cli_does():
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure([1e-3, 1e-2], theta_s=[-0.3, 0.5])
    assert e.value.key == "theta_s"
    assert "(at index (1,)" in str(e.value)
    status, _, err = gouge_cli("theory", "closure", "--I", "1e-3", "--theta-s", "0.5", check=False)
    assert status == 2
    assert str(e.value).split(" (at index")[0] in err  # the same words as the CLI
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure([1e-3, 1e-2], Delta=[1e-4, 1e-3, 1e-2])
    assert e.value.key == "Delta" and "does not broadcast" in str(e.value)
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(1e-3, Delat=1e-4)
    assert e.value.key == "Delat" and "unknown parameter" in str(e.value)
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure("fast")
    assert e.value.key == "I"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(None)
    assert e.value.key == "I"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(-1.0)
    assert e.value.key == "I"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.mu(1e-3, chi="magic")
    assert e.value.key == "chi"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.loop(rate=[1e-3, 1e-2])
    assert e.value.key == "rate"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.loop(rate=1e-3, ode_rel_tol=1.0)
    assert e.value.key == "ode_rel_tol"
    with pytest.raises(gouge.NumericalError, match="did not converge"):
        gouge.theory.closure(1e-3, chi_c=0.01, max_iter=1)
    assert gouge_cli("theory", "closure", "--I", "1e-3", "--chi-c", "0.01", "--max-iter", "1", check=False)[0] == 1


def test_help_is_useful():
    doc = gouge.theory.closure.__doc__
    assert "Eqs. 4, 5, 8" in doc and "theta_s = -0.333333" in doc and "Delta = 0.0001" in doc
