"""Plate trials to stress-per-depth slopes: the powder study's processing.

Per plate trial (Kerimoglu et al., Methods; ``reference/literature.md`` s. 1):

1. depth of the plate centre from time, speed and gamma (or the depth
   column), see :meth:`terradyn.experiments.Trial.depths`;
2. the rod-only run(s) of the same (beta, gamma) interpolated onto the
   plate run's depths (mean of the runs when there are several) and
   subtracted;
3. divided by the plate area: stress ``(sigma_x, sigma_z)`` [Pa];
4. only depths inside a window away from the surface and the container
   bottom, default :data:`DEFAULT_DEPTH_WINDOW` = 3 cm to 12 cm of centre
   depth (the study fills its container to 17 cm); a window in the manifest
   row overrides it for that trial;
5. a straight line of stress against depth: the slope is ``alpha`` and the
   intercept a cohesive offset, both with standard errors (kept per trial in
   the table as ``alpha_x_standard_error`` etc.) and R^2.

Horizontal drags (``gamma = 0``) are handled as in the study (and Li et al.
2013): per drag, the steady-state stress is the mean over the last
``steady_fraction`` (default 0.5) of the travel, after the rod-only run at the
same depth is interpolated onto the travel and subtracted; the line is then
fitted per repeat through the steady-state stresses at the drag depths
(3, 6 and 9 cm in the study).  The depth window does not apply to drags.

Each repeat gives one slope; :class:`~terradyn.fitting.table.AlphaTable`
keeps them all and reports means and standard deviations.
"""

from __future__ import annotations

import numpy as np

from terradyn.experiments.dataset import ExperimentDataset, grid_key
from terradyn.fitting.lines import fit_line
from terradyn.fitting.table import QUANTITIES, AlphaTable

__all__ = [
    "DEFAULT_DEPTH_WINDOW",
    "DEFAULT_STEADY_FRACTION",
    "MIN_SAMPLES",
    "alpha_table",
    "plate_stress",
]

#: centre depths used for the line fit unless a manifest row says otherwise [m]
DEFAULT_DEPTH_WINDOW = (0.03, 0.12)
#: fraction of a horizontal drag's travel (at its end) taken as steady state [-]
DEFAULT_STEADY_FRACTION = 0.5
#: fewest samples a trial needs inside its depth window
MIN_SAMPLES = 10


def _coordinate(trial):
    """Depth for intrusions, travel for drags [m]."""
    return trial.travel() if trial.is_drag else trial.depths()


def _rod_force(data, trial, coordinate):
    rods = data.rods_for(trial)
    if not rods:
        raise ValueError(f"trial {trial.trial_id!r}: no rod-only run at its beta, gamma")
    forces = []
    for rod in rods:
        along = _coordinate(rod)
        if np.any(np.diff(along) <= 0):
            what = "travel" if trial.is_drag else "depth"
            raise ValueError(f"rod-only run {rod.trial_id!r}: its {what} does not increase")
        inside = (coordinate >= along[0]) & (coordinate <= along[-1])
        force = np.stack([np.interp(coordinate, along, rod.force[:, i]) for i in (0, 1)], -1)
        forces.append(np.where(inside[:, None], force, np.nan))
    return np.mean(forces, axis=0), rods


def plate_stress(data, trial, *, subtract_rod=True):
    """Stress on the plate of one plate trial along its run.

    Parameters
    ----------
    data : ExperimentDataset
    trial : Trial or str
        A plate trial (or its id).
    subtract_rod : bool
        Subtract the interpolated rod-only force (the study's step; turn off
        only to see what it changes).

    Returns
    -------
    coordinate : numpy.ndarray, shape (k,)
        Centre depth (intrusions) or travel (drags) [m].
    stress : numpy.ndarray, shape (k, 2)
        ``(F - F_rod) / A`` as (x, z) components [Pa]; NaN where the rod-only
        run does not reach.
    """
    trial = data.trial(trial) if isinstance(trial, str) else trial
    if trial.kind != "plate":
        raise ValueError(f"trial: {trial.trial_id!r} is a {trial.kind} run, not a plate trial")
    coordinate = _coordinate(trial)
    force = trial.force
    if subtract_rod:
        rod, _ = _rod_force(data, trial, coordinate)
        force = force - rod
    return coordinate, force / trial.plate_area


def _window(trial, depth_window):
    window = trial.depth_window if trial.depth_window is not None else depth_window
    return window


def _intrusion_line(data, trial, depth_window, subtract_rod):
    depth, stress = plate_stress(data, trial, subtract_rod=subtract_rod)
    low, high = _window(trial, depth_window)
    inside = (depth >= low) & (depth <= high)
    if np.count_nonzero(inside) < MIN_SAMPLES:
        raise ValueError(
            f"trial {trial.trial_id!r}: {np.count_nonzero(inside)} samples between depths "
            f"{low * 100:g} and {high * 100:g} cm, need at least {MIN_SAMPLES} "
            "(check start_depth, speed and the depth window)"
        )
    if np.isnan(stress[inside]).any():
        names = [r.trial_id for r in data.rods_for(trial)]
        raise ValueError(
            f"trial {trial.trial_id!r}: rod-only run(s) {names} do not cover its depth window "
            f"{low * 100:g}..{high * 100:g} cm"
        )
    # alpha_x is drag: -Fx per unit area and depth
    return fit_line(depth[inside], stress[inside] * np.array([-1.0, 1.0]))


