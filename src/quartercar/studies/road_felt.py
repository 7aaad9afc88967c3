"""The road the tire feels, in the study: the random road's band values with and without the tire's enveloping,
and which published conclusions (those of the continuous loop) still hold with it.

``docs/model.md``, "The road the tire feels". The published comparison is made at a point contact; a tire
envelops road wavelengths shorter than its contact patch. Each variant is evaluated exactly (its own method) at
a point contact, through the moving mean and through the tandem cam; every claim judged on the continuous loop
is judged again with each enveloping (the reproduction's choice "tire contact" does the same for the claims not
reproduced).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..case import Case

__all__ = ["CONTACTS", "LENGTHS", "RoadFeltResult", "run_road_felt"]

#: The tire contacts compared.
CONTACTS = ("none", "moving-mean", "tandem-cam")
#: The contact lengths compared (``[tire] contact_length``): MF-Tyre 6.1's (the default), a length a footprint
#: test could give (110 mm: an example, not a measurement of the set's tire), and the geometric chord.
LENGTHS = ("mf61", 0.110, "chord")


@dataclass
class RoadFeltResult:
    """The band values per contact and variant, each contact's description, and the claims' verdicts per contact."""

    bands: dict  # contact -> variant -> BandStatistics
    contacts: dict  # contact -> its description (with its dimensions)
    claims: list = field(default_factory=list)  # {"id", "claim", contact: {"value", "verdict"}, ...}
    notes: list = field(default_factory=list)  # where the road model stops
    cam_gain: dict = field(default_factory=dict)  # n, the nonlinear cam's gain estimate, its fit, the tandem's gain
    lengths: dict = field(default_factory=dict)  # length label -> contact -> variant -> BandStatistics
    length_models: dict = field(default_factory=dict)  # length label -> "10.8 cm (MF-Tyre 6.1)"

    def held(self, contact: str) -> list[str]:
        """The claims whose verdict with ``contact`` is the point contact's."""
        return [c["id"] for c in self.claims if c[contact]["verdict"] == c["none"]["verdict"]]

    def to_dict(self) -> dict:
        return {
            "contacts": self.contacts,
            "bands": {c: {v: s.to_dict() for v, s in per.items()} for c, per in self.bands.items()},
            "claims": self.claims,
            "notes": self.notes,
            "lengths": {
                label: {c: {v: s.to_dict() for v, s in per.items()} for c, per in by_contact.items()}
                for label, by_contact in self.lengths.items()
            },
            "length_models": self.length_models,
        }  # the cam gain's arrays (thousands of points) stay with the figure


def run_road_felt(variants: dict[str, Case], names=("P-HFM-RB", "A-HFM-RB-AD1")) -> RoadFeltResult:
    """Each of ``names`` at every contact (its exact method), and the continuous-loop claims per contact."""
    import warnings

    from ..errors import RoadModelWarning
    from .reproduction import Choices, continuous_evidence
    from .reproduction.verdict import judge_continuous

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)  # said once, in the section (notes)
        bands = {c: {n: variants[n].with_value("road.enveloping", c).bands() for n in names} for c in CONTACTS}
        evidence = {c: continuous_evidence(Choices(enveloping=c)) for c in CONTACTS}
        lengths, models = {}, {}
        for length in LENGTHS:
            label = length if isinstance(length, str) else f"{length * 1e3:g} mm"
            at = {n: variants[n].with_value("tire.contact_length", length) for n in names}
            lengths[label] = {
                c: {n: at[n].with_value("road.enveloping", c).bands() for n in names} for c in CONTACTS[1:]
            }
            cam = at[names[0]].with_value("road.enveloping", "tandem-cam").enveloping
            models[label] = f"{cam.contact_length_m * 100:.3g} cm ({cam.contact_model})"
    contacts = {c: variants[names[0]].with_value("road.enveloping", c).enveloping.describe() for c in CONTACTS}
    claims = judge_continuous(evidence)
    from ..road.enveloping import cam_gain_estimate

    cam = variants[names[0]].with_value("road.enveloping", "tandem-cam")
    roughness = cam.roughness
    n, estimate = cam_gain_estimate(cam.enveloping, roughness.gd_n0, roughness.n_min)
    envelope = roughness.envelope
    fitted = 1.0 / (1.0 + (n / envelope.cam_corner) ** envelope.cam_slope)
    gain = {"n": n, "estimate": estimate, "fitted": fitted, "tandem": envelope.gain2(n)}
    return RoadFeltResult(bands, contacts, claims, variants[names[0]].road_model_notes(), gain, lengths, models)
