"""Draw docs/figures/conventions.png: Li's (beta, gamma) and the stress signs.

Run: python docs/figures/conventions.py
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

beta, gamma = np.radians(30), np.radians(45)
tangent = np.array([np.cos(beta), np.sin(beta)])
velocity = np.array([np.cos(gamma), -np.sin(gamma)])
normal = np.array([np.sin(beta), -np.cos(beta)])  # leading face: n . v > 0

figure, axis = plt.subplots(figsize=(6, 4.2))
axis.axhline(1.2, color="k", linestyle="--", linewidth=1)
axis.text(-1.45, 1.25, "free surface (z = surface_height)", fontsize=9)
axis.plot(*np.stack([-tangent, tangent]).T, color="tab:red", linewidth=5)
arrow = {"arrowstyle": "->", "linewidth": 1.5}
axis.annotate("", xy=velocity * 1.1, xytext=(0, 0), arrowprops={**arrow, "color": "k"})
axis.text(*(velocity * 1.15), "velocity\n(cos γ) e − (sin γ) z", fontsize=9)
axis.annotate("", xy=normal * 0.7, xytext=(0, 0), arrowprops={**arrow, "color": "tab:purple"})
axis.text(*(normal * 0.75 + [-0.75, -0.1]), "n (leading face)", color="tab:purple", fontsize=9)
axis.annotate("", xy=(-0.9, -1.0), xytext=(-1.3, -1.0), arrowprops={**arrow, "color": "0.3"})
axis.annotate("", xy=(-1.3, -0.6), xytext=(-1.3, -1.0), arrowprops={**arrow, "color": "0.3"})
axis.text(-0.88, -1.05, "e", fontsize=11)
axis.text(-1.35, -0.55, "z", fontsize=11)
angles = np.linspace(0, beta, 20)
axis.plot(0.55 * np.cos(angles), 0.55 * np.sin(angles), color="tab:red")
axis.text(0.6, 0.12, "β > 0", color="tab:red")
angles = np.linspace(0, -gamma, 20)
axis.plot(0.35 * np.cos(angles), 0.35 * np.sin(angles), color="k")
axis.plot([0, 0.8], [0, 0], color="0.6", linewidth=0.8)
axis.text(0.38, -0.2, "γ > 0", fontsize=10)
stress = np.array([-0.294, 0.734])  # generic law at (30, 45) deg: -alpha_x e + alpha_z z
axis.annotate("", xy=stress, xytext=(0, 0), arrowprops={**arrow, "color": "tab:blue"})
label = "stress / depth\n= α_z z − α_x e"
axis.text(*(stress + np.array([-0.9, 0.05])), label, color="tab:blue", fontsize=9)
axis.set_aspect("equal")
axis.set_xlim(-1.5, 2.0)
axis.set_ylim(-1.3, 1.4)
axis.axis("off")
axis.set_title("Li (2013) angles: β = 30°, γ = 45° (generic law: α_x = 0.294, α_z = 0.734)",
               fontsize=9)
figure.savefig(Path(__file__).with_suffix(".png"), dpi=130, bbox_inches="tight")
