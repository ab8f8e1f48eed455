"""Fitting the admittance model (Eq. 6) to measured admittance data by gradient descent.

Per yaw angle, the parameters `θ = (log n̄′, log ξ, log k)` (log space keeps them positive
and equally scaled) minimise the mean squared log error

`loss(θ) = mean_j (log X²_model(n̄_j; θ) − log X²_data,j)²`

with optax Adam on a cosine-decayed learning rate; all yaw angles are fitted at once with
`jax.vmap` (one compile). Data layout: one row per yaw angle, frequencies padded to a common
length with `mask = 0`.

Demo data (`load_demo_admittance`): **synthetic**, produced by `synthetic_admittance_data`
from stated parameters plus stated log-normal noise (see the CSV header and
`DEMO_PARAMETERS`). It is not a measurement.
"""

from __future__ import annotations

import csv
import os
from importlib import resources

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optax

from .._checks import check_finite, check_increasing, check_positive, check_range, is_concrete
from .._types import Array, Float
from ._admittance import AdmittanceParameters, admittance_model

DEMO_FILE = "synthetic_admittance_demo.csv"
#: How the demo file was made: yaw [deg]; n̄′ from `AdmittanceParameters().side(yaw)`;
#: ξ = 0.45 + 0.005·yaw_deg; k = 1.4 − 0.006·yaw_deg; 40 reduced frequencies log-spaced
#: 0.01…10; noise: X² × exp(0.02 ε), ε ~ N(0, 1) from `jax.random.key(2009)`.
DEMO_YAW_DEG = (10.0, 20.0, 30.0, 40.0, 50.0)
DEMO_NOISE = 0.02
DEMO_SEED = 2009
DEMO_N_FREQ = 40


def demo_parameters():
    """`(yaw [rad], n̄′, ξ, k)` (each (5,)) that generated the synthetic demo dataset."""
    yaw_deg = np.asarray(DEMO_YAW_DEG)
    yaw = np.deg2rad(yaw_deg)
    nbp = np.asarray(AdmittanceParameters().side(yaw))
    return yaw, nbp, 0.45 + 0.005 * yaw_deg, 1.4 - 0.006 * yaw_deg


class AdmittanceData(eqx.Module):
    """Squared-admittance data grouped by yaw angle.

    **Fields**: `yaw` (n_y,) [rad]; `reduced_frequency` (n_y, n_f) [-] `n̄ = n L / U`,
    increasing along each row; `admittance` (n_y, n_f) [-] the squared admittance `X²`
    (`4 S_F / ((ρ A C_F)² Ū² S_u)`, docs/method.md §3), > 0; `mask` (n_y, n_f) 1 for data,
    0 for padding.
    """

    yaw: Float[Array, " n_y"] = eqx.field(converter=jnp.asarray)
    reduced_frequency: Float[Array, "n_y n_f"] = eqx.field(converter=jnp.asarray)
    admittance: Float[Array, "n_y n_f"] = eqx.field(converter=jnp.asarray)
    mask: Float[Array, "n_y n_f"] = eqx.field(converter=jnp.asarray)

    def __check_init__(self):
        shape = self.reduced_frequency.shape
        if (
            len(shape) != 2
            or self.admittance.shape != shape
            or self.mask.shape != shape
            or self.yaw.shape != shape[:1]
        ):
            raise ValueError(
                "admittance data must be yaw (n_y,), reduced_frequency/admittance/mask "
                f"(n_y, n_f); got {self.yaw.shape}, {shape}, {self.admittance.shape}, "
                f"{self.mask.shape}"
            )
        if not is_concrete(self):
            return
        mask = np.asarray(self.mask) > 0
        freq = np.asarray(self.reduced_frequency)
        adm = np.asarray(self.admittance)
        check_finite("yaw", self.yaw, "rad")
        for i in range(shape[0]):
            check_increasing(f"reduced_frequency at yaw index {i}", freq[i][mask[i]])
            check_range(f"reduced_frequency at yaw index {i}", freq[i][mask[i]], low=0.0)
            check_positive(f"admittance at yaw index {i}", adm[i][mask[i]])
            if mask[i].sum() < 3:
                raise ValueError(f"yaw index {i} needs at least 3 data points to fit 3 parameters")

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> AdmittanceData:
        """Read a CSV `yaw_deg, reduced_frequency, admittance` (`#` comments allowed)."""
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.lstrip().startswith("#")))
        need = ("yaw_deg", "reduced_frequency", "admittance")
        if not rows or any(c not in rows[0] for c in need):
            raise ValueError(f"admittance CSV {path} must have columns {need}")
        cols = {c: np.array([float(r[c]) for r in rows]) for c in need}
        for c in need:
            check_finite(f"{c} in {path}", cols[c])
        check_range(f"yaw_deg in {path}", cols["yaw_deg"], "deg", low=-90.0, high=90.0)
        return cls.from_long(
            np.deg2rad(cols["yaw_deg"]), cols["reduced_frequency"], cols["admittance"]
        )

    @classmethod
    def from_long(cls, yaw, reduced_frequency, admittance) -> AdmittanceData:
        """Group long-format columns (n,) by yaw [rad] into padded rows (order kept)."""
        yaw = np.asarray(yaw, dtype=float)
        freq = np.asarray(reduced_frequency, dtype=float)
        adm = np.asarray(admittance, dtype=float)
        groups = list(dict.fromkeys(yaw.tolist()))
        n_f = max(int(np.sum(yaw == g)) for g in groups)
        f_out = np.ones((len(groups), n_f))
        a_out = np.ones((len(groups), n_f))
        m_out = np.zeros((len(groups), n_f))
        for i, g in enumerate(groups):
            sel = yaw == g
            k = int(sel.sum())
            f_row = freq[sel]
            f_out[i, :k] = f_row
            f_out[i, k:] = f_row[-1] if k else 1.0
            a_out[i, :k] = adm[sel]
            m_out[i, :k] = 1.0
        return cls(np.array(groups), f_out, a_out, m_out)


