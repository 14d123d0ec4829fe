"""A controller written in Python in the C++ run loop: analytic cases of the
plant (docs/mathematics.md eq. 1-3, linear damping), its states, its errors."""

import math

import numpy as np
import pytest

import usvbench

# The plant of the default vessel alone: no disturbance, no current, no limits, no observer.
BASE = {"disturbance": {"type": "none"}, "observer": {"type": "none"},
        "initial": {"eta": [0, 0, 0], "nu": [0, 0, 0]},
        "simulation": {"t_final": 5, "dt": 1e-3, "output_interval": 0.5}}


def vessel():
    return usvbench.defaults()["vessel"]


class ConstantThrust:
    """tau_u = c, tau_r = 0: u' = (c - d11 u) / m11 from rest, v = r = 0."""
    state_size = 0

    def __init__(self, c):
        self.c = c
        self.calls = 0

    def compute(self, t, x, ref, d_hat, xc):
        self.calls += 1
        return self.c, 0.0


class RampThrust:
    """One state xc with xc' = 1 (xc = t from xc(0) = 0) and tau_u = k xc: a ramp."""
    state_size = 1
    diagnostic_channels = ("ue",)

    def __init__(self, k):
        self.k = k

    def init_state(self, x, ref):
        return [0.0]

    def compute(self, t, x, ref, d_hat, xc):
        return self.k * xc[0], 0.0, [1.0], {"ue": xc[0] - t}


def test_constant_thrust_follows_the_first_order_surge_response():
    v, c = vessel(), 2e4
    ctl = ConstantThrust(c)
    r = usvbench.simulate(BASE, controller=ctl)
    t, u, x = r.trajectory["t"], r.trajectory["u"], r.trajectory["x"]
    a = v["d11"] / v["m11"]
    u_exact = c / v["d11"] * (1 - np.exp(-a * t))
    x_exact = c / v["d11"] * (t - (1 - np.exp(-a * t)) / a)
    assert np.max(np.abs(u - u_exact)) < 1e-9 * np.max(u_exact)  # RK4 at dt = 1 ms: error ~ (a dt)^4
    assert np.max(np.abs(x - x_exact)) < 1e-9 * np.max(x_exact)
    assert np.all(r.trajectory["v"] == 0) and np.all(r.trajectory["r"] == 0)
    assert np.all(r.trajectory["tau_u"] == c)
    # Four RK4 stages per step and one more evaluation (the output samples and the metrics
    # reuse the stage evaluations): the derivative count of the cost measurement.
    assert ctl.calls == 4 * 5000 + 1
    assert r.scenario["controller"] == {"type": "python", "class": "ConstantThrust"}


def test_a_controller_state_is_integrated_and_handed_back():
    v, k = vessel(), 1e4
    r = usvbench.simulate(BASE, controller=RampThrust(k))
    t, u = r.trajectory["t"], r.trajectory["u"]
    a, m = v["d11"] / v["m11"], v["m11"]
    # m u' + d u = k t from rest: u = k/d (t - (1 - e^{-a t}) / a).
    u_exact = k / v["d11"] * (t - (1 - np.exp(-a * t)) / a)
    assert np.max(np.abs(u - u_exact)) < 1e-9 * np.max(u_exact)
    assert np.all(r.trajectory["tau_u"] == pytest.approx(k * t, rel=1e-12, abs=1e-9))
    assert np.max(np.abs(r.trajectory["ue"])) < 1e-9  # the diagnostics dict reaches the columns
    assert m > 0


def test_a_python_exception_reaches_the_caller():
    class Broken:
        state_size = 0

        def compute(self, t, x, ref, d_hat, xc):
            if t > 1:
                raise ZeroDivisionError("from the controller")
            return 0.0, 0.0

    with pytest.raises(ZeroDivisionError, match="from the controller"):
        usvbench.simulate(BASE, controller=Broken())


