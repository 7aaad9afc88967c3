"""What the explorer shows is what the library computes: the exact band table and PSD of a linear loop, one
simulation's for a nonlinear one, the modes, the ear."""

import numpy as np
import pytest

from quartercar import Case
from quartercar.acoustics.ntf import EXAMPLE_NTF, load_ntf
from quartercar.app.answers import PSD_FREQUENCIES_HZ, answer
from quartercar.report.bands import band_values
from quartercar.specs import LqrSpec, RunSpec
from quartercar.studies.noise import interior_noise


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_a_linear_loop_answers_from_its_exact_methods():
    case = Case("hfm-rb", controller=LqrSpec())
    found = answer(case)
    assert found.method == "sampled" and "exact" in found.method_text
    assert {k: v for k, (v, _) in found.bands.items()} == band_values(case.bands())
    assert found.bands["body_acc 50-500"][1] == "m/s^2"
    np.testing.assert_array_equal(found.psd, case.psd("body_acc", PSD_FREQUENCIES_HZ))
    np.testing.assert_array_equal(found.lines_hz, case.sampled().lines_hz(1.0, 500.0))
    modal = case.modal()
    assert [m["label"] for m in found.modes] == [
        *(m.label for m in modal.modes),
        *(f"{p.label} (real pole)" for p in modal.real_poles),
    ]


def test_a_nonlinear_loop_answers_from_one_simulation():
    """Skyhook: the band values of ``Case.bands("time")`` (the same seeded run), and the passive car's modes."""
    case = Case("hfm-rb", run=RunSpec(duration_s=6.0)).with_value("controller.kind", "skyhook")
    found = answer(case)
    assert found.method == "time"
    expected = band_values(case.bands("time"))
    assert {k: v for k, (v, _) in found.bands.items()} == pytest.approx(expected, rel=1e-12)
    assert found.modes[0]["label"].startswith("passive: ")
    assert found.lines_hz.size == 0 and found.frequency_hz.min() >= 1.0


def test_the_ear_is_interior_noise_s():
    ntf = load_ntf(EXAMPLE_NTF)
    case = Case("hfm-rb")
    found = answer(case, ntf)
    expected = interior_noise(case, ntf=ntf).bands["0-500"]
    assert found.noise["0-500"] == {k: expected[k] for k in ("LA_dBA", "rnc_dBA", "rnc_causal_dBA")}
    assert len(found.noise["thirds"]) == 18  # 10-500 Hz


def test_the_car_answers_at_the_seat():
    found = answer(Case("hfm-rb", vehicle="car"))
    assert "seat_acc 50-500" in found.bands and found.psd.shape == PSD_FREQUENCIES_HZ.shape
