"""The paper's piston wavemaker law, eq. (6), and its exact time derivative.

The LAMMPS fix wave/paddle (lammps_plugins/fix_wave_paddle.cpp) drives the run with the same
law; this is the Python side used to plot the commanded motion and to check the measured one.
The paper's eq. (7) drops the factor A on its second term; the derivative here keeps it.
"""

from __future__ import annotations

import numpy as np


def paddle_position(t, x0: float, amplitude: float, lam: float, omega: float, t_start: float = 0.0):
    """Eq. (6): x_p = x0 + A [1 - exp(lambda tau)] sin(omega tau), tau = t - t_start >= 0 [m]."""
    tau = np.maximum(np.asarray(t, dtype=float) - t_start, 0.0)
    return x0 + amplitude * (1.0 - np.exp(lam * tau)) * np.sin(omega * tau)


def paddle_velocity(t, amplitude: float, lam: float, omega: float, t_start: float = 0.0):
    """d/dt of eq. (6): A [(1 - e^{lambda tau}) omega cos(omega tau) - lambda e^{lambda tau} sin(omega tau)] [m/s]."""
    tau = np.asarray(t, dtype=float) - t_start
    active = tau > 0.0
    tau = np.maximum(tau, 0.0)
    e = np.exp(lam * tau)
    v = amplitude * ((1.0 - e) * omega * np.cos(omega * tau) - lam * e * np.sin(omega * tau))
    return np.where(active, v, 0.0)