@pytest.mark.parametrize("ret, message", [((1.0,), "must return"), ((1.0, 0.0, [1.0, 2.0]), "expected 0 values"),
                                         ((1.0, 0.0, [], {"s3": 1}), "unknown diagnostic \"s3\"")])
def test_a_wrong_return_value_is_a_value_error(ret, message):
    class Wrong:
        state_size = 0

        def compute(self, t, x, ref, d_hat, xc):
            return ret

    with pytest.raises(ValueError, match=message):
        usvbench.simulate(BASE, controller=Wrong())


def test_missing_methods_and_state_sizes_out_of_range_are_refused():
    class NoCompute:
        state_size = 0

    class NoInit:
        state_size = 2

        def compute(self, *a):
            return 0.0, 0.0, [0.0, 0.0]

    class TooBig(NoInit):
        state_size = 1000

    with pytest.raises(TypeError, match="has no method compute"):
        usvbench.simulate(BASE, controller=NoCompute())
    with pytest.raises(TypeError, match="no method init_state"):
        usvbench.simulate(BASE, controller=NoInit())
    with pytest.raises(ValueError, match=r"controller .*TooBig\.state_size: must be in 0\.\."):
        usvbench.simulate(BASE, controller=TooBig())


@pytest.mark.parametrize("size", ["2", 2.0, True, None])
def test_a_state_size_that_is_no_int_is_refused_naming_it(size):
    class Sized:
        state_size = size

        def init_state(self, x, ref):
            return [0.0, 0.0]

        def compute(self, *a):
            return 0.0, 0.0, [0.0, 0.0]

    with pytest.raises(ValueError, match=r"controller .*Sized\.state_size: must be an int in 0\.\.\d+ \(got "):
        usvbench.simulate(BASE, controller=Sized())


@pytest.mark.parametrize("ret, expected", [
    (None, r"must return \(tau_u, tau_r\[, xc_dot\[, diagnostics\]\]\), got NoneType"),
    ("ab", r"must return .*got str"),
    (("1.0", 0.0), r"tau_u: expected a real number, got str"),
    ((0.0, [1.0]), r"tau_r: expected a real number, got list of 1"),
    ((0.0, None), r"tau_r: expected a real number, got NoneType"),
    ((0.0, 0.0, 5.0), r"xc_dot: expected a sequence of 0 real numbers \(state_size\), got float"),
])
def test_a_wrong_return_type_names_the_class_the_method_and_what_was_expected(ret, expected):
    class Typed:
        state_size = 0

        def compute(self, t, x, ref, d_hat, xc):
            return ret

    with pytest.raises(ValueError, match=r"controller .*Typed\.compute: " + expected):
        usvbench.simulate(BASE, controller=Typed())


def test_a_wrong_state_derivative_names_the_item():
    class OneState:
        state_size = 1

        def init_state(self, x, ref):
            return ["zero"]

        def compute(self, t, x, ref, d_hat, xc):
            return 0.0, 0.0, [0.0]

    with pytest.raises(ValueError, match=r"OneState\.init_state: the returned value\[0\]: expected a real number, got str"):
        usvbench.simulate(BASE, controller=OneState())


@pytest.mark.parametrize("scenario, key", [
    ({"controller": {"lambda1": float("nan")}}, "controller.lambda1"),
    ({"initial": {"eta": [0.0, float("inf"), 0.0]}}, r"initial.eta\[1\]"),
])
def test_a_non_finite_number_in_a_scenario_dict_names_its_key(scenario, key):
    with pytest.raises(ValueError, match=key + r": must be a finite number \(got (nan|inf)\)"):
        usvbench.simulate(scenario)
    with pytest.raises(ValueError, match="controller.lambda1: must be a finite number"):
        usvbench.simulate(BASE, set={"controller.lambda1": float("nan")})


