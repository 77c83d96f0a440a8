"""Drive the raw JSBSim ``f16_tp1538`` model (jsbsim directly, not the ``nfc`` package)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

AIRCRAFT_ROOT = Path(__file__).resolve().parents[2] / "aircraft"
MODEL = "f16_tp1538"
DT = 0.01


def load_fdm(dt: float = DT):
    """A fresh FGFDMExec with the model loaded (dt set before loading)."""
    import jsbsim

    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.set_dt(dt)
    root = str(AIRCRAFT_ROOT)
    if not fdm.load_model_with_paths(MODEL, root, root, root):
        raise RuntimeError(f"could not load {MODEL} from {root}")
    return fdm


def set_state(
    fdm,
    *,
    alpha=0.0,
    beta=0.0,
    vt=500.0,
    h=10000.0,
    phi=0.0,
    theta=None,
    psi=0.0,
    p=0.0,
    q=0.0,
    r=0.0,
    de=0.0,
    da=0.0,
    dr=0.0,
    throttle=0.5,
    xcg=0.35,
    trim=True,
):
    """Set an initial condition and the commands, then ``run_ic`` (with the trim flag by default).

    With the trim flag, ``run_ic`` puts the actuators at their clipped commands and the LEF
    at its steady-state schedule (``fcs/actuators-init-steady`` = 1), the engine at steady
    power.  Without it, the surface and flap actuators keep their positions
    (``fcs/actuators-init-steady`` = 0; the model's default is 1, whatever the trim flag).
    """
    # Attitude first: JSBSim's IC keeps the NED velocity when the attitude is changed
    # (so setting theta after alpha would change alpha).  Then body velocities, which
    # fix alpha = atan2(w, u) and beta = asin(v/V) to rounding, then body rates.
    fdm["ic/h-sl-ft"] = h
    fdm["ic/phi-deg"] = phi
    fdm["ic/theta-deg"] = 0.0 if theta is None else theta
    fdm["ic/psi-true-deg"] = psi
    a, b = np.radians(alpha), np.radians(beta)
    fdm["ic/u-fps"] = vt * np.cos(a) * np.cos(b)
    fdm["ic/v-fps"] = vt * np.sin(b)
    fdm["ic/w-fps"] = vt * np.sin(a) * np.cos(b)
    fdm["ic/p-rad_sec"] = p
    fdm["ic/q-rad_sec"] = q
    fdm["ic/r-rad_sec"] = r
    fdm["fcs/elevator-cmd-deg"] = de
    fdm["fcs/aileron-cmd-deg"] = da
    fdm["fcs/rudder-cmd-deg"] = dr
    fdm["fcs/throttle-cmd-norm"] = throttle
    fdm["metrics/xcg-mac"] = xcg
    fdm["fcs/actuators-init-steady"] = 1.0 if trim else 0.0
    fdm.set_trim_status(bool(trim))
    fdm.run_ic()
    fdm.set_trim_status(False)
    fdm["fcs/actuators-init-steady"] = 1.0


def read(fdm, names):
    """Values of the properties ``names`` as a float array."""
    return np.array([fdm[n] for n in names], dtype=float)


STATE_PROPS = {
    "alpha": "aero/alpha-deg",
    "beta": "aero/beta-deg",
    "vt": "velocities/vt-fps",
    "p": "velocities/p-aero-rad_sec",
    "q": "velocities/q-aero-rad_sec",
    "r": "velocities/r-aero-rad_sec",
    "dh": "fcs/elevator-pos-deg",
    "da": "fcs/aileron-pos-deg",
    "dr": "fcs/rudder-pos-deg",
    "lef": "fcs/lef-pos-deg",
    "qbar": "aero/qbar-psf",
    "ps": "atmosphere/P-psf",
    "mach": "velocities/mach",
    "h": "position/h-sl-ft",
}


def read_state(fdm) -> dict:
    """The model's own view of the state that enters the build-up."""
    return {k: float(fdm[v]) for k, v in STATE_PROPS.items()}
