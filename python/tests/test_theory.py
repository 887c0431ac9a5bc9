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


def test_closure_flags_match_cli():
    cli = cli_table("closure", "--I", "1e-3,1e-1,1,10", "--Delta", "1e-8")
    py = gouge.theory.closure(cli["I"], Delta=1e-8)
    np.testing.assert_array_equal(py["chi_above_1"], cli["chi_above_1"] == 1)
    assert py["chi_above_1"].any() and not py["chi_above_1"].all()  # both cases on this grid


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
    cli = cli_table("noise", "--I", "1e-8:1e-1:8log", "--V", "1e-6,1e-5", "--chi-c", "0,0.01")
    py = gouge.theory.noise(cli["I"], V=cli["V"], chi_c=cli["chi_c"])
    assert_columns(py, cli, ["s", "R_tot", "R", "R_ext", "chi", "L_T", "delta_f", "I_dagger"])
    np.testing.assert_array_equal(py["I_dagger_defined"], cli["I_dagger_defined"] == 1)
    assert py["I_dagger_defined"].any() and not py["I_dagger_defined"].all()


def test_yield_threshold_matches_cli():
    cli = cli_table("noise", "--yield", "--delta-mu", "1e-4:1e-2:5log", "--mu-c", "0.25", "--b", "0.4",
                    "--chi-c", "0.001")
    py = gouge.theory.yield_threshold(cli["delta_mu"], mu_c=0.25, b=0.4, chi_c=0.001)
    assert_columns(py, cli, ["V_yield", "log10_V_yield", "chi_yield"])
    np.testing.assert_array_equal(py["flows_without_noise"], cli["flows_without_noise"] == 1)
    # A static state already below mu_c g(chi_c) flows without noise (chi_c = 0.1, b = 0.4).
    cli = cli_table("noise", "--yield", "--delta-mu", "0.001,0.01", "--chi-c", "0.1", "--b", "0.4")
    py = gouge.theory.yield_threshold(cli["delta_mu"], chi_c=0.1, b=0.4)
    np.testing.assert_array_equal(py["flows_without_noise"], cli["flows_without_noise"] == 1)
    assert py["flows_without_noise"][0] and py["V_yield"][0] == 0


@pytest.mark.parametrize("model,extra", [("closure", []), ("finite-size", ["--chi-c", "0.01"]),
                                         ("noise", ["--V", "1e-5"]), ("fit", ["--a1", "1e-4"])])
def test_mu_matches_cli_for_every_chi_model(model, extra):
    cli = cli_table("mu", "--chi", model, "--I", "1e-6:1e-1:11log", "--g", "exponential", *extra)
    kw = {extra[0][2:].replace("-", "_"): float(extra[1])} if extra else {}
    py = gouge.theory.mu(cli["I"], chi=model, g="exponential", **kw)
    assert_columns(py, cli, ["s", "chi", "g", "mu"])
    np.testing.assert_array_equal(py["g_negative"], cli["g_negative"] == 1)


def test_flow_curve_matches_cli_summary():
    cli = cli_table("mu", "--summary", "--chi", "noise", "--V", "0,1e-6,1e-5")
    py = gouge.theory.flow_curve(chi="noise", V=cli["V"])
    assert_columns(py, cli, ["I_barrier", "mu_barrier", "I_star", "mu_star", "Delta_mu_hyst", "mu_static",
                             "mu_start", "mu_stop", "mu_rest", "hysteresis_width", "I_start", "I_drop"])
    np.testing.assert_array_equal(py["regime"], cli["regime"])
    np.testing.assert_array_equal(py["n_extrema"], cli["n_extrema"])
    for flag in ["has_creep_maximum", "has_minimum", "Delta_mu_hyst_defined", "has_start_jump", "drops_to_creep"]:
        np.testing.assert_array_equal(py[flag], cli[flag] == 1, err_msg=flag)
    # g < 0 (chi > 1/b) is flagged where the analysis reached it, as the CLI does.
    cli = cli_table("mu", "--summary", "--b", "1,5")
    py = gouge.theory.flow_curve(b=cli["b"])
    np.testing.assert_array_equal(py["g_negative"], cli["g_negative"] == 1)
    assert list(py["g_negative"]) == [False, True]
    assert_columns(py, cli, ["I_g_negative"])