def test_the_measured_state_and_reference_reach_the_controller():
    seen = []

    class Spy:
        state_size = 0

        def compute(self, t, x, ref, d_hat, xc):
            seen.append((t, x, ref, d_hat))
            return 0.0, 0.0

    s = dict(BASE, initial={"eta": [1, 2, 0.5], "nu": [0.1, 0, 0]},
             reference={"type": "straight", "x0": 3, "y0": 4, "a": 10, "b": 1})
    usvbench.simulate(s, controller=Spy())
    t, x, ref, d_hat = seen[0]
    assert t == 0 and x == (1, 2, 0.5, 0.1, 0, 0) and d_hat == (0, 0, 0)
    assert ref[:4] == (3, 4, 10, 1) and math.isclose(ref[4], 0) and math.isclose(ref[6], 0)


class Channels:
    """Declares its own diagnostic channels: q = t (dict form) or as a sequence, w = 2 t."""
    state_size = 0

    def __init__(self, channels=("q", "w"), form="dict", drop=None):
        self.diagnostic_channels = channels
        self.form, self.drop = form, drop

    def compute(self, t, x, ref, d_hat, xc):
        if self.form == "seq":
            return 0.0, 0.0, [], (t, 2 * t)
        d = {"q": t, "w": 2 * t}
        if self.drop:
            del d[self.drop]
        return 0.0, 0.0, [], d


def test_declared_channels_become_the_trajectory_columns():
    for form in ("dict", "seq"):
        r = usvbench.simulate(BASE, controller=Channels(form=form))
        t = r.trajectory["t"]
        assert np.array_equal(r.trajectory["q"], t), form
        assert np.array_equal(r.trajectory["w"], 2 * t), form
        # Not on the virtual law: no s1/s2/ue columns, and the velocity metrics are null.
        assert not {"s1", "s2", "ue", "ve", "alpha_u", "b_guarded"} & set(r.trajectory), form
        assert r.metrics["iae_ue"] is None and r.metrics["settling_time_velocity"] is None, form
        assert r.metrics["b_guarded_steps"] == 0, form


def test_channel_declarations_and_values_are_checked():
    with pytest.raises(ValueError, match="must give every declared channel"):
        usvbench.simulate(BASE, controller=Channels(drop="w"))
    with pytest.raises(ValueError, match="unknown diagnostic \"w\""):
        usvbench.simulate(BASE, controller=Channels(channels=("q",)))
    with pytest.raises(ValueError, match="declares diagnostic_channels \\(q\\) but returned no diagnostics"):
        class Silent:
            state_size = 0
            diagnostic_channels = ["q"]

            def compute(self, t, x, ref, d_hat, xc):
                return 0.0, 0.0
        usvbench.simulate(BASE, controller=Silent())
    with pytest.raises(ValueError, match="\"q\" is declared twice"):
        usvbench.simulate(BASE, controller=Channels(channels=("q", "q")))


def test_an_attribute_that_raises_is_not_taken_for_absent():
    class Raising:
        @property
        def state_size(self):
            raise RuntimeError("state_size broke")

        def compute(self, *a):
            return 0.0, 0.0

    class RaisingChannels:
        @property
        def diagnostic_channels(self):
            raise RuntimeError("channels broke")

        def compute(self, *a):
            return 0.0, 0.0

    class Huge:
        state_size = 10 ** 30

        def compute(self, *a):
            return 0.0, 0.0

    class NotNames:
        diagnostic_channels = (1, None)

        def compute(self, *a):
            return 0.0, 0.0, [], {}

    with pytest.raises(RuntimeError, match="state_size broke"):
        usvbench.simulate(BASE, controller=Raising())
    with pytest.raises(RuntimeError, match="channels broke"):
        usvbench.simulate(BASE, controller=RaisingChannels())
    with pytest.raises(ValueError, match=r"Huge\.state_size: must be in 0\.\.\d+ \(got 1000000000000000000000000000000\)"):
        usvbench.simulate(BASE, controller=Huge())
    with pytest.raises(ValueError, match=r"NotNames\.diagnostic_channels: every name must be a str \(got int\)"):
        usvbench.simulate(BASE, controller=NotNames())
