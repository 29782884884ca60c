"""msp.hyperbolic_atlas and msp.teichmuller on the genus-2 'eight'."""
import os
import tempfile
import unittest

import numpy as np

import msp
from support import check_chart_transitions, corner_angles_hyperbolic, data


class HyperbolicAtlas(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = msp.hyperbolic_atlas(data("eight.off"))

    def test_area_is_minus_two_pi_chi(self):
        r = self.r
        self.assertTrue(r["ok"], r["message"])
        self.assertEqual(r["euler_characteristic"], -2)
        self.assertAlmostEqual(r["hyperbolic_area"], 4 * np.pi, delta=1e-8 * 4 * np.pi)
        # Independently: the triangles' angle defects (π − angle sum) from their hyperbolic lengths.
        angles = corner_angles_hyperbolic(r["edge_lengths"][r["face_edges"]])
        self.assertAlmostEqual((np.pi - angles.sum(axis=1)).sum(), 4 * np.pi, delta=1e-8)

    def test_klein_charts_and_projective_transitions(self):
        r = self.r
        self.assertEqual(r["verification"]["transition_group"], "projective")
        self.assertTrue(all(np.linalg.norm(r["klein_uv"], axis=2).max() < 1 for _ in [0]))
        for t in r["transitions"]:
            self.assertAlmostEqual(np.linalg.det(t["matrix"]), 1.0, delta=1e-8)
        check_chart_transitions(self, r, 1e-8)

    def test_generators_are_hyperbolic_isometries(self):
        r = self.r
        self.assertEqual(len(r["canonical_generators"]), 2)
        J = np.diag([1.0, 1.0, -1.0])
        for g in r["generators"]:
            self.assertAlmostEqual(np.linalg.det(g["sl2r"]), 1.0, delta=1e-9)
            self.assertGreater(abs(np.trace(g["sl2r"])), 2)
            L = g["lorentz"]
            np.testing.assert_allclose(L.T @ J @ L, J, atol=1e-8)  # preserves x² + y² − t²
            self.assertAlmostEqual(g["translation_length"], 2 * np.arccosh(abs(np.trace(g["sl2r"])) / 2), delta=1e-9)

    def test_side_pairings_satisfy_the_surface_relation(self):
        # The product of the side pairings around the cut disk's vertex cycle (the report's
        # relation_word: +(k+1) for g_k, -(k+1) for its inverse) is ±I in SL(2, R), here in NumPy.
        G = [g["sl2r"] for g in self.r["generators"]]
        word = self.r["report"]["relation_word"]
        self.assertEqual(len(word), 8)  # 4g letters for g = 2
        P = np.eye(2)
        for letter in word:
            M = G[abs(letter) - 1]
            P = P @ (M if letter > 0 else np.linalg.inv(M))
        self.assertLess(min(np.abs(P - np.eye(2)).max(), np.abs(P + np.eye(2)).max()), 1e-9)

    def test_files_are_written_and_bad_names_refused_first(self):
        with tempfile.TemporaryDirectory() as d:
            glb, svg = os.path.join(d, "klein.glb"), os.path.join(d, "tiling.svg")
            r = msp.hyperbolic_atlas(data("eight.off"), output=glb, picture=svg)
            self.assertEqual(r["files"], [glb, svg])
            with open(glb, "rb") as f:
                self.assertEqual(f.read(4), b"glTF")
            with open(svg) as f:
                self.assertIn("<svg", f.read(200))
            with self.assertRaisesRegex(msp.IOError, "unknown picture format"):
                msp.hyperbolic_atlas(data("eight.off"), picture=os.path.join(d, "x.png"))

    def test_report_carries_the_cli_keys(self):
        for key in ("generators", "relation_residual", "teichmuller", "transition_group", "hyperbolic_area"):
            self.assertIn(key, self.r["report"])
        self.assertLess(self.r["report"]["relation_residual"], 1e-8)


class Teichmuller(unittest.TestCase):
    def test_length_coordinates_and_spectrum(self):
        r = msp.teichmuller(data("eight.off"), count=10)
        self.assertEqual(r["genus"], 2)
        self.assertEqual(r["descriptor_of"], "surface")
        self.assertEqual(len(r["coordinates"]), 7)  # 6g − 5 for g = 2
        self.assertTrue((r["coordinates"] > 0).all())
        L = r["lengths"]
        self.assertEqual(len(L), 10)
        self.assertTrue((np.diff(L) >= 0).all())
        self.assertAlmostEqual(L[0], r["systole"], delta=1e-12)

    def test_a_surface_with_boundary_is_described_by_its_double(self):
        r = msp.teichmuller(data("eight.hole.off"), count=5)
        self.assertEqual((r["genus"], r["boundary_loops"], r["descriptor_of"]), (2, 1, "double"))
        self.assertEqual(r["double"]["double_genus"], 4)  # 2g + r - 1
        self.assertEqual(len(r["coordinates"]), 9)  # 6g - 6 + 3r
        self.assertTrue((r["coordinates"] > 0).all())

    def test_a_torus_is_refused(self):
        with self.assertRaisesRegex(msp.InvalidInput, "chi|χ|Euler"):
            msp.teichmuller(data("torus.obj"))


if __name__ == "__main__":
    unittest.main()
