"""Analytic band statistics: closed forms, quadrature, Lyapunov and ISO 8608 levels."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError, build_model, closed_loop
from quartercar.analysis import BANDS, analytic_band_statistics, band_integral
from quartercar.analysis.bands import total_variance
from quartercar.control import design_lqr
from quartercar.model.actuators import with_first_order_lag
from quartercar.model.network import ROAD, Network, Node, kelvin_voigt
from quartercar.model.statespace import LinearSystem
from quartercar.road.roughness import ISO8608_CLASSES, RoadRoughness, class_limits

OUTPUTS = ["body_acc", "susp_defl", "tire_load", "hub_acc", "body_vel"]


def _systems():
    for name in ("lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"):
        model = build_model(name)
        design = design_lqr(model)
        yield f"P-{name}", model.open_loop().select(OUTPUTS)
        yield f"A-{name}", closed_loop(model, design.feedback).select(OUTPUTS + ["force"])
        yield f"A-{name}-AD1", closed_loop(with_first_order_lag(model), design.feedback).select(OUTPUTS + ["force"])


SYSTEMS = dict(_systems())


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@pytest.mark.parametrize("name", SYSTEMS)
@pytest.mark.parametrize("band", BANDS)
def test_closed_form_equals_adaptive_quadrature(name, band):
    system = SYSTEMS[name]
    exact = band_integral(system, *BANDS[band])
    quad = band_integral(system, *BANDS[band], method="quadrature")
    # quad runs at rtol 1e-11 per sub-interval; the closed form is exact up to rounding: the
    # achieved agreement is ~1e-11 (see docs/model.md), 1e-9 leaves room for platform rounding.
    np.testing.assert_allclose(exact, quad, rtol=1e-9)


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@pytest.mark.parametrize("name", SYSTEMS)
def test_bands_add_up_and_reach_the_lyapunov_variance(name):
    system = SYSTEMS[name].select(["susp_defl", "body_vel"])
    parts = sum(band_integral(system, a, b) for a, b in [(0, 3), (3, 20), (20, 130), (130, 500)])
    np.testing.assert_allclose(parts, band_integral(system, 0, 500), rtol=1e-11)
    gw = 1.7e-3
    # The tail above 1e5 Hz is below 1e-12 of the total for these strictly proper outputs; the
    # Lyapunov solver and the modal closed form round differently (poles span 1..1e3 rad/s),
    # agreeing to ~1.5e-9 at worst, hence 1e-8.
    np.testing.assert_allclose(gw * band_integral(system, 0, 1e5), total_variance(system, gw), rtol=1e-8)


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@settings(max_examples=40, deadline=None)
@given(m=st.floats(10, 1e3), k=st.floats(1e3, 1e6), zeta=st.floats(0.02, 1.5))
def test_one_dof_velocity_variance_closed_form(m, k, zeta):
    """H = (c s + k) / (m s^2 + c s + k): variance q (c^2 + k m) / (2 c m) with q = G_w / 2."""
    c = 2 * zeta * np.sqrt(k * m)
    net = Network([Node("body", m)], [kelvin_voigt("mount", "body", ROAD, k, c)])
    system = net.model({"body_vel": net.velocity("body")}).open_loop()
    gw = 2e-3
    expected = gw / 2 * (c**2 + k * m) / (2 * c * m)
    assert total_variance(system, gw)[0] == pytest.approx(expected, rel=1e-9)
    # Above f_high, |H|^2 ~ (c / m)^2 / (2 pi f)^2: the band misses the tail (c / m)^2 / (4 pi^2 f_high),
    # whose next term is smaller by (omega_n / 2 pi f_high)^2 ~ 1e-10.
    f_high = 1e4 * np.sqrt(k / m)
    tail = gw * (c / m) ** 2 / (4 * np.pi**2 * f_high)
    assert gw * band_integral(system, 0, f_high)[0] == pytest.approx(expected - tail, rel=1e-8)


def test_feedthrough_only_integrates_to_band_width():
    system = LinearSystem(np.array([[-1.0]]), np.array([0.0]), np.array([[0.0]]), np.array([3.0]), ("x",), ("y",))
    assert band_integral(system, 20, 50)[0] == pytest.approx(9.0 * 30.0, rel=1e-14)
    assert np.isinf(total_variance(system, 1.0)[0])


def test_unstable_system_is_refused():
    system = LinearSystem(
        np.array([[0.5]]), np.array([1.0]), np.array([[1.0]]), np.array([0.0]), ("x",), ("y",), name="bad"
    )
    with pytest.raises(InputError, match=r"not stable .*0\.5"):
        band_integral(system, 0, 20)


def test_bad_band_edges():
    with pytest.raises(InputError, match="band edges"):
        band_integral(SYSTEMS["P-lfm"], 50, 20)
    with pytest.raises(InputError, match="'exact' or 'quadrature'"):
        band_integral(SYSTEMS["P-lfm"], 0, 20, method="trapezoid")


def test_statistics_scale_with_road_level():
    """RMS is proportional to sqrt(G_d(n0) v): class D is twice class C at equal speed."""
    system = SYSTEMS["A-hfm-rb-AD1"]
    c = analytic_band_statistics(system, RoadRoughness.from_class("C", 20.0))
    d = analytic_band_statistics(system, RoadRoughness.from_class("D", 20.0))
    for band, values in c.bands.items():
        for out, v in values.items():
            assert d.bands[band][out] == pytest.approx(2 * v, rel=1e-12)
    assert d.force_rms == pytest.approx(2 * c.force_rms, rel=1e-12)
    assert {"bands", "force_rms", "settings", "body_acc_wk_rms"} <= set(c.to_dict())


def test_iso8608_levels():
    assert ISO8608_CLASSES["A"] == pytest.approx(16e-6) and ISO8608_CLASSES["H"] == pytest.approx(262144e-6)
    assert class_limits("C") == pytest.approx((128e-6, 512e-6))
    road = RoadRoughness.from_class("c", 20.0)
    assert road.velocity_psd == pytest.approx((2 * np.pi * 0.1) ** 2 * 256e-6 * 20.0, rel=1e-15)
    with pytest.raises(InputError, match="did you mean"):
        RoadRoughness.from_class("CC", 20.0)
    with pytest.raises(InputError, match="exactly one"):
        RoadRoughness.from_settings("C", 1e-4, 20.0)
    with pytest.raises(InputError, match="speed .* must be > 0"):
        RoadRoughness(1e-4, 0.0)
