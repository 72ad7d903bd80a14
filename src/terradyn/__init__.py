"""terradyn: resistive force theory for granular media and dry cohesive powders.

Quick start
-----------
>>> import numpy as np, terradyn as td
>>> law = td.materials.get("li2013-generic")
>>> plate = td.geometry.plate(length=0.025, width=0.038, attack_angle=0.0)
>>> hist = td.force_vs_depth(plate, law, gamma=np.radians(90), depths=[0.0, 0.05])
>>> round(float(hist.force[-1, 1]), 3)     # alpha_z(0, 90 deg) * area * depth [N]
47.5
"""

from terradyn import (
    conventions,
    design,
    dynamics,
    experiments,
    fitting,
    forces3d,
    geometry,
    gravity,
    kinematics,
    laws,
    materials,
    simulate3d,
)
from terradyn.forces import element_stresses, resultants
from terradyn.material import Material
from terradyn.simulate import ForceHistory, force_vs_depth, simulate

__version__ = "0.1.0"

__all__ = [
    "ForceHistory",
    "Material",
    "__version__",
    "conventions",
    "design",
    "dynamics",
    "element_stresses",
    "experiments",
    "fitting",
    "force_vs_depth",
    "forces3d",
    "geometry",
    "gravity",
    "kinematics",
    "laws",
    "materials",
    "resultants",
    "simulate",
    "simulate3d",
]
