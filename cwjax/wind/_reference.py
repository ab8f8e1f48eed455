"""Plain NumPy/SciPy reference of the Kaimal–Davenport Deodatis field (tests, benchmarks).

Written independently of the JAX code path (its own spectrum, coherence and Cholesky), so
tests can compare the two and `benchmarks/wind_field.py` can time a NumPy baseline. Not
part of the public API.
"""

from __future__ import annotations

import numpy as np


def kaimal_np(n, mean_speed, height=3.0, roughness=0.001):
    """Kaimal `S(n)` [m²/s²/Hz] from `n S / u*² = 200 f / (1 + 50 f)^(5/3)` (NumPy)."""
    n = np.asarray(n, float)
    u_star = 0.4 * mean_speed / np.log(height / roughness)
    f = n * height / mean_speed
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(n > 0, u_star**2 * 200.0 * f / (1.0 + 50.0 * f) ** (5.0 / 3.0) / n, 0.0)
    return np.where(n > 0, s, 200.0 * height / mean_speed * u_star**2)


def kaimal_v_np(n, mean_speed, height=3.0, roughness=0.001):
    """Kaimal lateral `S_v(n)` from `n S_v / u*² = 17 f / (1 + 9.5 f)^(5/3)` (NumPy)."""
    u_star = 0.4 * mean_speed / np.log(height / roughness)
    f = np.asarray(n, float) * height / mean_speed
    return 17.0 * u_star**2 * (height / mean_speed) * (1.0 + 9.5 * f) ** (-5.0 / 3.0)


def kaimal_w_np(n, mean_speed, height=3.0, roughness=0.001):
    """Kaimal vertical `S_w(n)` from `n S_w / u*² = 2 f / (1 + 5.3 f^(5/3))` (NumPy)."""
    u_star = 0.4 * mean_speed / np.log(height / roughness)
    f = np.asarray(n, float) * height / mean_speed
    return 2.0 * u_star**2 * (height / mean_speed) / (1.0 + 5.3 * f ** (5.0 / 3.0))


def iec_kaimal_np(n, mean_speed, height, intensity, component):
    """IEC 61400-1 ed. 3 Kaimal `S_k(n) = 4 σ_k² (L_k/U) / (1 + 6 n L_k/U)^(5/3)` (NumPy)."""
    lam = 0.7 * min(height, 60.0)
    sigma = {"u": 1.0, "v": 0.8, "w": 0.5}[component] * intensity * mean_speed
    length = {"u": 8.1, "v": 2.7, "w": 0.66}[component] * lam
    x = np.asarray(n, float) * length / mean_speed
    return 4.0 * sigma**2 * (length / mean_speed) * (1.0 + 6.0 * x) ** (-5.0 / 3.0)


def davenport_np(n, separation, mean_speed, decay=10.0):
    """Davenport `exp(-C n |Δ| / U)` (NumPy)."""
    return np.exp(-decay * np.asarray(n) * np.abs(separation) / mean_speed)


def factor_grid_np(
    positions, frequency, mean_speed, jitter=1e-9, height=3.0, roughness=0.001, decay=10.0
):
    """Cholesky factors `H[j, m, l]` of the Kaimal–Davenport matrix on `frequency`."""
    positions = np.asarray(positions, float)
    sep = positions[:, None] - positions[None, :]
    gamma = davenport_np(np.asarray(frequency)[:, None, None], sep[None], mean_speed, decay)
    gamma = (gamma + jitter * np.eye(positions.size)[None]) / (1.0 + jitter)
    chol = np.linalg.cholesky(gamma)
    s = kaimal_np(frequency, mean_speed, height, roughness)
    return np.transpose(np.sqrt(s)[:, None, None] * chol, (1, 2, 0))


def low_factors_np(positions, frequency_step, n_low, mean_speed, jitter=1e-9):
    """Exact factors `H[j, m](n_ml)` for the lowest `n_low` bins, shape (n_p, n_p, n_low)."""
    n_p = len(positions)
    out = np.empty((n_p, n_p, n_low))
    for m in range(n_p):
        f = (np.arange(n_low) + (m + 1.0) / n_p) * frequency_step
        out[:, m, :] = factor_grid_np(positions, f, mean_speed, jitter)[:, m, :]
    return out


def field_fft_np(factors, low, phases, frequency_step, n_fft, n_times, row_chunk=8):
    """Deodatis FFT synthesis (NumPy): exact `low` factors in the lowest bins, grid
    interpolation above; `u'` (n_p, n_times)."""
    n_p = factors.shape[0]
    n_low = low.shape[-1]
    frac = (np.arange(n_p) + 1.0) / n_p
    expphi = np.sqrt(2.0 * frequency_step) * np.exp(1j * phases)
    p = np.arange(n_times)
    q = p % n_fft
    k = (np.arange(1, n_p + 1)[:, None] * p[None, :]) % (n_p * n_fft)
    twiddle = np.exp(2j * np.pi * k / (n_p * n_fft))
    out = np.empty((n_p, n_times))
    for j0 in range(0, n_p, row_chunk):
        hj = factors[j0 : j0 + row_chunk]
        hint = hj[:, :, :-1] * (1.0 - frac)[None, :, None] + hj[:, :, 1:] * frac[None, :, None]
        hint[:, :, :n_low] = low[j0 : j0 + row_chunk]
        spec = np.fft.ifft(hint * expphi[None], n=n_fft, axis=-1) * n_fft
        hq = spec[:, :, :n_times] if n_times <= n_fft else spec[:, :, q]
        out[j0 : j0 + row_chunk] = (hq.real * twiddle.real - hq.imag * twiddle.imag).sum(axis=1)
    return out


def field_direct_np(
    positions,
    phases,
    frequency_step,
    times,
    mean_speed,
    jitter=1e-9,
    height=3.0,
    roughness=0.001,
    decay=10.0,
):
    """Direct cosine sum with *exact* factors at every double-indexed frequency.

    `u'_j(t) = Σ_m Σ_l sqrt(2 Δn) H_jm(n_ml) cos(2π n_ml t + Φ_ml)`,
    `n_ml = l Δn + (m+1) Δn / n_p` (Deodatis 1996). Cost `n_p · N` Choleskys: small cases.
    """
    positions = np.asarray(positions, float)
    n_p, n_freq = phases.shape
    times = np.asarray(times, float)
    out = np.zeros((n_p, times.size))
    for m in range(n_p):
        f = (np.arange(n_freq) + (m + 1.0) / n_p) * frequency_step
        h = factor_grid_np(positions, f, mean_speed, jitter, height, roughness, decay)
        arg = 2.0 * np.pi * f[:, None] * times[None, :] + phases[m][:, None]
        out += np.sqrt(2.0 * frequency_step) * (h[:, m, :] @ np.cos(arg))
    return out
