"""What the ear in the car found, per seat: levels, paths, reference sets and their bounds (``docs/model.md``, "The
ear in the car"). :func:`quartercar.studies.car_interior_noise` makes it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..acoustics.levels import level_db
from .noise_levels import OVERALL_HZ, band_levels, band_metrics

__all__ = ["CarInteriorNoise"]

#: The keys of a seat's band row that the car's JSON keeps for each band (beside the rest of the row).
_SEAT_KEYS = ("LA_dBA", "rnc_dBA", "rnc_causal_dBA")


@dataclass
class CarInteriorNoise:
    """The sound at the car's seats, and what RNC attains there.

    Attributes
    ----------
    seats : dict
        Per seat: ``bands`` (per band and ``"0-500"``: ``LZ_dB``, ``LA_dBA``, ``residual_LA_dBA``, ``rnc_dBA``,
        ``rnc_causal_dBA`` at the case's latency, ...), ``third_octaves``, ``latency_table`` (overall, per latency
        of ``CAR_LATENCIES_MS``, 0, 2 and 5 ms), ``contributions`` (mount -> band -> the path's
        partial contribution [dB(A)]), ``paths`` (per band the coherent and incoherent sums [dB(A)], their
        difference and the mounts' ranking), ``contributions_third_octaves``, ``references`` (the bands' set) and
        ``ecs`` (the ECS's sensors as the set: per band ``rnc_dBA`` and ``rnc_causal_dBA``).
    selection : dict
        Per seat, the best set of each size: ``[{n, references, rnc_dBA, rnc_causal_dBA, rnc_causal_by_latency,
        selection_score_dBA}]`` (the last: the non-causal reduction the choice was made on, summed over the causal
        grid's bins up to 500 Hz).
    causal : dict
        The canceller's rate, the latencies, the grid, each set's spectral factor and its error, and ``note``.
    settings : dict
        Case, method, candidates and their noise, the ECS's sensors, the NTF, how the sets were chosen.
    spectra : dict or None
        The exact methods' spectra on 1-500 Hz: ``frequency_hz``, per seat ``pressure`` and ``residual``
        [Pa^2/Hz], ``coherence``, and ``paths`` ``(F, seats, mounts)``.
    """

    seats: dict
    selection: dict
    causal: dict
    settings: dict = field(default_factory=dict)
    spectra: dict | None = None

    @property
    def first_seat(self) -> str:
        return next(iter(self.seats))

    @property
    def bands(self) -> dict:
        """The first seat's band table (the corner's ``InteriorNoise.bands`` form)."""
        return self.seats[self.first_seat]["bands"]

    @property
    def third_octaves(self) -> list:
        """The first seat's 1/3-octave levels."""
        return self.seats[self.first_seat]["third_octaves"]

    def metrics(self) -> dict[str, float]:
        """The first seat's :data:`~quartercar.metrics.NOISE_METRICS` (a sweep's columns)."""
        return band_metrics(self.bands)

    def to_dict(self) -> dict:
        """Plain JSON: ``seats -> <seat> -> {bands, third_octaves, latency_table, contributions, paths, ecs, ...}``,
        ``selection -> <seat> -> [...]``, ``causal``, ``settings`` and the units."""
        return {
            "units": {"LA_dBA": "dB(A)", "LZ_dB": "dB re 20 uPa", "rnc_dBA": "dB", "contributions": "dB(A)"},
            "seats": self.seats,
            "selection": self.selection,
            "causal": self.causal,
            "settings": self.settings,
        }

    def _repr_html_(self) -> str:
        import pandas as pd

        from .._html import frame_html

        rows = {seat: {k: v["bands"]["0-500"][k] for k in _SEAT_KEYS} for seat, v in self.seats.items()}
        frame = pd.DataFrame(rows).T
        frame.index.name = "seat (0-500 Hz)"
        return frame_html(frame, f"in the car: {self.settings['case']} ({self.settings['method']})")

    def spectrum_frame(self):
        """The exact methods' spectra as a :class:`pandas.DataFrame` indexed by ``frequency_hz``: per seat the
        pressure and the residual of its bands' set [Pa^2/Hz] and their multiple coherence (None in time)."""
        import pandas as pd

        if self.spectra is None:
            return None
        columns = {}
        for s, seat in enumerate(self.seats):
            columns[f"{seat} pressure_psd_pa2_per_hz"] = self.spectra["pressure"][:, s]
            columns[f"{seat} residual_psd_pa2_per_hz"] = self.spectra["residual"][:, s]
            columns[f"{seat} coherence"] = self.spectra["coherence"][:, s]
        return pd.DataFrame(columns, index=pd.Index(self.spectra["frequency_hz"], name="frequency_hz"))

    def third_octave_frame(self):
        """Per seat and 1/3-octave: the levels, both bounds and each mount's contribution [dB(A)]."""
        import pandas as pd

        rows = []
        for seat, data in self.seats.items():
            for row, paths in zip(data["third_octaves"], data["contributions_third_octaves"]):
                rows.append({"seat": seat, **row, **{f"{m} [dB(A)]": v for m, v in paths.items() if m != "nominal_hz"}})
        return pd.DataFrame(rows).set_index(["seat", "nominal_hz"])

    @classmethod
    def from_power(
        cls,
        power,
        cuts,
        layout,
        transfer,
        references,
        chosen,
        grid_scores,
        ecs_set,
        excess,
        factors,
        latencies_ms,
        latency_ms,
        edges,
        thirds,
        settings,
        spectra,
    ) -> CarInteriorNoise:
        """Gather the band integrals ``power`` (pieces between ``cuts``, the columns of ``layout``) and the causal
        excess per ``(set, seat)`` into the tables."""
        excess_pieces = {key: value.pieces(cuts) for key, value in excess.items()}

        def over(values: np.ndarray, f1: float, f2: float) -> np.ndarray:
            return values[np.searchsorted(cuts, round(f1, 6)) : np.searchsorted(cuts, round(f2, 6))].sum(axis=0)

        def levels(seat: str, s: int, k: int, f1: float, f2: float, row: int = 0) -> dict:
            """The band's levels with the seat's ``k``-th set (its causal bound at latency ``row``)."""
            column = [layout.index(seat, w, k) for w in ("p", "pa", "res", "resa")]
            p, pa, r, ra = (float(v) for v in over(power[:, column], f1, f2))
            key = (layout.sets_of[seat][k], s)
            causal = None if key not in excess_pieces else over(excess_pieces[key][row], f1, f2)
            return band_levels(np.array([p, pa, r, ra]), transfer.coverage(f1, f2), causal)

        def names(chosen_set: tuple) -> list[str]:
            return [references[i] for i in chosen_set]

        seats: dict = {}
        selection: dict = {}
        for s, seat in enumerate(transfer.seats):
            sets = layout.sets_of[seat]
            band_set = sets.index(chosen[seat][-1])
            bands = {name: levels(seat, s, band_set, *edge) for name, edge in edges.items()}
            third_rows = [
                {
                    "nominal_hz": t.nominal,
                    "lower_hz": t.lower,
                    "upper_hz": t.upper,
                    **levels(seat, s, band_set, t.lower, t.upper),
                }
                for t in thirds
            ]

            def path_level(m: int, f1: float, f2: float, seat=seat) -> float:
                return level_db(float(over(power[:, layout.index(seat, "patha", m)], f1, f2)))

            contributions = {
                mount: {name: path_level(m, *edge) for name, edge in edges.items()}
                for m, mount in enumerate(transfer.mounts)
            }
            paths = {}
            for name, edge in edges.items():
                coherent = level_db(float(over(power[:, layout.index(seat, "pa")], *edge)))
                incoherent = level_db(float(over(power[:, layout.index(seat, "inca")], *edge)))
                ranking = sorted(transfer.mounts, key=lambda mount: -contributions[mount][name])
                paths[name] = {
                    "coherent_LA_dBA": coherent,
                    "incoherent_LA_dBA": incoherent,
                    "cross_terms_dB": coherent - incoherent,
                    "ranking": ranking,
                }
            rows = [levels(seat, s, band_set, *OVERALL_HZ, row) for row in range(1, len(latencies_ms) + 1)]
            seats[seat] = {
                "references": names(chosen[seat][-1]),
                "bands": bands,
                "third_octaves": third_rows,
                "latency_table": [
                    {"latency_ms": ms, "rnc_dBA": row["rnc_dBA"], "rnc_causal_dBA": row.get("rnc_causal_dBA", math.nan)}
                    for ms, row in zip(latencies_ms, rows)
                ],
                "contributions": contributions,
                "contributions_third_octaves": [
                    {
                        "nominal_hz": t.nominal,
                        **{mount: path_level(m, t.lower, t.upper) for m, mount in enumerate(transfer.mounts)},
                    }
                    for t in thirds
                ],
                "paths": paths,
            }
            if ecs_set:
                k = sets.index(ecs_set)
                seats[seat]["ecs"] = {
                    "references": names(ecs_set),
                    **{name: _bounds(levels(seat, s, k, *edge)) for name, edge in edges.items()},
                }
            selection[seat] = []
            for chosen_set, grid_score in zip(chosen[seat], grid_scores[seat]):
                k = sets.index(chosen_set)
                overall = levels(seat, s, k, *OVERALL_HZ)
                selection[seat].append(
                    {
                        "n": len(chosen_set),
                        "references": names(chosen_set),
                        **_bounds(overall),
                        "selection_score_dBA": grid_score,
                        "rnc_causal_by_latency": {
                            f"{ms:g} ms": levels(seat, s, k, *OVERALL_HZ, row).get("rnc_causal_dBA", math.nan)
                            for row, ms in enumerate(latencies_ms, start=1)
                        },
                    }
                )
        rate = settings.pop("rate_hz")
        causal = {
            "rate_hz": rate,
            "latency_ms": latency_ms,
            "latencies_ms": list(latencies_ms),
            "note": settings.pop("causal_note"),
            "factors": {
                ",".join(names(chosen_set)): {
                    "method": f.method,
                    "error": f.error,
                    "iterations": f.iterations,
                    "circle_s": 2 * (f.psi.shape[0] - 1) / rate,  # the grid's points at the canceller's rate
                    "settled": settled,
                }
                for chosen_set, (_, f, settled) in factors.items()
            },
        }
        return cls(seats, selection, causal, settings, spectra)


def _bounds(row: dict) -> dict:
    return {"rnc_dBA": row["rnc_dBA"], "rnc_causal_dBA": row.get("rnc_causal_dBA", math.nan)}