def _steady_stress(data, trial, steady_fraction, subtract_rod):
    travel, stress = plate_stress(data, trial, subtract_rod=subtract_rod)
    steady = travel >= travel[-1] * (1.0 - steady_fraction)
    if np.count_nonzero(steady) < 2:
        raise ValueError(f"trial {trial.trial_id!r}: fewer than 2 samples in its steady state")
    if np.isnan(stress[steady]).any():
        names = [r.trial_id for r in data.rods_for(trial)]
        raise ValueError(
            f"trial {trial.trial_id!r}: rod-only run(s) {names} do not cover its steady state"
        )
    return stress[steady].mean(axis=0) * np.array([-1.0, 1.0])


def alpha_table(
    data,
    *,
    depth_window=DEFAULT_DEPTH_WINDOW,
    steady_fraction=DEFAULT_STEADY_FRACTION,
    subtract_rod=True,
):
    """Slopes ``alpha_x``, ``alpha_z`` per (beta, gamma) from plate trials.

    Parameters
    ----------
    data : ExperimentDataset
        From :func:`terradyn.experiments.read` or
        :func:`terradyn.experiments.simulate_experiment`.
    depth_window : (float, float)
        Default (shallowest, deepest) plate-centre depths for the line fit
        [m]; 3 to 12 cm unless given.  Manifest windows take precedence.
    steady_fraction : float
        Part of each horizontal drag, at its end, averaged as steady state.
    subtract_rod : bool
        Subtract the rod-only runs (default; False only for diagnostics).

    Returns
    -------
    AlphaTable
        One cell per (beta, gamma), cells ordered by gamma then beta.

    Raises
    ------
    ValueError
        Naming the trial: too few samples in the window, rod-only runs that
        do not cover it, a drag repeat with fewer than two drag depths, two
        plate trials with the same (beta, gamma, drag depth) and repeat (both
        ids named).
    """
    if not isinstance(data, ExperimentDataset):
        raise TypeError(f"data: expected an ExperimentDataset, got {type(data).__name__}")
    low, high = (float(v) for v in depth_window)
    if not (np.isfinite(low) and np.isfinite(high) and 0 <= low < high):
        raise ValueError(
            f"depth_window: expected 0 <= shallowest < deepest [m], got {depth_window}"
        )
    steady_fraction = float(steady_fraction)
    if not 0 < steady_fraction <= 1:
        raise ValueError(f"steady_fraction: expected a value in (0, 1], got {steady_fraction}")
    units = {}  # cell key (beta, gamma) -> {repeat: LineFit}
    angles = {}  # cell key -> (beta, gamma) [rad] of its first trial
    drags = {}  # (cell key, repeat) -> [(depth, stress, trial)]
    seen = {}  # (cell key, repeat, drag depth key) -> trial id
    for trial in data.plates():
        # cells keyed as the rod pairing keys them (grid_key: angles rounded to 1e-9 rad)
        beta_key, gamma_key, depth_key = grid_key(
            trial.attack_angle, trial.intrusion_angle, trial.drag_depth
        )
        cell = (beta_key, gamma_key)
        angles.setdefault(cell, (trial.attack_angle, trial.intrusion_angle))
        unit = (cell, trial.repeat, depth_key)
        if unit in seen:
            where = "" if depth_key is None else f", drag depth {depth_key * 100:g} cm"
            raise ValueError(
                f"data: plate trials {seen[unit]!r} and {trial.trial_id!r} are both repeat "
                f"{trial.repeat} at beta = {np.degrees(trial.attack_angle):g} deg, gamma = "
                f"{np.degrees(trial.intrusion_angle):g} deg{where}; expected one trial per "
                "cell and repeat (renumber the repeats)"
            )
        seen[unit] = trial.trial_id
        if trial.is_drag:
            stress = _steady_stress(data, trial, steady_fraction, subtract_rod)
            drags.setdefault((cell, trial.repeat), []).append((trial.drag_depth, stress, trial))
        else:
            line = _intrusion_line(data, trial, (low, high), subtract_rod)
            units.setdefault(cell, {})[trial.repeat] = line
    for (cell, repeat), points in drags.items():
        depths = np.array([p[0] for p in points])
        if np.unique(depths).size < 2:
            names = [p[2].trial_id for p in points]
            raise ValueError(
                f"horizontal drag repeat {repeat} at beta = {np.degrees(angles[cell][0]):g} deg: "
                f"trials {names} cover fewer than two drag depths"
            )
        units.setdefault(cell, {})[repeat] = fit_line(depths, np.array([p[1] for p in points]))
    if not units:
        raise ValueError("data: the dataset has no plate trials")
    cells = sorted(units, key=lambda c: (c[1], c[0]))
    width = max(len(units[c]) for c in cells)
    repeats = {name: np.full((len(cells), width), np.nan) for name in QUANTITIES}
    for i, cell in enumerate(cells):
        for j, repeat in enumerate(sorted(units[cell])):
            line = units[cell][repeat]
            repeats["alpha_x"][i, j], repeats["alpha_z"][i, j] = line.slope
            repeats["intercept_x"][i, j], repeats["intercept_z"][i, j] = line.intercept
            repeats["r_squared_x"][i, j], repeats["r_squared_z"][i, j] = line.r_squared
            errors = (line.slope_error, line.intercept_error)
            for prefix, error in zip(("alpha", "intercept"), errors, strict=True):
                repeats[f"{prefix}_x_standard_error"][i, j] = error[0]
                repeats[f"{prefix}_z_standard_error"][i, j] = error[1]
    metadata = {
        "data_sha256": data.sha256,
        "source": data.source or "in-memory dataset",
        "synthetic": "true" if data.synthetic else "false",
        "depth_window_cm": f"{low * 100:g}..{high * 100:g}",
        "steady_fraction": f"{steady_fraction:g}",
        "rod_subtracted": "true" if subtract_rod else "false",
    }
    return AlphaTable(
        np.array([angles[c][0] for c in cells]),
        np.array([angles[c][1] for c in cells]),
        repeats,
        metadata,
    )