LOOP_SUMMARY_REAL = ["mu_start", "mu_stop", "width", "mu_flow", "mu_rest", "I_peak", "predicted_mu_static",
                     "predicted_mu_start", "predicted_mu_stop", "predicted_mu_rest", "predicted_width"]
LOOP_SUMMARY_EXACT = ["regime", "reached_fast", "left_fast", "started", "stopped", "g_negative", "steps"]


def test_loop_trace_and_summary_match_cli():
    cli = cli_table("loop", "--rate", "1e-3")
    py = gouge.theory.loop(rate=1e-3)
    assert_columns(py, cli, ["t", "mu_app", "I"])
    np.testing.assert_array_equal(py["flowing"], cli["flowing"] == 1)
    np.testing.assert_array_equal(py["g_negative"], cli["g_negative"] == 1)
    # Without noise and with the creep branch of V = 1e-5 (jump_up/jump_down events).
    summary = cli_table("loop", "--summary", "--rate", "1e-3,1e-2", "--chi", "noise", "--V", "0,1e-5")
    ps = gouge.theory.loop_summary(rate=summary["rate"], chi="noise", V=summary["V"])
    assert_columns(ps, summary, LOOP_SUMMARY_REAL)
    for k in LOOP_SUMMARY_EXACT:
        np.testing.assert_array_equal(ps[k], summary[k], err_msg=k)
    assert set(ps["regime"]) == {1, 2}  # weakening (V = 0) and creep (V = 1e-5)
    assert ps["mu_start"][0] == pytest.approx(py["mu_start"], rel=RTOL)


def test_loop_events_match_cli():
    cli = cli_table("loop", "--events", "--rate", "1e-3", "--chi", "noise", "--V", "1e-5")
    one = gouge.theory.loop(rate=1e-3, chi="noise", V=1e-5)
    ev = one["events"]
    np.testing.assert_array_equal(ev["event"], cli["event"])
    np.testing.assert_array_equal(ev["cycle"], cli["cycle"])
    assert_columns(ev, cli, ["t", "mu_app"])
    assert ev["name"] == ["start", "jump_up", "jump_down", "stop"]
    assert [gouge.theory.event_names[k] for k in ev["event"]] == ev["name"]
    # Broadcast over two points: the rows of both, each with the index of its point.
    both = gouge.theory.loop_events(rate=[1e-3, 1e-2], chi="noise", V=1e-5)
    np.testing.assert_array_equal(both["t"][both["point"] == 0], ev["t"])
    assert set(both["point"]) == {0, 1} and np.array_equal(both["index"][0], both["point"])


def test_extrema_match_cli():
    cli = cli_table("mu", "--extrema", "--chi", "noise", "--V", "0,1e-6,1e-5")
    V = np.array([0, 1e-6, 1e-5])
    py = gouge.theory.extrema(chi="noise", V=V)
    np.testing.assert_array_equal(py["kind"], cli["kind"])
    assert_columns(py, cli, ["I", "mu"])
    np.testing.assert_array_equal(V[py["index"]], cli["V"])  # each row's point
    counts = np.bincount(py["point"], minlength=3)
    np.testing.assert_array_equal(counts, gouge.theory.flow_curve(chi="noise", V=V)["n_extrema"])


