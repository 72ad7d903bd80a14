"""Draw docs/figures/shape_classes.png: one member of each shape class.

Run from the repository root: ``PYTHONPATH=src python docs/figures/shape_classes.py``.
"""

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from terradyn.design import default_family
from terradyn.design.shape_classes import shape_classes

family = default_family()
picks = {
    "thin flat": 0,
    "tub": 7775,
    "wedge": 2143,
    "wedge (small extra dip)": 182,
    "bowl": family.index_of([0.02, 0.025, 0.03, 0.025, 0.02]),
    "wavy": 6665,
}
fig, axes = plt.subplots(1, len(picks), figsize=(15, 2.2))
x = np.linspace(0, family.length, 301)
for ax, (name, index) in zip(axes, picks.items(), strict=True):
    depths = family.control_depths([index])
    z = family.bottom_heights(depths, x)[0]
    ax.fill_between(x * 100, z * 100, 0, color="0.8")
    ax.plot(x * 100, z * 100, "k")
    ax.plot(family.knots * 100, -family.full_control_depths(depths)[0] * 100, "o", ms=3)
    kind = shape_classes(family, depths)[0]
    ax.set_title(f"{name}: shape {index} -> {kind}", fontsize=8)
    ax.set_aspect("equal")
    ax.set_ylim(-3.3, 0.3)
    ax.set_xlabel("x [cm]")
axes[0].set_ylabel("z [cm]")
fig.tight_layout()
fig.savefig("docs/figures/shape_classes.png", dpi=90)
