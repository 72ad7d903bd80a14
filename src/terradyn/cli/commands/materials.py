"""``terradyn materials``: the built-in materials and their sources."""

from __future__ import annotations

import numpy as np

from terradyn import materials


def register(subparsers):
    parser = subparsers.add_parser(
        "materials",
        help="list the built-in materials and their sources",
        description="List the built-in materials, their vertical scale alpha_z(0, 90 deg) "
        "and where their coefficients come from.",
    )
    parser.set_defaults(handler=run)


def run(args):
    for name, summary, citation in materials.describe():
        scale = materials.get(name).alpha(0.0, np.pi / 2)[1] / 1e6
        print(f"{name:16s} alpha_z(0,90deg) = {scale:.3f} N/cm^3  {summary}")
        print(f"{'':16s} source: {citation}")