def test_params_file_is_the_cli_params(tmp_path):
    p = tmp_path / "calibrated.toml"
    gouge.theory.write_params(p, {"C_R": {"value": 3.2, "interval": (2.9, 3.5), "confidence": 0.95,
                                          "source": "a test"},
                                  "theta_s": -0.3, "chi_c": 0.004, "mu_c": 0.25, "b": 0.4},
                              {"sweep": "none (a test)"})
    back = gouge.theory.read_params(p)
    assert back["entries"]["C_R"] == {"value": 3.2, "interval": (2.9, 3.5), "confidence": 0.95, "source": "a test"}
    assert back["entries"]["theta_s"]["value"] == -0.3 and back["provenance"] == {"sweep": "none (a test)"}
    cli = cli_table("closure", "--I", "1e-5:1e-1:5log", "--params", p, "--chi-c", "0.01")
    py = gouge.theory.closure(cli["I"], params=p, chi_c=0.01)  # a keyword wins over the file, as a flag
    assert_columns(py, cli, ["s", "chi", "L_T", "R", "delta_f"])
    assert np.all(cli["C_R"] == 3.2) and np.all(cli["theta_s"] == -0.3) and np.all(cli["chi_c"] == 0.01)
    cli = cli_table("mu", "--summary", "--params", p)
    py = gouge.theory.flow_curve(params=p)
    assert_columns(py, cli, ["mu_static", "mu_star", "I_star"])
    cli = cli_table("noise", "--yield", "--delta-mu", "1e-3,1e-2", "--params", p)
    py = gouge.theory.yield_threshold(cli["delta_mu"], params=p)
    assert_columns(py, cli, ["V_yield", "chi_yield"])
    bad = tmp_path / "bad.toml"
    bad.write_text('schema = "gouge-theory-params"\nschema_version = 1\ntheta_s = 0.5\n')
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(1e-3, params=bad)
    status, _, err = gouge_cli("theory", "closure", "--I", "1e-3", "--params", bad, check=False)
    assert status == 2 and e.value.key == "params" and f"gouge: error: --{e.value}" in err
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.write_params(bad, {"theta_s": 0.5})
    assert e.value.key == "theta_s"


def test_closure_on_a_tabulated_pdf_is_the_cli_pdf(tmp_path):
    # P(x) = A x^theta_s tabulated on log bins: Eq. 7 is then Eq. 8 with C_chi = A/(1+theta_s);
    # A = 1 + theta_s puts all the mass below x = 1, the last edge.
    theta_s = -1 / 3
    A = 1 + theta_s
    edges = np.logspace(-6, 0, 61)
    mass = A / (1 + theta_s) * np.diff(edges ** (1 + theta_s))
    counts = np.round(mass * 1e12)
    total = counts.sum() + A / (1 + theta_s) * edges[0] ** (1 + theta_s) * 1e12
    density = counts / (total * np.diff(edges))
    run = tmp_path / "pdf.h5"
    gouge.fits.write_synthetic_run(run, {"contact.delta": 1e-4, "contact.mu_p": 0.3, "particles.n": 100},
                                   {"drive.mode": "walls"}, {"I": 1e-3, "Delta": 1e-4},
                                   pdf={"edges": edges, "density": density, "counts": counts, "total": total,
                                        "below": total - counts.sum(), "above": 0})
    cli = cli_table("closure", "--I", "1e-6:1e-2:5log", "--pdf", run)
    py = gouge.theory.closure(cli["I"], pdf=run)
    assert_columns(py, cli, ["s", "chi", "L_T", "R", "delta_f"])
    np.testing.assert_array_equal(py["delta_f_below_table"], cli["delta_f_below_table"] == 1)
    same = gouge.theory.closure(cli["I"], pdf=gouge.read_run(run)["pdf"])  # read_run's dict: the same P(x)
    np.testing.assert_array_equal(same["chi"], py["chi"])
    power = gouge.theory.closure(cli["I"], C_chi=A / (1 + theta_s))
    np.testing.assert_allclose(py["chi"], power["chi"], rtol=1e-6)  # rounding of the counts to integers
    half = gouge.theory.sliding_excess(py["delta_f"], pdf=run)["chi_excess"]
    np.testing.assert_allclose(half, py["chi"], rtol=1e-9)  # Eq. 7 holds at the root (chi_c = 0)
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(1e-3, pdf=run, theta_s=-0.4)
    assert e.value.key == "theta_s"


def test_a_model_parameter_the_model_does_not_use_is_an_error():
    status, _, err = gouge_cli("theory", "mu", "--chi", "fit", "--Q", "2", check=False)
    assert status == 2 and "--Q" in err
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.mu(1e-3, chi="fit", Q=2)
    assert e.value.key == "Q" and "is not used by chi='fit'" in str(e.value)
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.flow_curve(I1=0.2)
    assert e.value.key == "I1"


