"""The affine atlas of a surface and a manifold spline fitted to it, from Python.

    python3 examples/python/atlas_and_fit.py data/torus.obj
(with the build's python/ folder on PYTHONPATH). Exits 1 if the atlas or the fit fails.
"""
import sys

import numpy as np

import msp

V, F = msp.read_mesh(sys.argv[1])
atlas = msp.atlas(V, F)
print(f"{len(V)} vertices, genus {atlas['report']['genus']}: {len(atlas['charts'])} charts, "
      f"{len(atlas['transitions'])} transitions ({atlas['verification']['transition_group']}), "
      f"max residual {atlas['verification']['max_transition_residual']:.2g}")
worst = max(abs(np.linalg.det(t["matrix"]) - 1) for t in atlas["transitions"])
print(f"largest |det - 1| of a transition: {worst:.2g}")

fit = msp.fit(V, F, domain_vertices=400, no_baseline=True)
S, T = fit.tessellate()
print(f"{fit.scheme} spline: {len(fit.control_points)} control points, rms {fit.report['rms_error']:.3g} of the "
      f"diagonal; tessellation {len(S)} vertices, {len(T)} triangles")
centre = fit.charts[0]["uv"][0].mean(axis=0)
print("s(chart 0, centre of its first face) =", fit.evaluate(0, centre)["position"])
sys.exit(0 if atlas["ok"] and fit.ok else 1)
