"""Write a :class:`~quartercar.studies.StudyResult` as ``report.html`` / ``report.md``, a CSV per
table, ``study.json`` with everything, and every figure as PNG and SVG."""

from __future__ import annotations

import time
from pathlib import Path

from ..model.outputs import metric_unit
from ..studies.published import ACTIVE, PASSIVE, StudyResult
from .control_rate import add_control_rate
from .document import Document
from .findings import key_findings
from .noise import add_noise
from .output import OutputDirectory
from .pareto import add_pareto
from .road_felt import add_road_felt
from .switching import add_switching
from .tire_ring import add_tire_ring
from .whole_car import add_whole_car

__all__ = ["write_study"]


def _with_units(frame):
    """The frame with a unit column after the indicator (dX and C are dimensionless and in %)."""
    frame = frame.copy()
    frame.insert(0, "unit", [metric_unit(i) for i in frame.index])
    return frame


def _differs_from_published(result) -> str:
    """How the study's settings differ from the published ones the claims are judged at ("" when they do not)."""
    from ..studies.reproduction import published_case

    s, published = result.settings, published_case()
    road, theirs = s.road, published.road
    checks = {
        f"parameters '{result.parameters.name}'": result.parameters.name != published.parameters.name,
        f"road {s.roughness.label} at {road.speed_mps:g} m/s, n_min {road.n_min:g}": (
            road.road_class,
            road.gd_n0,
            road.speed_mps,
            road.n_min,
        )
        != (theirs.road_class, theirs.gd_n0, theirs.speed_mps, theirs.n_min),
        f"control rate {s.control_rate_hz:g} Hz": s.control_rate_hz != published.loop.control_rate_hz,
        f"LQR weights {list(s.weights.as_tuple())}": s.weights.as_tuple() != tuple(published.controller.weights),  # type: ignore[attr-defined]
        f"actuator bandwidth {s.actuator_bandwidth_rad_s:g} rad/s": s.actuator_bandwidth_rad_s
        != published.actuator.bandwidth_rad_s,
    }
    return ", ".join(text for text, differs in checks.items() if differs)