def test_hertz_law_matches_cli():
    # Every solver that takes the closure's parameters takes law=, as the CLI's --law.
    I = "1e-6:1e-1:6log"
    cli = cli_table("closure", "--I", I, "--chi-c", "0.01", "--law", "hertz")
    py = gouge.theory.closure(cli["I"], chi_c=0.01, law="hertz")
    assert_columns(py, cli, ["s", "chi", "L_T", "R", "delta_f"])
    linear = gouge.theory.closure(cli["I"], chi_c=0.01)
    assert np.all(py["chi"] != linear["chi"])
    np.testing.assert_array_equal(gouge.theory.closure(cli["I"], chi_c=0.01, law="linear")["chi"], linear["chi"])
    cli = cli_table("noise", "--I", I, "--V", "1e-5", "--law", "hertz")
    py = gouge.theory.noise(cli["I"], V=1e-5, law="hertz")
    assert_columns(py, cli, ["R_tot", "chi", "L_T", "delta_f", "I_dagger"])
    cli = cli_table("noise", "--yield", "--delta-mu", "1e-4:1e-2:5log", "--law", "hertz")
    py = gouge.theory.yield_threshold(cli["delta_mu"], law="hertz")
    assert_columns(py, cli, ["V_yield", "chi_yield"])
    for model, kw in [("closure", {}), ("finite-size", {"chi_c": 0.01}), ("noise", {"V": 1e-5})]:
        extra = [a for k, v in kw.items() for a in ("--" + k.replace("_", "-"), str(v))]
        cli = cli_table("mu", "--I", I, "--chi", model, "--law", "hertz", *extra)
        py = gouge.theory.mu(cli["I"], chi=model, law="hertz", **kw)
        assert_columns(py, cli, ["chi", "mu"])
        assert np.all(py["chi"] != gouge.theory.mu(cli["I"], chi=model, **kw)["chi"]), model
    cli = cli_table("finite-size", "--I", I, "--law", "hertz")
    py = gouge.theory.finite_size(cli["I"], law="hertz")
    assert_columns(py, cli, ["s", "chi"])
    assert np.all(py["chi"] != gouge.theory.finite_size(cli["I"])["chi"])
    cli = cli_table("mu", "--summary", "--law", "hertz")
    assert_columns(gouge.theory.flow_curve(law="hertz"), cli, ["mu_static", "mu_star", "I_star"])
    cli = cli_table("loop", "--summary", "--rate", "1e-3", "--law", "hertz")
    assert_columns(gouge.theory.loop_summary(rate=1e-3, law="hertz"), cli, LOOP_SUMMARY_REAL)


def test_law_from_a_hertz_parameter_file(tmp_path):
    # gouge report writes law = "hertz" into a Hertz family's provenance: params= uses it, as
    # --params does, and law= wins over it.
    p = tmp_path / "hertz.toml"
    gouge.theory.write_params(p, {"C_R": 3.2}, {"law": "hertz"})
    cli = cli_table("closure", "--I", "1e-5:1e-1:5log", "--params", p)
    py = gouge.theory.closure(cli["I"], params=p)
    assert_columns(py, cli, ["chi", "R", "delta_f"])
    np.testing.assert_array_equal(py["chi"], gouge.theory.closure(cli["I"], C_R=3.2, law="hertz")["chi"])
    np.testing.assert_array_equal(gouge.theory.closure(cli["I"], params=p, law="linear")["chi"],
                                  gouge.theory.closure(cli["I"], C_R=3.2)["chi"])
    gouge.theory.mu(1e-3, chi="fit", params=p)  # the file's law is not typed: Eq. A.1 leaves it unused
    cli = cli_table("finite-size", "--I", "1e-5:1e-1:5log", "--params", p)
    py = gouge.theory.finite_size(cli["I"], params=p)
    assert_columns(py, cli, ["chi"])
    np.testing.assert_array_equal(py["chi"], gouge.theory.finite_size(cli["I"], law="hertz")["chi"])
    np.testing.assert_allclose(gouge.theory.exponents(params=p)["alpha"], 4 / 9, rtol=1e-15)  # the file's law


