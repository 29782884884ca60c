"""msp.flow: the flat metric, checked against Gauss–Bonnet computed here from its edge lengths."""
import unittest

import numpy as np

import msp
from support import corner_angles_euclidean, data, vertex_curvature


class Flow(unittest.TestCase):
    def check_metric(self, r, chi):
        self.assertTrue(r["ok"], r["message"])
        lengths = r["edge_lengths"][r["face_edges"]]
        angles = corner_angles_euclidean(lengths)
        K = vertex_curvature(r["triangles"], angles, len(r["vertices"]))
        # Gauss–Bonnet: the angle defects sum to 2πχ; every vertex meets its target curvature.
        self.assertAlmostEqual(K.sum(), 2 * np.pi * chi, delta=1e-8)
        self.assertLess(np.abs(K - r["target_curvature"]).max(), 1e-8)
        self.assertLess(r["max_curvature_error"], 1e-10)
        self.assertEqual(r["report"]["converged"], r["ok"])
        self.assertEqual(r["report"]["iterations"], r["iterations"])
        self.assertEqual(r["report"]["euler_characteristic"], chi)
        return K

    def test_torus_is_flat_everywhere(self):
        r = msp.flow(data("torus.obj"))
        K = self.check_metric(r, 0)
        self.assertLess(np.abs(K).max(), 1e-8)
        self.assertEqual(r["report"]["singular_vertices"], [])
        self.assertEqual(r["report"]["mesh"], data("torus.obj"))

    def test_genus_two_carries_minus_four_pi_at_one_vertex(self):
        V, F = msp.read_mesh(data("eight.off"))
        r = msp.flow(V, F)
        K = self.check_metric(r, -2)
        cone = r["report"]["singular_vertices"][0]["vertex"]
        self.assertAlmostEqual(K[cone], -4 * np.pi, delta=1e-8)
        self.assertLess(np.abs(np.delete(K, cone)).max(), 1e-8)
        self.assertEqual(r["report"]["mesh"], "(V, F)")

    def test_an_iteration_budget_too_small_is_reported_not_raised(self):
        r = msp.flow(data("eight.off"), max_iterations=1)
        self.assertFalse(r["ok"])
        self.assertTrue(r["message"])
        self.assertEqual(r["report"]["stop_reason"], "max_iterations")


if __name__ == "__main__":
    unittest.main()