class AdmittanceFit(eqx.Module):
    """Result of `fit_admittance`.

    **Fields**: `yaw` (n_y,) [rad]; `n_bar_prime`, `damping_ratio`, `k` (n_y,) [-];
    `loss` (n_y,) final mean squared log error; `loss_history` (steps, n_y).
    """

    yaw: Float[Array, " n_y"]
    n_bar_prime: Float[Array, " n_y"]
    damping_ratio: Float[Array, " n_y"]
    k: Float[Array, " n_y"]
    loss: Float[Array, " n_y"]
    loss_history: Float[Array, "steps n_y"]

    def admittance(self, reduced_frequency):
        """Fitted `X²` at `reduced_frequency` (n_y, n_f) [-]."""
        return admittance_model(
            reduced_frequency,
            self.n_bar_prime[:, None],
            self.damping_ratio[:, None],
            self.k[:, None],
        )


def log_admittance_loss(log_params, reduced_frequency, admittance, mask):
    """Mean squared log error of Eq. 6 for one yaw: `log_params = (log n̄′, log ξ, log k)`."""
    nbp, xi, k = jnp.exp(log_params[0]), jnp.exp(log_params[1]), jnp.exp(log_params[2])
    r = reduced_frequency / nbp
    log_model = -jnp.log((1.0 - r * r) ** 2 + (2.0 * xi * r) ** 2) / k
    resid = (log_model - jnp.log(admittance)) * mask
    return jnp.sum(resid * resid) / jnp.sum(mask)


def fit_admittance(
    data: AdmittanceData,
    *,
    initial=(0.5, 0.7, 1.0),
    steps: int = 3000,
    learning_rate: float = 0.05,
) -> AdmittanceFit:
    """Fit Eq. 6 `(n̄′, ξ, k)` per yaw angle with optax Adam in log space, vmapped over yaw.

    **Arguments**: `data` (`AdmittanceData`); `initial` starting `(n̄′, ξ, k)` [-] > 0;
    `steps` Adam iterations; `learning_rate` peak step in log space (cosine decay to 0).
    **Returns** `AdmittanceFit` (parameters, final loss, loss history).
    """
    check_positive("initial", np.asarray(initial, dtype=float))
    if int(steps) < 1:
        raise ValueError(f"steps = {steps} must be a positive integer")
    check_positive("learning_rate", learning_rate)
    optimiser = optax.adam(optax.cosine_decay_schedule(learning_rate, int(steps)))
    theta0 = jnp.log(jnp.asarray(initial, dtype=float))
    grad_loss = jax.value_and_grad(log_admittance_loss)

    def fit_one(freq, adm, mask):
        def step(carry, _):
            theta, state = carry
            value, g = grad_loss(theta, freq, adm, mask)
            updates, state = optimiser.update(g, state, theta)
            return (optax.apply_updates(theta, updates), state), value

        (theta, _), history = jax.lax.scan(
            step, (theta0, optimiser.init(theta0)), None, length=int(steps)
        )
        return theta, log_admittance_loss(theta, freq, adm, mask), history

    theta, loss, history = jax.jit(jax.vmap(fit_one))(
        data.reduced_frequency, data.admittance, data.mask
    )
    p = jnp.exp(theta)
    return AdmittanceFit(data.yaw, p[:, 0], p[:, 1], p[:, 2], loss, history.T)


def synthetic_admittance_data(
    key, yaw, reduced_frequency, n_bar_prime, damping_ratio, k, noise
) -> AdmittanceData:
    """Synthetic admittance data: Eq. 6 × `exp(noise · ε)`, `ε ~ N(0, 1)` from `key`.

    **Arguments**: `key` (`jax.random` key); `yaw` (n_y,) [rad]; `reduced_frequency` (n_f,)
    [-]; `n_bar_prime`, `damping_ratio`, `k` (n_y,) [-]; `noise` σ [-] ≥ 0 (log-normal).
    """
    check_range("noise", noise, low=0.0)
    yaw = jnp.asarray(yaw, dtype=float)
    freq = jnp.broadcast_to(
        jnp.asarray(reduced_frequency, dtype=float)[None, :],
        (yaw.shape[0], jnp.shape(reduced_frequency)[0]),
    )
    clean = admittance_model(
        freq,
        jnp.asarray(n_bar_prime)[:, None],
        jnp.asarray(damping_ratio)[:, None],
        jnp.asarray(k)[:, None],
    )
    eps = jax.random.normal(key, freq.shape)
    return AdmittanceData(yaw, freq, clean * jnp.exp(noise * eps), jnp.ones(freq.shape))


def make_demo_admittance() -> AdmittanceData:
    """Regenerate the synthetic demo dataset from `demo_parameters()` and `DEMO_*`."""
    yaw, nbp, xi, k = demo_parameters()
    freq = np.logspace(-2.0, 1.0, DEMO_N_FREQ)
    return synthetic_admittance_data(jax.random.key(DEMO_SEED), yaw, freq, nbp, xi, k, DEMO_NOISE)


def load_demo_admittance() -> AdmittanceData:
    """The shipped synthetic demo dataset (`cwjax/data/aero/synthetic_admittance_demo.csv`)."""
    with resources.as_file(resources.files("cwjax").joinpath("data", "aero", DEMO_FILE)) as p:
        return AdmittanceData.from_csv(p)