def test_bad_law_values_are_errors():
    for fn in (gouge.theory.closure, gouge.theory.finite_size, gouge.theory.noise, gouge.theory.yield_threshold,
               gouge.theory.mu):
        with pytest.raises(ValueError, match="law = hooke is out of range: allowed linear or hertz") as e:
            fn(1e-3, law="hooke")
        assert isinstance(e.value, gouge.ConfigError) and e.value.key == "law"
    with pytest.raises(ValueError, match="law = hooke is out of range: allowed linear or hertz") as e:
        gouge.theory.exponents(-1 / 3, law="hooke")
    assert isinstance(e.value, gouge.ConfigError) and e.value.key == "law"
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(1e-3, law=None)
    assert e.value.key == "law"
    # Eq. A.1 takes no law: given with chi='fit' it is an error, as --law with --chi fit is
    for call in (lambda: gouge.theory.mu(1e-3, chi="fit", law="hertz"),
                 lambda: gouge.theory.flow_curve(chi="fit", law="linear"),
                 lambda: gouge.theory.loop_summary(chi="fit", law="hertz")):
        with pytest.raises(gouge.ConfigError, match="law: is not used by chi='fit'") as e:
            call()
        assert e.value.key == "law"
    status, _, err = gouge_cli("theory", "mu", "--chi", "fit", "--law", "hertz", check=False)
    assert status == 2 and "--law: is not used by --chi fit" in err


def test_a_million_points_in_one_call():
    I = np.logspace(-6, -1, 10**6)
    r = gouge.theory.closure(I, Delta=1e-4)
    assert r["chi"].shape == (10**6,)
    np.testing.assert_array_equal(r["chi"], gouge.theory._closure_loop(I, 1e-4, 0.0))  # the same solves


def test_ctrl_c_stops_a_long_theory_call():
    import os, signal, threading, time
    I = np.logspace(-6, -1, 10**8)  # minutes of Brent solves with chi_c > 0 (about 2 us each)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            gouge.theory.closure(I, chi_c=0.01)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 20  # stopped within a few 2^16-point blocks, not after 1e8 points


def test_closed_forms():
    e = gouge.theory.exponents(np.array([-1 / 3, -0.5]))
    np.testing.assert_allclose(e["alpha"], [2 / 5, 1 / 3], rtol=1e-15)  # (1+θ)/(2+θ), exact up to rounding
    np.testing.assert_allclose(e["beta"], [3 / 5, 2 / 3], rtol=1e-15)
    np.testing.assert_array_equal(gouge.theory.exponents([-1 / 3, -0.5], law="linear")["alpha"], e["alpha"])
    h = gouge.theory.exponents(-1 / 3, law="hertz")  # nu = 3(1+theta_s)/5 = 2/5 (docs/theory.md)
    np.testing.assert_allclose([h["alpha"], h["gamma"], h["beta"]], [4 / 9, 10 / 9, 2 / 3], rtol=1e-15)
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


def test_columns_selects_outputs():
    I = np.logspace(-6, -1, 50)
    full = gouge.theory.closure(I, chi_c=0.01)
    some = gouge.theory.closure(I, chi_c=0.01, columns=["R", "chi"])
    assert list(some) == ["R", "chi"]
    np.testing.assert_array_equal(some["chi"], full["chi"])
    assert list(gouge.theory.flow_curve(V=[0, 1e-5], chi="noise", columns="regime")) == ["regime"]
    with pytest.raises(gouge.ConfigError) as e:
        gouge.theory.closure(I, columns=["chi", "mu"])
    assert e.value.key == "columns" and "mu" in str(e.value)


def test_help_names_units_and_equations():
    import pydoc
    text = pydoc.render_doc(gouge, renderer=pydoc.plaintext)
    assert "D = 1" in text and "Eqs. 4, 5, 8" in text
    for name in gouge.theory.__all__:
        f = getattr(gouge.theory, name)
        if callable(f):
            assert f.__doc__ and len(f.__doc__) > 80, name
    for f in (gouge.theory.closure, gouge.theory.noise, gouge.theory.mu, gouge.theory.finite_size,
              gouge.theory.loop, gouge.theory.exponents, gouge.theory.chi_fit_form):
        assert "Eq" in f.__doc__, f.__name__
    for name in gouge.fits.__all__ + ["read_run", "read_sweep", "shear"]:
        f = getattr(gouge.fits, name, None) or getattr(gouge, name)
        assert f.__doc__ and len(f.__doc__) > 80, name
    assert "[D sqrt(rho/p)]" in gouge.shear.__doc__ and "Delta" in gouge.Scene.__doc__
