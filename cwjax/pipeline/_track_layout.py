"""A run on the user's own track: `TrackLayout`, the static description of a design track
(knots of curvature, cant and gradient, as `cwjax.track.from_segments` or
`cwjax.track.read_track_geometry_csv` build them) with twist faults at given places, and
the wind onset and grids of a run on it.

It plays the part `PaperLayout` plays for the paper study (`RunSpec.on_track`; the same
`RunTiming` rules: the car-body centre runs from `a + l` to `length − (a + l) −
end_margin`). The design track is static (one compile per track); the twist amplitude
stays an array leaf, `RunParams.twist_slope`, the signed slope of the first fault: the
others keep their ratio to it (`twist_pattern`), so scaling the leaf scales every fault and
`jax.grad` with respect to it is the sensitivity to the twist level of the whole layout.
"""

from __future__ import annotations

import dataclasses

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_nonnegative, check_range
from ..track import Track, TwistFaults
from ._layout import PaperLayout

__all__ = ["TrackLayout"]


def _paper_default(name: str):
    """The paper layout's default of field `name` (the grids are the same by default)."""
    return PaperLayout.__dataclass_fields__[name].default


def _floats(x) -> tuple[float, ...]:
    return tuple(float(v) for v in np.ravel(np.asarray(x, dtype=float)))


