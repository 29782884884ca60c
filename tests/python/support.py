"""Shared helpers of the Python tests: the bundled meshes and independent geometry."""
import os

import numpy as np

DATA = os.environ.get("MSP_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))


def data(name):
    return os.path.join(DATA, name)


def corner_angles_euclidean(lengths):
    """Angles of triangles with side lengths l[:, c] (side c joins corners c and c+1): angle at corner c."""
    a, b, c = lengths[:, 0], lengths[:, 1], lengths[:, 2]
    # corner 0 lies between sides 0 and 2, opposite side 1; corner 1 between 0 and 1 (opposite 2); corner 2 opposite 0
    def angle(adj1, adj2, opp):
        return np.arccos(np.clip((adj1**2 + adj2**2 - opp**2) / (2 * adj1 * adj2), -1, 1))
    return np.stack([angle(a, c, b), angle(a, b, c), angle(b, c, a)], axis=1)


def corner_angles_hyperbolic(lengths):
    """The same for hyperbolic triangles (hyperbolic law of cosines)."""
    a, b, c = lengths[:, 0], lengths[:, 1], lengths[:, 2]
    def angle(adj1, adj2, opp):
        return np.arccos(np.clip((np.cosh(adj1) * np.cosh(adj2) - np.cosh(opp)) / (np.sinh(adj1) * np.sinh(adj2)), -1, 1))
    return np.stack([angle(a, c, b), angle(a, b, c), angle(b, c, a)], axis=1)


def vertex_curvature(triangles, angles, n_vertices):
    """2π minus the angle sum at every vertex (closed surfaces)."""
    total = np.zeros(n_vertices)
    np.add.at(total, triangles.ravel(), angles.ravel())
    return 2 * np.pi - total


def plane_grid(n=21, a=0.3, b=-0.2, c=0.5):
    """A triangulated square [0, 1]² lifted to the plane z = a x + b y + c: V, F, normal, offset."""
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    V = np.stack([x.ravel(), y.ravel(), (a * x + b * y + c).ravel()], axis=1)
    F = []
    for i in range(n - 1):
        for j in range(n - 1):
            k = i * n + j
            F += [[k, k + 1, k + n + 1], [k, k + n + 1, k + n]]
    normal = np.array([a, b, -1.0]) / np.linalg.norm([a, b, -1.0])
    return V, np.array(F), normal, -c / np.linalg.norm([a, b, -1.0])


def check_chart_transitions(test, result, tol):
    """Every transition maps chart a's coordinates of each overlap face onto chart b's (homogeneously)."""
    charts = result["charts"]
    local = [{int(f): k for k, f in enumerate(c["faces"])} for c in charts]
    worst = 0.0
    for t in result["transitions"]:
        a, b = t["charts"]
        M = t["matrix"]
        for f in t["faces"]:
            ua = charts[a]["uv"][local[a][int(f)]]
            ub = charts[b]["uv"][local[b][int(f)]]
            h = np.hstack([ua, np.ones((3, 1))]) @ M.T
            worst = max(worst, np.abs(h[:, :2] / h[:, 2:] - ub).max() / max(charts[b]["diameter"], 1e-300))
    test.assertLess(worst, tol)
    return worst