def write_study(
    result: StudyResult,
    out: str | Path,
    overwrite: bool | str = False,
    command: str = "",
    validation_link: str | None = None,
    started: float | None = None,
    figures=("png",),
) -> Path:
    """Write the study; returns the path of ``report.html``.

    ``started``: the :func:`time.perf_counter` value when the command started, to report its wall time.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..model.parameter_files import save_parameters
    from ..plotting import bode_plot, psd_band_panels, radar_chart, time_history_plot

    out_dir = OutputDirectory(out, overwrite=overwrite, command=command)
    s = result.settings
    doc = Document(out_dir, f"Full-band quarter-vehicle study: {result.parameters.name}", figures)

    doc.section("Key findings")
    doc.bullets([finding.text for finding in key_findings(result)])

    doc.section("Complex modal analysis")
    doc.table(
        pd.concat([m.to_frame() for m in result.modal.values()], ignore_index=True).set_index(["model", "kind"]),
        "modal.csv",
    )
    doc.paragraph(
        "Deviation of the body and wheel modes (damped frequency) of HFM-RT and HFM-RB from the LFM "
        "(published claim: below 3 %):"
    )
    doc.table(
        pd.DataFrame(
            [
                {"model": model, "mode": label, **values}
                for model, dev in result.modal_deviation.items()
                for label, values in dev.items()
            ]
        ).set_index(["model", "mode"]),
        "modal_deviation.csv",
    )

    doc.section("Frequency response")
    for stem, responses, title in (
        ("bode_passive", result.bode, "passive models"),
        ("bode_active", result.bode_active, "LQR, continuous loop"),
    ):
        fig, axes = plt.subplots(
            2, 1, sharex=True, figsize=(8, 6), constrained_layout=True, gridspec_kw={"height_ratios": [2, 1]}
        )
        bode_plot(responses, "body_acc", axes=axes, title=f"Body acceleration per road velocity: {title}")
        doc.figure(fig, stem, f"Bode plot of body_acc / road velocity, {title} (continuous loop)")

    doc.section("LQR gains")
    doc.paragraph(
        f"Unified objective, weights rho = {list(s.weights.as_tuple())}; u = -K x with K in N/m on relative "
        "displacements and N s/m on velocities (empty: the model has no such state)."
    )
    doc.table(pd.concat([d.to_frame() for d in result.lqr.values()], axis=1), "lqr_gains.csv", digits=6)

    for key, names, exact, timed, title in (
        ("passive", PASSIVE, result.passive, result.passive_time, "Passive comparison"),
        ("active", ACTIVE, result.active, result.active_time, "Active (LQR) comparison"),
    ):
        doc.section(title)
        first, second, third = names[0], names[1], names[2]
        doc.paragraph(
            f"Band RMS values in the unit of each row. dX of a variant is its change from the variant before it, "
            f"relative to the first: dX {third} = (X_{third} - X_{second}) / X_{first}, so dX = -0.038 means that "
            f"step lowers X by 3.8 % of the {first} value. C is that step's share of all the steps' changes, "
            "C_i = dX_i / sum_j |dX_j| x 100 % (signed)."
        )
        if key == "passive":
            doc.heading("Exact (the continuous loop of the passive car)")
        else:
            doc.heading(
                f"Exact (the sampled-data loop at {s.control_rate_hz:g} Hz as it runs: time-averaged spectra of the "
                "lifted loop, no simulation)"
            )
        doc.table(_with_units(exact.to_frame()), f"bands_{key}_exact.csv")
        fig = plt.figure(figsize=(6.5, 6), constrained_layout=True)
        radar_chart(exact, ax=fig.add_subplot(projection="polar"), title=f"{title}, exact")
        doc.figure(fig, f"radar_{key}_exact", f"Radar chart, {title.lower()}, exact")
        if key == "active" and result.continuous:
            import pandas as pd

            doc.heading("The continuous counterpart (what a continuous-time design tool reports)")
            gap = {
                n: {
                    **result.continuous[n].indicators(),
                    "50-500 Hz body_acc: continuous / exact": result.continuous[n].value("50-500", "body_acc")
                    / result.exact[n].value("50-500", "body_acc"),
                }
                for n in names
            }
            doc.table(pd.DataFrame(gap), "bands_active_continuous.csv")
        if timed is not None:
            doc.heading(f"Time domain (sampled loop at {s.control_rate_hz:g} Hz, {s.duration_s:g} s, seed {s.seed})")
            doc.table(_with_units(timed.to_frame()), f"bands_{key}_time.csv")
            fig = plt.figure(figsize=(6.5, 6), constrained_layout=True)
            radar_chart(timed, ax=fig.add_subplot(projection="polar"), title=f"{title}, time domain")
            doc.figure(fig, f"radar_{key}_time", f"Radar chart, {title.lower()}, time domain")
            fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
            psd_band_panels(
                {n: result.spectra[n] for n in names},
                "body_acc",
                {n: result.exact_spectra[n] for n in names},
                axes=axes,
                title=f"Body acceleration PSD: {title}",
            )
            doc.figure(
                fig,
                f"psd_{key}",
                f"Body acceleration PSD per band, {title.lower()} (solid: simulation, dashed: exact)",
            )
        if key == "active":
            effort = {n: {"force_rms_exact_N": result.exact[n].force_rms} for n in names}
            for n in names:
                if n in result.time_domain:
                    t = result.time_domain[n]
                    effort[n].update(
                        {
                            "force_rms_time_N": t.force_rms,
                            "force_peak_N": t.extra["force_peak"],
                            "J_u_N2s": t.extra["J_u"],
                        }
                    )
            doc.heading("Control effort")
            doc.table(pd.DataFrame(effort).T, "control_effort.csv")
            if result.force_window:
                fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
                time_history_plot(result.force_window, "force", ax=ax, title="Actuator force, local window")
                doc.figure(fig, "force_history", "Actuator force over 0.1 s (held commands; AD1 through the lag)")

    if result.controllers:
        doc.section("LQR vs MPC vs passive on HFM-RB with actuator lag")
        doc.paragraph(
            "Time domain, same road; passive = P-HFM-RB, LQR = A-HFM-RB-AD1 (continuous design, emulated), "
            "MPC on the ZOH model with the actuator state."
        )
        rows = {
            name: {
                **stats.indicators(),
                "force_rms_N": stats.force_rms,
                "force_peak_N": stats.extra.get("force_peak", 0.0),
                "J_u_N2s": stats.extra.get("J_u", 0.0),
                **{k: v for k, v in stats.extra.items() if k.startswith("coherence ")},
            }
            for name, stats in result.controllers.items()
        }
        doc.paragraph(
            "coherence: the magnitude-squared coherence of wheel and body acceleration averaged over the band, "
            "what road-noise cancellation relies on (1 for a linear time-invariant path from the one road input; "
            "the sampled, held force lowers it). Welch, 1 s Hann segments; bias floor for independent signals "
            f"{next(iter(result.controllers.values())).extra.get('coherence_bias_floor', float('nan')):.3f}."
        )
        doc.table(pd.DataFrame(rows).T, "controllers_hfm_rb_ad1.csv")
        m = result.mpc_solves
        text = (
            f"MPC: horizon {s.mpc_horizon}, |u| <= {s.force_limit_n:g} N; {m['qp_solves']} QP solves and "
            f"{m['shortcut_periods']} periods whose unconstrained optimum met the bound (exact, no solve needed); "
            f"{m['failures']} solver failures."
        )
        if m.get("solver") == "compiled active set":
            text += (
                f" The loop, QPs included, ran compiled in {m['loop_time_s']:.2f} s (compiled active-set solver, "
                f"{m['iterations_mean']:.1f} iterations per QP on average)."
            )
        elif m["qp_solves"]:
            text += (
                f" Solve time p50 {m['solve_time_p50_s'] * 1e6:.0f} us, p99 {m['solve_time_p99_s'] * 1e6:.0f} us,"
                f" max {m['solve_time_max_s'] * 1e6:.0f} us against the {m['control_period_s'] * 1e3:g} ms period."
            )
        doc.paragraph(text)

    if result.road_felt is not None:
        add_road_felt(doc, result.road_felt)
    if result.tire_ring is not None:
        add_tire_ring(doc, result.tire_ring)
    if result.whole_car is not None:
        add_whole_car(doc, result.whole_car)
    if result.at_the_ear:
        add_noise(doc, result.at_the_ear, "at_the_ear")

    if result.control_rate is not None:
        add_control_rate(doc, result.control_rate)

    if result.pareto is not None:
        add_pareto(doc, result.pareto)

    if result.switching is not None:
        add_switching(doc, result.switching)

    if result.drivers:
        doc.section("What drives each band")
        doc.paragraph(
            "The three largest elasticities d ln X / d ln p of each band's body acceleration (HFM-RB, exact, each "
            "parameter alone, the active variant's LQR redesigned for each vehicle): +1 means X rises 1 % per 1 % "
            "of p. "
            "'quartercar sensitivity' gives every metric and parameter, and Sobol indices."
        )
        import pandas as pd

        drivers: dict[tuple[str, str], dict] = {}
        for name, s_result in result.drivers.items():
            for band in ("0-20", "20-50", "50-500"):
                drivers[(name, f"body_acc {band}")] = {
                    f"{i + 1}": f"{p} {v:+.2f}" for i, (p, v) in enumerate(s_result.largest(f"body_acc {band}"))
                }
        table = pd.DataFrame(drivers).T
        table.index.names = ["variant", "metric"]
        doc.table(table, "drivers.csv")

    if result.reproduction is not None:
        doc.section("Reproduction")
        differs = _differs_from_published(result)
        doc.paragraph(
            "Every published claim under the published settings, with the verdicts of 'quartercar reproduce' (the "
            f"same claims and rules, its records of {result.reproduction.settings['duration_s']:g} s; it adds the "
            "sensitivity of every claim that is not reproduced). "
            + (
                f"This study's own settings differ from the published ones ({differs}): the claims are about the "
                "published vehicle and settings, so they are judged there, not on this study's numbers."
                if differs
                else "This study runs the published settings."
            )
        )
        doc.table(result.reproduction.frame(), "reproduction.csv")

    if validation_link:
        doc.section("Validation against measurements")
        doc.paragraph(f"See {validation_link}.")

    doc.section("Settings and provenance")
    provenance = result.parameters.provenance
    doc.key_values(
        {
            **{k: v for k, v in s.to_dict().items() if k != "road"},
            **{f"road {k}": v for k, v in s.roughness.to_dict().items()},
            "parameter set": result.parameters.name,
            "source": provenance.source,
            "assumed values": ", ".join(provenance.assumed) or "none",
            "notes": provenance.notes,
            **result.environment,
            "command": command,
        }
    )
    save_parameters(result.parameters, out_dir.file("parameters.toml"), overwrite=True)
    out_dir.write_json("study.json", result.to_dict())
    took = (
        f"the command took {time.perf_counter() - started:.1f} s (wall time, figures included)"
        if started
        else (f"computed in {result.runtime_s:.1f} s")
    )
    report = doc.write(
        f"Road: {s.roughness.label} at {s.roughness.speed_mps:g} m/s (G_d(n0) = {s.roughness.gd_n0:.4g} m^3, "
        f"n_min = {s.roughness.n_min:g} cycles/m); {took}. The settings section lists everything needed to "
        "repeat the run."
    )
    out_dir.finish()
    return out_dir.path / report.name
