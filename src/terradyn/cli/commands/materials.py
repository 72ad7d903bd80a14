"""``terradyn materials``: the built-in materials, their sources and measured ranges."""

from __future__ import annotations

import numpy as np

from terradyn import materials


def register(subparsers):
    parser = subparsers.add_parser(
        "materials",
        help="list the built-in materials and their sources",
        description="List the built-in materials, their vertical scale alpha_z(0, 90 deg), "
        "where their coefficients come from, the range they were measured on ('not "
        "published' where the source gives none; a prediction outside it warns) and "
        "whether they carry an ensemble (the uncertainty of a fit).",
    )
    parser.set_defaults(handler=run)


def _ensemble_text(material):
    ensemble = material.ensemble
    if ensemble is None:
        return "ensemble: none"
    if ensemble.method == "covariance":
        return "ensemble: coefficient covariance"
    return f"ensemble: {ensemble.size} {ensemble.method} members"


def run(args):
    for name, summary, citation in materials.describe():
        material = materials.get(name)
        scale = material.alpha(0.0, np.pi / 2)[1] / 1e6
        print(f"{name:16s} alpha_z(0,90deg) = {scale:.3f} N/cm^3  {summary}")
        print(f"{'':16s} source: {citation}")
        measured = "not published" if material.validity is None else material.validity.describe()
        print(f"{'':16s} measured: {measured}; {_ensemble_text(material)}")
