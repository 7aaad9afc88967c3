"""The study's section "The whole car": the seat against the quarter car, the coherence models, the wheelbase
filter, the ECS on the car, with and without preview (:mod:`quartercar.studies.whole_car`)."""

from __future__ import annotations

from .document import Document

__all__ = ["add_whole_car", "whole_car_sentence", "preview_sentence"]

_BANDS = ("0-20", "20-50", "50-500")


def whole_car_sentence(result) -> str:
    """What the car changes in words: the seat against the quarter car's body in 50-500 Hz, and the ECS there."""
    passive, lqr = result.seat["passive"], result.seat["LQR"]
    quarter = passive["quarter car"]["50-500"]
    ratio = passive["car"]["50-500"] / quarter
    coherent = result.coherence["coherent"]["seat_acc"]["50-500"] / quarter
    change = 100.0 * (lqr["car"]["50-500"] / passive["car"]["50-500"] - 1.0)
    corner = 100.0 * (lqr["quarter car"]["50-500"] / passive["quarter car"]["50-500"] - 1.0)
    return (
        f"On the car the seat's 50-500 Hz acceleration is {ratio:.2f} times the quarter car's body acceleration; "
        f"with coherent tracks {coherent:.2f} times (left and right alike: the wheelbase's delay, the seat's place "
        f"and the body's pitch then make the difference). The LQR with its actuator changes it by {change:+.1f} % "
        f"against the passive car ({corner:+.1f} % on the quarter car)."
    )


def add_whole_car(doc: Document, result) -> None:
    """Section: the seat per band on the car and the quarter car, the coherence models, the wheelbase filter, the
    ECS on the car, and the spectra."""
    import matplotlib.pyplot as plt
    import pandas as pd

    doc.section("The whole car")
    doc.paragraph(
        f"The study's passive HFM-RB and its LQR with the first-order actuator on the whole car ({result.car}): the "
        "body heaves, pitches and rolls on four corners, the two tracks are partly coherent (isotropic by default), "
        "the rear wheels follow the front a wheelbase later; each exactly (the passive car's continuous loop, the "
        "LQR's digital loop at 1 kHz in the car's harmonic form). The car's body is the built-in c-class-car's; "
        "your own car is a car file (quartercar parameters show c-class-car --format toml)."
    )
    rows = {}
    for label, values in result.seat.items():
        for where, per_band in values.items():
            what = "body_acc" if where == "quarter car" else "seat_acc"
            rows[f"{label}, {where} ({what})"] = {f"{band} Hz [m/s^2]": per_band[band] for band in _BANDS}
    doc.table(pd.DataFrame(rows).T, "whole_car_seat.csv")
    doc.paragraph(whole_car_sentence(result))

    doc.heading("The tracks' coherence (the passive car)")
    coherence = {
        model: {
            **{f"seat_acc {band} [m/s^2]": v["seat_acc"][band] for band in _BANDS},
            "fl_tire_load 0-20 [N]": v["fl_tire_load"]["0-20"],
        }
        for model, v in result.coherence.items()
    }
    doc.table(pd.DataFrame(coherence).T, "whole_car_coherence.csv")
    doc.paragraph(
        "Coherent tracks make the road heave and pitch the body only; independent tracks add roll at every "
        "wavelength; the isotropic model (the default) and Ammon's lie between, coherent at long wavelengths."
    )

    wb = result.wheelbase
    nulls = ", ".join(f"{f:.2f}" for f in wb["nulls_hz"][:5])
    doc.heading("The wheelbase filter")
    doc.paragraph(
        f"At {wb['speed_mps']:g} m/s the rear wheels meet the front wheels' road {wb['delay_s'] * 1e3:.0f} ms later "
        f"(wheelbase {wb['wheelbase_m']:g} m). The rear input then cancels the front's in heave at the odd "
        f"multiples of v / (2 L), and in pitch at its even multiples: the nulls k v / (2 L) lie at {nulls}, ... Hz, "
        f"{wb['nulls_hz'][0]:.2f} Hz apart ({int(30 // wb['nulls_hz'][0]) - int(20 // wb['nulls_hz'][0])} of them "
        "between 20 and 30 Hz)."
    )

    doc.heading("The ECS on the car")
    ecs = {}
    for label, table in result.ecs.items():
        bands = table["bands"]
        ecs[label] = {
            **{f"seat_acc {band} [m/s^2]": bands[band]["seat_acc"] for band in _BANDS},
            "fl_tire_load 0-20 [N]": bands["0-20"]["fl_tire_load"],
            "force_rms [N]": table["force_rms"],
        }
    doc.table(pd.DataFrame(ecs).T, "whole_car_ecs.csv")
    if result.preview:
        _add_preview(doc, result.preview)

    f = result.spectra.get("frequency_hz")
    if f is not None:
        fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
        for (name, psd), style in zip(
            ((k, v) for k, v in result.spectra.items() if k != "frequency_hz"), ("-", "--", "-", "--")
        ):
            ax.loglog(f, psd, style, lw=1.0, label=name)
        for a, b in ((20, 50), (50, 500)):
            ax.axvspan(a, b, color="0.9", zorder=0)
        ax.set(xlabel="frequency [Hz]", ylabel="PSD [(m/s^2)^2/Hz]", xlim=(1, 500))
        ax.set_title("The seat on the car against the quarter car's body", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        doc.figure(fig, "whole_car_seat", "The seat's acceleration on the car and the quarter car's body acceleration")
        plt.close(fig)


def _add_preview(doc: Document, preview: dict) -> None:
    """The ECS with and without wheelbase preview, and what preview buys at the rear and at the seat."""
    import pandas as pd

    doc.heading("The ECS with and without wheelbase preview")
    rows = {
        label: {
            **{f"rl_body_acc {band} [m/s^2]": v["rl_body_acc"][band] for band in _BANDS},
            **{f"seat_acc {band} [m/s^2]": v["seat_acc"][band] for band in _BANDS},
            "force_rms [N]": v["force_rms"],
        }
        for label, v in preview.items()
    }
    doc.table(pd.DataFrame(rows).T, "whole_car_preview.csv")
    doc.paragraph(preview_sentence(preview))


def preview_sentence(preview: dict) -> str:
    """What preview changes in 20-50 Hz at the rear and at the seat, ideal and estimated."""
    base = preview["without preview"]

    def change(label: str, where: str) -> float:
        return 100.0 * (preview[label][where]["20-50"] / base[where]["20-50"] - 1.0)

    return (
        "The same LQR (its weights, designed discrete at the control rate on the plant with its actuators) feeds the "
        "front road forward to the rear actuators, the wheelbase's time less the loop's delay ahead. In 20-50 Hz the "
        f"ideal front road changes the rear-left body's acceleration by {change('ideal preview', 'rl_body_acc'):+.0f} "
        f"% and the seat's by {change('ideal preview', 'seat_acc'):+.0f} %; estimated from the front corners' "
        f"sensors with their noise, by {change('estimated preview', 'rl_body_acc'):+.0f} % and "
        f"{change('estimated preview', 'seat_acc'):+.0f} %."
    )