class TrackLayout(eqx.Module):
    """A design track with twist faults, the wind onset and the run's grids (static, SI).

    **Fields** (lengths [m], times [s])
    - `knots`, `curvature` [1/m], `cant` [m], `gradient` [m/m] (tuples of m values), `blend`,
      `gauge`, `contact_spacing`: the design track (`cwjax.track.Track`'s fields; signs as
      there: κ > 0 and cant > 0 for a left-hand curve). `length` is the last knot.
    - `twist_positions`, `twist_slopes` (signed 1/N), `twist_lengths`, `twist_dwells`,
      `twist_recoveries` (tuples of k values, increasing positions, not overlapping) and
      `twist_blend`: the twist faults (`cwjax.track.TwistFaults`); k may be 0.
    - `onset` (0), `onset_length` (50): the wind is faded in over `[onset, onset +
      onset_length]` (`cwjax.wind.WithOnset`); `onset = None`: no fade, the wind blows
      over the whole track from the start (a run that starts in equilibrium under the
      wind's loads, e.g. the characteristic-wind-curve study's, with `load_ramp = 0`).
    - `wind_spacing`, `wind_dt`, `max_frequency`, `loads_dt`, `stations`, `output_spacing`,
      `window`, `end_margin`: as `PaperLayout`'s fields, with its defaults.

    Build it from a `Track` with `TrackLayout.from_track(track, twists, ...)`.
    """

    knots: tuple[float, ...] = eqx.field(static=True)
    curvature: tuple[float, ...] = eqx.field(static=True)
    cant: tuple[float, ...] = eqx.field(static=True)
    gradient: tuple[float, ...] = eqx.field(static=True)
    blend: float = eqx.field(static=True, default=5.0)
    gauge: float = eqx.field(static=True, default=1.435)
    contact_spacing: float = eqx.field(static=True, default=1.5)
    twist_positions: tuple[float, ...] = eqx.field(static=True, default=())
    twist_slopes: tuple[float, ...] = eqx.field(static=True, default=())
    twist_lengths: tuple[float, ...] = eqx.field(static=True, default=())
    twist_dwells: tuple[float, ...] = eqx.field(static=True, default=())
    twist_recoveries: tuple[float, ...] = eqx.field(static=True, default=())
    twist_blend: float = eqx.field(static=True, default=_paper_default("twist_blend"))
    onset: float | None = eqx.field(static=True, default=0.0)
    onset_length: float = eqx.field(static=True, default=_paper_default("onset_length"))
    wind_spacing: float = eqx.field(static=True, default=_paper_default("wind_spacing"))
    wind_dt: float = eqx.field(static=True, default=_paper_default("wind_dt"))
    max_frequency: float = eqx.field(static=True, default=_paper_default("max_frequency"))
    loads_dt: float = eqx.field(static=True, default=_paper_default("loads_dt"))
    stations: int = eqx.field(static=True, default=_paper_default("stations"))
    output_spacing: float = eqx.field(static=True, default=_paper_default("output_spacing"))
    window: float = eqx.field(static=True, default=_paper_default("window"))
    end_margin: float = eqx.field(static=True, default=0.0)

    def __check_init__(self):
        m = len(self.knots)
        for name in ("curvature", "cant", "gradient"):
            if len(getattr(self, name)) != m:
                raise ValueError(
                    f"TrackLayout.{name} has {len(getattr(self, name))} values; allowed: one "
                    f"per knot ({m})"
                )
        # the design track's own checks (knot spacing against the blend, cant range, ...)
        self.track()
        k = len(self.twist_positions)
        for name in ("twist_slopes", "twist_lengths", "twist_dwells", "twist_recoveries"):
            if len(getattr(self, name)) != k:
                raise ValueError(
                    f"TrackLayout.{name} has {len(getattr(self, name))} values; allowed: one "
                    f"per twist fault ({k})"
                )
        if k:
            self.faults()  # TwistFaults' own checks (slope range, lengths ≥ blend)
            if self.twist_slopes[0] == 0.0:
                raise ValueError(
                    "TrackLayout.twist_slopes[0] = 0; allowed: a non-zero slope (the first "
                    "fault's slope is the run's twist_slope leaf, the others scale with it)"
                )
        ends = self.twist_ends
        for i in range(k):
            # the fault, ramp to recovery, on the track and after the previous one
            check_range(
                f"twist_positions[{i}] (a fault {ends[i] - self.twist_positions[i]:g} m long)",
                self.twist_positions[i],
                "m",
                low=0.0 if i == 0 else ends[i - 1],
                high=self.length - (ends[i] - self.twist_positions[i]),
            )
        if self.onset is not None:
            check_nonnegative("onset", self.onset, "m")
            check_range("onset_length", self.onset_length, "m", low=1.0, high=self.length)
        check_range("wind_spacing", self.wind_spacing, "m", low=1.0, high=self.length)
        check_nonnegative("end_margin", self.end_margin, "m")
        check_range("wind_dt", self.wind_dt, "s", low=1e-3, high=1.0 / (2 * self.max_frequency))
        check_range("loads_dt", self.loads_dt, "s", low=1e-4, high=0.1)
        check_range("output_spacing", self.output_spacing, "m", low=0.01, high=self.window)
        check_range("stations", self.stations, "", low=1, high=200)

    @classmethod
    def from_track(cls, track: Track, twists: TwistFaults | None = None, **fields) -> TrackLayout:
        """The layout of a concrete `track` (`cwjax.track.from_segments`,
        `read_track_geometry_csv`, `curve`, …; its own twist faults and irregularities are
        not taken: give `twists`, and irregularities to `cwjax.pipeline.run_on_loads`) with
        the twist faults `twists` (`cwjax.track.twist_faults`; none by default) and the
        other fields (`onset`, grids) as keywords."""
        if not isinstance(track, Track):
            raise TypeError(f"track is a {type(track).__name__}; allowed: cwjax.track.Track")
        design = {
            "knots": _floats(track.knots),
            "curvature": _floats(track.curvature),
            "cant": _floats(track.cant),
            "gradient": _floats(track.gradient),
            "blend": float(track.blend),
            "gauge": float(track.gauge),
            "contact_spacing": float(track.contact_spacing),
        }
        if twists is not None and np.shape(twists.position)[0] > 0:
            design |= {
                "twist_positions": _floats(twists.position),
                "twist_slopes": _floats(twists.slope),
                "twist_lengths": _floats(twists.length),
                "twist_dwells": _floats(twists.dwell),
                "twist_recoveries": _floats(twists.recovery),
                "twist_blend": float(twists.blend),
            }
        return cls(**design, **fields)

    @property
    def length(self) -> float:
        """Length [m] of the track (its last knot)."""
        return self.knots[-1]

    @property
    def twist_ends(self) -> tuple[float, ...]:
        """Where each fault's cross-level is back to zero [m] (start + ramp + dwell +
        recovery)."""
        return tuple(
            p + a + b + c
            for p, a, b, c in zip(
                self.twist_positions,
                self.twist_lengths,
                self.twist_dwells,
                self.twist_recoveries,
                strict=True,
            )
        )

    @property
    def twist_slope(self) -> float:
        """The first fault's signed slope [m/m] (`RunParams.twist_slope` of the design; 0
        without faults)."""
        return self.twist_slopes[0] if self.twist_slopes else 0.0

    @property
    def twist_pattern(self) -> tuple[float, ...]:
        """Each fault's slope over the first's: the multipliers of `RunParams.twist_slope`."""
        return tuple(s / self.twist_slopes[0] for s in self.twist_slopes)

    def track(self) -> Track:
        """The design `Track` (no twist faults, no irregularities)."""
        return Track(
            knots=np.asarray(self.knots),
            curvature=np.asarray(self.curvature),
            cant=np.asarray(self.cant),
            gradient=np.asarray(self.gradient),
            length=self.length,
            blend=self.blend,
            gauge=self.gauge,
            contact_spacing=self.contact_spacing,
        )

    def faults(self, twist_slope=None) -> TwistFaults:
        """The `TwistFaults` with the first slope `twist_slope` [m/m] (an array leaf; the
        layout's own by default) and the others in `twist_pattern`."""
        if not self.twist_positions:
            return TwistFaults.empty()
        slope = self.twist_slope if twist_slope is None else twist_slope
        slope = jnp.asarray(slope, dtype=float)
        return TwistFaults(
            position=np.asarray(self.twist_positions),
            slope=jnp.stack([r * slope for r in self.twist_pattern]),
            length=np.asarray(self.twist_lengths),
            dwell=np.asarray(self.twist_dwells),
            recovery=np.asarray(self.twist_recoveries),
            blend=self.twist_blend,
        )

    def attrs(self) -> dict:
        """The layout as `{"layout_<field>": value}` for output attrs (tuples as lists, no
        onset as the string `"none"`: NetCDF attributes have no null)."""

        def value(v):
            return list(v) if isinstance(v, tuple) else "none" if v is None else v

        return {f"layout_{f.name}": value(getattr(self, f.name)) for f in dataclasses.fields(self)}
