"""Three turbulence components: spectra of u (along the mean wind), v (lateral), w (vertical).

Two models:

- **Kaimal et al. (1972)** (`cwjax.wind.Kaimal(z, z0, component)`, forms in `_spectra`):
  the paper's u form and the Kaimal v, w forms at the same z, z0; Davenport coherence.
- **IEC 61400-1 ed. 3, Annex B (Table B.1)** Kaimal model:
  `S_k(n) = 4 σ_k² (L_k/U) / (1 + 6 n L_k/U)^(5/3)`, `σ_v = 0.8 σ_u`, `σ_w = 0.5 σ_u`,
  `L_u = 8.1 Λ₁`, `L_v = 2.7 Λ₁`, `L_w = 0.66 Λ₁`, `Λ₁ = 0.7 min(z, 60 m)`; each
  integrates to `σ_k²` exactly. Coherence (B.13) `exp(−12 sqrt((nΔ/U)² + (0.12Δ/L_c)²))`,
  `L_c = 8.1 Λ₁`, which the standard gives for u; v and w take the same form with their own
  length scale `L_v`, `L_w` in place of `L_c` (our choice, documented in docs/wind.md).

The components are simulated as independent fields (no u–w cross-spectrum).
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp

from .._checks import check_positive
from .._types import Array, Float
from ._coherence import AbstractCoherence, Davenport, IECCoherence
from ._spectra import AbstractSpectrum, Kaimal, check_component

IEC_STD_RATIO = {"u": 1.0, "v": 0.8, "w": 0.5}
IEC_LENGTH_RATIO = {"u": 8.1, "v": 2.7, "w": 0.66}  # L_k / Λ₁


class IECKaimal(AbstractSpectrum):
    """IEC 61400-1 ed. 3 Kaimal model (module docstring), one component.

    **Fields**: `height` z [m] > 0 (hub height; `Λ₁ = 0.7 min(z, 60 m)`);
    `turbulence_intensity` I = σ_u / U [-] > 0; `component` 'u' (default), 'v' or 'w'
    (static). `σ_k = (1, 0.8, 0.5) I U`, `L_k = (8.1, 2.7, 0.66) Λ₁`.
    """

    height: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=3.0)
    turbulence_intensity: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=0.1225)
    component: str = eqx.field(static=True, default="u")

    def __check_init__(self):
        check_positive("height", self.height, "m")
        check_positive("turbulence_intensity", self.turbulence_intensity, "")
        check_component(self.component)

    @property
    def length_scale(self) -> Float[Array, ""]:
        """`L_k` [m] of this component."""
        return IEC_LENGTH_RATIO[self.component] * 0.7 * jnp.minimum(self.height, 60.0)

    def std(self, mean_speed) -> Float[Array, ""]:
        """`σ_k` [m/s] of this component."""
        return IEC_STD_RATIO[self.component] * self.turbulence_intensity * jnp.asarray(mean_speed)

    def __call__(self, frequency, mean_speed):
        scale = self.length_scale / mean_speed
        n = jnp.asarray(frequency)
        return 4.0 * self.std(mean_speed) ** 2 * scale / (1.0 + 6.0 * n * scale) ** (5.0 / 3.0)

    def variance(self, mean_speed):
        """`σ_k²` [m²/s²] (exact integral)."""
        return self.std(mean_speed) ** 2

    def coherence(self) -> IECCoherence:
        """B.13 with `L_c = 8.1 Λ₁` for u; `L_v`, `L_w` for v, w (module docstring)."""
        return IECCoherence(coherence_scale=self.length_scale)


def component_spectrum(spectrum: AbstractSpectrum, component: str) -> AbstractSpectrum:
    """The spectrum of `component` ('u', 'v', 'w') in the model `spectrum` describes.

    `Kaimal` and `IECKaimal` → the same model for that component; any other spectrum
    describes u only (`ValueError` for v, w).
    """
    check_component(component)
    if isinstance(spectrum, IECKaimal):
        return IECKaimal(spectrum.height, spectrum.turbulence_intensity, component)
    if isinstance(spectrum, Kaimal):
        return Kaimal(spectrum.height, spectrum.roughness, component)
    if component == "u":
        return spectrum
    raise ValueError(
        f"spectrum {type(spectrum).__name__} describes u only; for components='uvw' pass "
        "Kaimal (the default) or IECKaimal"
    )


def component_coherence(spectrum: AbstractSpectrum, decay) -> AbstractCoherence:
    """Default coherence of a component spectrum: its model's (IECKaimal), else
    Davenport with `decay` Cz [-]."""
    if isinstance(spectrum, IECKaimal):
        return spectrum.coherence()
    return Davenport(decay)
