"""Virtual plate experiments: the powder study's protocol run on a known law.

The plate forces come from :func:`terradyn.force_vs_depth` (a thin plate of
the study's size at attack angle ``beta`` moving along ``gamma``), so a law
fitted back from these data can be compared with the law that made them.  On
top of the law, and each optional:

* a cohesive offset ``cohesive_offset`` [Pa], modelled exactly as the core
  models :attr:`terradyn.Material.cohesive_offset`: an EXTRA DEPTH
  ``cohesive_offset / alpha_z(0, 90 deg)`` on every submerged leading element (the
  Mohr-Coulomb "attraction" ``c cot(phi)`` acting as extra overburden).  The
  forces come from :func:`terradyn.force_vs_depth` with the material's
  cohesive offset replaced, so the intercept of stress against depth of cell
  ``(beta, gamma)`` is ``alpha(beta, gamma) * cohesive_offset / alpha_z(0, 90 deg)``
  (``cohesive_offset`` itself for a horizontal plate pushed straight down);
* rod drag ``rod_drag * depth`` [N] opposing the motion, in plate and
  rod-only runs alike (the rod is immersed as deep as the plate centre);
* repeat-to-repeat scatter: each plate trial's law is scaled by a factor
  drawn from ``N(1, repeat_scatter)`` (packing varies between fillings);
* sensor noise ``N(0, noise)`` [N] on Fx and Fz at the sensor rate (1 kHz),
  block-averaged when a lower ``output_rate`` is asked for;
* a surface layer: above centre depth ``surface_layer`` the plate stress is
  scaled by ``0.5 + 0.5 * depth / surface_layer`` (the linear law fails);
* a container bottom: within ``bottom_layer`` of the bottom (the container
  is filled to ``fill_depth``) the stress rises by ``1 + 2 (1 - gap /
  bottom_layer)^2``, gap being the distance from the plate's lowest point to
  the bottom.
* horizontal drags (``gamma = 0``) start at rest at their drag depth; their
  stress rises as ``1 - exp(-travel / 5 mm)`` to its steady state.
* extractions (``gamma < 0``, the plate moving up along ``-gamma`` above the
  horizontal) start with the plate's lowest point at ``final_depth`` and end
  when it leaves the medium (or after ``max_travel``); the Li law is defined
  for gamma in [-pi/2, pi/2] and gives them a negative ``alpha_z``.

These effects are inventions for testing the processing, not a model of any
real medium.  Every dataset made here says ``synthetic: true`` in its manifest.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from terradyn.conventions import CM
from terradyn.experiments.dataset import ExperimentDataset, Trial
from terradyn.geometry import plate
from terradyn.material import Material
from terradyn.translation import force_vs_depth

__all__ = ["StudyProtocol", "simulate_experiment"]

#: rise length of the steady-state transient of a horizontal drag [m]
DRAG_TRANSIENT = 0.005


def _degrees(values):
    return tuple(float(v) for v in np.radians(values))


@dataclass(frozen=True)
class StudyProtocol:
    """The plate-intrusion protocol of the powder study (Kerimoglu et al.).

    Defaults follow ``reference/literature.md`` section 1: plate 2.5 cm x
    3.8 cm, 1 cm/s, 3 repeats, container filled to 17 cm, drags at 3, 6 and
    9 cm.  The study's own beta x gamma grid is not published as numbers; the
    default grid here is beta = -60, -30, 0, 30, 60, 90 deg by gamma = 0, 30,
    60, 90 deg (24 cells), enough to determine the 18-term full series.

    Parameters
    ----------
    attack_angles, intrusion_angles : tuple of float
        Grid of beta in (-pi/2, pi/2] and gamma in [-pi/2, pi/2] [rad]
        (gamma < 0: extraction, gamma = 0: horizontal drags).
    plate_length, plate_width : float
        [m].
    speed : float
        [m/s].
    repeats : int
        Plate trials per cell (one rod-only run per cell and drag depth).
    drag_depths : tuple of float
        Centre depths of the horizontal drags [m].
    drag_distance : float
        Length of each drag [m].
    fill_depth : float
        Depth of the medium in the container [m].
    final_depth : float
        Depth of the plate's lowest point where an intrusion stops [m].
    max_travel : float
        Longest intrusion path (the container is 30 cm wide) [m].
    sensor_rate : float
        Sampling rate of the force sensor [Hz].
    """

    attack_angles: tuple = field(default=_degrees((-60, -30, 0, 30, 60, 90)))
    intrusion_angles: tuple = field(default=_degrees((0, 30, 60, 90)))
    plate_length: float = 2.5 * CM
    plate_width: float = 3.8 * CM
    speed: float = 1.0 * CM
    repeats: int = 3
    drag_depths: tuple = (3 * CM, 6 * CM, 9 * CM)
    drag_distance: float = 10 * CM
    fill_depth: float = 17 * CM
    final_depth: float = 15 * CM
    max_travel: float = 25 * CM
    sensor_rate: float = 1000.0

    def __post_init__(self):
        for name in ("attack_angles", "intrusion_angles", "drag_depths"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        for beta in self.attack_angles:
            if not -math.pi / 2 < beta <= math.pi / 2 + 1e-12:
                raise ValueError(f"attack_angles: {beta} rad is outside (-pi/2, pi/2]")
        for gamma in self.intrusion_angles:
            if not -math.pi / 2 - 1e-12 <= gamma <= math.pi / 2 + 1e-12:
                raise ValueError(f"intrusion_angles: {gamma} rad is outside [-pi/2, pi/2]")
        for name in ("plate_length", "plate_width", "speed", "drag_distance", "fill_depth",
                     "final_depth", "max_travel", "sensor_rate"):  # fmt: skip
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: expected a positive finite value, got {value}")
        if int(self.repeats) < 1:
            raise ValueError(f"repeats: expected at least 1, got {self.repeats}")


def _block_mean(values, factor):
    """Average consecutive blocks of ``factor`` rows (the tail that does not
    fill a block is dropped)."""
    if factor == 1:
        return values
    count = (len(values) // factor) * factor
    return values[:count].reshape(count // factor, factor, *values.shape[1:]).mean(axis=1)


def _layers(centre_depth, lowest_depth, protocol, surface_layer, bottom_layer):
    factor = np.ones_like(centre_depth)
    if surface_layer > 0:
        factor *= 0.5 + 0.5 * np.clip(centre_depth / surface_layer, 0.0, 1.0)
    if bottom_layer > 0:
        gap = protocol.fill_depth - lowest_depth
        factor *= 1.0 + 2.0 * np.clip(1.0 - gap / bottom_layer, 0.0, 1.0) ** 2
    return factor


def _with_cohesive_offset(material, cohesive_offset):
    """The material with its cohesive offset set (a bare law is wrapped in a Material)."""
    if isinstance(material, Material):
        if cohesive_offset is None:
            return material
        return dataclasses.replace(material, cohesive_offset=cohesive_offset)
    name = getattr(material, "name", type(material).__name__)
    return Material(
        name=str(name),
        law=material,
        cohesive_offset=0.0 if cohesive_offset is None else cohesive_offset,
    )


def simulate_experiment(
    material,
    *,
    protocol=None,
    cohesive_offset=None,
    rod_drag=20.0,
    noise=0.05,
    repeat_scatter=0.05,
    surface_layer=2 * CM,
    bottom_layer=3 * CM,
    output_rate=None,
    seed=0,
    progress=None,
):
    """Run the study's protocol on a known law and return the logged dataset.

    Parameters
    ----------
    material : Material or stress law
        The law that makes the plate forces.
    protocol : StudyProtocol, optional
        Grid, plate, speed, repeats, container (default: the study's).
    cohesive_offset : float, optional
        Cohesive offset [Pa] of the medium, in the core's model (extra depth
        ``cohesive_offset / alpha_z(0, 90 deg)`` on every submerged leading element,
        :attr:`terradyn.Material.cohesive_offset`); it replaces the material's own
        cohesive offset.  Default: the material's cohesive offset (0 for a bare law).
    rod_drag : float
        Rod drag per unit immersion depth [N/m].
    noise : float
        Standard deviation of the sensor noise at the sensor rate [N].
    repeat_scatter : float
        Relative standard deviation of the law's scale between repeats [-].
    surface_layer, bottom_layer : float
        Thickness of the layers where the linear law fails [m]; 0 turns off.
    output_rate : float, optional
        Logged rate [Hz]; must divide the sensor rate.  Default: the sensor
        rate (1 kHz).  Lower rates block-average the 1 kHz samples.
    seed : int
        Seed of the random generator (noise and scatter).
    progress : callable, optional
        Wraps the iterable of cells (for example ``tqdm.tqdm``).

    Returns
    -------
    ExperimentDataset
        Plate trials and one rod-only run per cell (and drag depth), with
        ``metadata`` saying ``synthetic: true`` and how it was made.

    Examples
    --------
    >>> import terradyn as td
    >>> p = td.experiments.StudyProtocol(attack_angles=[0.0], intrusion_angles=[np.pi / 2])
    >>> data = td.experiments.simulate_experiment(
    ...     td.materials.get("demo-powder"), protocol=p, output_rate=50)
    >>> len(data.plates()), len(data.rods()), data.synthetic
    (3, 1, True)
    """
    protocol = StudyProtocol() if protocol is None else protocol
    if not isinstance(protocol, StudyProtocol):
        raise TypeError(f"protocol: expected a StudyProtocol, got {type(protocol).__name__}")
    if not hasattr(material, "alpha"):
        raise TypeError(f"material: expected a Material or law with .alpha(), got {material!r}")
    checks = {
        "cohesive_offset": 0.0 if cohesive_offset is None else cohesive_offset,
        "rod_drag": rod_drag, "noise": noise,
        "repeat_scatter": repeat_scatter, "surface_layer": surface_layer,
        "bottom_layer": bottom_layer,
    }  # fmt: skip
    for name, value in checks.items():
        if not (math.isfinite(float(value)) and float(value) >= 0):
            raise ValueError(f"{name}: expected a finite value >= 0, got {value}")
    rate = protocol.sensor_rate if output_rate is None else float(output_rate)
    factor = protocol.sensor_rate / rate if rate > 0 else float("nan")
    if not (math.isfinite(factor) and factor >= 1 and abs(factor - round(factor)) < 1e-9):
        raise ValueError(
            f"output_rate: expected a rate that divides the sensor rate "
            f"{protocol.sensor_rate:g} Hz, got {output_rate}"
        )
    factor = round(factor)
    source = material
    material = _with_cohesive_offset(material, cohesive_offset)
    rng = np.random.default_rng(seed)
    half = protocol.plate_length / 2
    trials = []
    cells = [(b, g) for g in protocol.intrusion_angles for b in protocol.attack_angles]
    for beta, gamma in cells if progress is None else progress(cells):
        # the same plate line, traversed so that its normal has n_x >= 0: then
        # terradyn takes e = +x also for vertical motion, the lab x axis of the
        # data format (a law without the mirror symmetry would otherwise be
        # evaluated at (-beta, pi - gamma) for beta < 0, gamma = pi/2)
        turned = beta + math.pi if beta < 0 else beta
        body = plate(length=protocol.plate_length, width=protocol.plate_width, attack_angle=turned)
        reach = half * abs(math.sin(beta))  # centre to lowest point, vertically
        direction = np.array([math.cos(gamma), -math.sin(gamma)])
        beta_deg, gamma_deg = round(math.degrees(beta), 6), round(math.degrees(gamma), 6)
        if gamma == 0.0:
            runs = [(depth, protocol.drag_distance / protocol.speed) for depth in
                    protocol.drag_depths]  # fmt: skip
        else:
            # intrusions end with the lowest point at final_depth; extractions start there
            travel = min(protocol.final_depth / abs(math.sin(gamma)), protocol.max_travel)
            runs = [(None, travel / protocol.speed)]
        for drag_depth, duration in runs:
            count = round(duration * protocol.sensor_rate) + 1
            time = np.arange(count) / protocol.sensor_rate
            travel = protocol.speed * time
            if drag_depth is None:
                start_depth = -reach if gamma > 0 else protocol.final_depth - reach
                centre = start_depth + travel * math.sin(gamma)
                ramp = np.ones_like(time)
            else:
                centre = np.full_like(time, drag_depth)
                start_depth = 0.0
                ramp = 1.0 - np.exp(-travel / DRAG_TRANSIENT)
            lowest = centre + reach
            # a flat plate cannot screen itself; shadowing=False also avoids the tie of
            # an edge-on plate (beta = -gamma), whose collinear elements would
            # otherwise screen one another
            history = force_vs_depth(
                body,
                material,
                intrusion_angle=gamma,
                depths=np.maximum(lowest, 0.0),
                shadowing=False,
            )
            layers = _layers(centre, lowest, protocol, surface_layer, bottom_layer)
            law_force = history.force * (layers * ramp)[:, None]
            rod = -rod_drag * np.maximum(centre, 0.0)[:, None] * direction
            suffix = "" if drag_depth is None else f"_d{round(drag_depth / CM, 6):g}cm"
            name = f"b{beta_deg:g}_g{gamma_deg:g}{suffix}"
            common = {
                "attack_angle": beta,
                "intrusion_angle": gamma,
                "speed": protocol.speed,
                "start_depth": start_depth,
                "drag_depth": drag_depth,
            }
            runs_here = [("rod-only", 1, rod)]
            for repeat in range(1, protocol.repeats + 1):
                scale = 1.0 + repeat_scatter * rng.standard_normal()
                runs_here.append(("plate", repeat, scale * law_force + rod))
            for kind, repeat, force in runs_here:
                noisy = force + noise * rng.standard_normal(force.shape)
                trial_id = f"{name}_rod" if kind == "rod-only" else f"{name}_r{repeat}"
                plate_size = {}
                if kind == "plate":
                    plate_size = {"plate_length": protocol.plate_length,
                                  "plate_width": protocol.plate_width}  # fmt: skip
                trials.append(
                    Trial(
                        trial_id=trial_id,
                        kind=kind,
                        repeat=repeat,
                        time=_block_mean(time, factor),
                        force=_block_mean(noisy, factor),
                        file=f"{trial_id}.csv",
                        **plate_size,
                        **common,
                    )
                )
    name = getattr(source, "name", type(source).__name__)
    metadata = {
        "synthetic": "true",
        "note": "SYNTHETIC data made from a known law by terradyn; not a measurement of any medium",
        "description": "virtual plate experiments made by terradyn.experiments.simulate_experiment",
        "law": name,
        "cohesive_offset_Pa": f"{material.cohesive_offset:g}",
        "cohesive_offset_model": "extra depth cohesive offset / alpha_z(0, 90 deg) on submerged "
        "leading elements (terradyn.Material.cohesive_offset)",
        "rod_drag_N_m": f"{rod_drag:g}",
        "noise_N": f"{noise:g}",
        "repeat_scatter": f"{repeat_scatter:g}",
        "surface_layer_cm": f"{surface_layer / CM:g}",
        "bottom_layer_cm": f"{bottom_layer / CM:g}",
        "fill_depth_cm": f"{protocol.fill_depth / CM:g}",
        "sensor_rate_Hz": f"{protocol.sensor_rate:g}",
        "output_rate_Hz": f"{rate:g}",
        "seed": str(seed),
    }
    return ExperimentDataset(tuple(trials), metadata)
