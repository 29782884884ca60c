"""msp.fit: a Powell–Sabin spline reproduces a plane exactly; evaluation, tessellation, export."""
import os
import tempfile
import unittest

import numpy as np

import msp
from support import data, plane_grid


class PlaneFit(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.V, cls.F, cls.normal, cls.offset = plane_grid()
        cls.fit = msp.fit(cls.V, cls.F, domain_vertices=120, no_baseline=True)

    def distance_to_plane(self, P):
        return np.abs(P @ self.normal - self.offset)

    def test_fit_reproduces_the_plane(self):
        f = self.fit
        self.assertTrue(f.ok, f.message)
        self.assertEqual(f.scheme, "powell-sabin")
        # The plane is reproduced as a set: every control point, hence the whole spline, lies on it
        # (measured 1e-14). The parametric error (scan vertex vs s at its parameter) is not zero:
        # it is the in-plane error of the decimated domain's parameterisation (measured 3.4e-6).
        self.assertLess(self.distance_to_plane(f.control_points).max(), 1e-12)
        self.assertLess(f.report["rms_error"], 1e-4)

    def test_tessellation_lies_on_the_plane(self):
        V, F = self.fit.tessellate()
        self.assertEqual(F.shape[1], 3)
        self.assertLess(self.distance_to_plane(V).max(), 1e-12)
        V2, F2 = self.fit.tessellate(subdivisions=2)
        self.assertLess(len(F2), len(F))
        self.assertLess(self.distance_to_plane(V2).max(), 1e-9)

    def test_evaluation_at_chart_coordinates(self):
        chart = self.fit.charts[0]
        centres = chart["uv"].mean(axis=1)
        e = self.fit.evaluate(0, centres)
        self.assertTrue(e["inside"].all())
        self.assertLess(self.distance_to_plane(e["position"]).max(), 1e-12)
        # the tangents lie in the plane and the normal is the plane's
        self.assertLess(np.abs(e["du"] @ self.normal).max(), 1e-9)
        self.assertLess((1 - np.abs(e["normal"] @ self.normal)).max(), 1e-9)
        far = self.fit.evaluate(0, np.array([1e6, 1e6]))
        self.assertFalse(far["inside"])
        self.assertTrue(np.isnan(far["position"]).all())
        with self.assertRaises(msp.InvalidInput):
            self.fit.evaluate(0, np.zeros((4, 3)))

    def test_export(self):
        with tempfile.TemporaryDirectory() as d:
            glb = os.path.join(d, "plane.glb")
            self.assertEqual(self.fit.export(glb)["file"], glb)
            self.assertGreater(os.path.getsize(glb), 1000)
            step = self.fit.export(os.path.join(d, "plane.step"))
            self.assertGreater(step["faces"], 0)
            self.assertTrue(step["spline_exact"])
            self.assertTrue(os.path.exists(os.path.join(d, "plane.step")))
            with self.assertRaisesRegex(msp.InvalidInput, "the output must end in .glb, .gltf, .step, .stp, .igs or .iges"):
                self.fit.export(os.path.join(d, "plane.xyz"))


class GenusTwoFit(unittest.TestCase):
    def test_a_closed_surface_fits_close(self):
        f = msp.fit(data("eight.off"), domain_vertices=300, no_baseline=True)
        self.assertTrue(f.ok, f.message)
        self.assertLess(f.report["rms_error"], 5e-3)
        self.assertTrue(f.report["watertight"])
        V, F = f.tessellate()
        self.assertEqual(msp.inspect(V, F)["genus"], 2)

    def test_bad_options_raise(self):
        with self.assertRaisesRegex(msp.InvalidInput, "scheme='bezier'"):
            msp.fit(data("eight.off"), scheme="bezier")
        with self.assertRaisesRegex(msp.InvalidInput, "--grid-fairing applies to --scheme dms only"):
            msp.fit(data("eight.off"), grid_fairing=True)


if __name__ == "__main__":
    unittest.main()
