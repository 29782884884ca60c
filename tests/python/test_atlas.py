"""msp.atlas: charts, transitions as NumPy arrays, and the verification of `msp atlas --json`."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import msp
from support import check_chart_transitions, data


class TorusAtlas(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = msp.atlas(data("torus.obj"))

    def test_it_verifies(self):
        self.assertTrue(self.r["ok"], self.r["message"])
        self.assertEqual(self.r["verification"]["transition_group"], "translation")

    def test_transitions_are_translations(self):
        self.assertGreater(len(self.r["transitions"]), 0)
        for t in self.r["transitions"]:
            M = t["matrix"]
            self.assertEqual(M.shape, (3, 3))
            self.assertAlmostEqual(np.linalg.det(M), 1.0, delta=1e-9)
            np.testing.assert_allclose(M[:2, :2], np.eye(2), atol=1e-9)
            np.testing.assert_allclose(M[2], [0, 0, 1], atol=0)

    def test_transitions_map_the_chart_coordinates(self):
        check_chart_transitions(self, self.r, 1e-9)

    def test_charts_are_isometric_to_the_metric(self):
        # The flat metric's lengths are the chart coordinates' edge lengths (no singular vertex here).
        m = msp.flow(data("torus.obj"))
        lengths = m["edge_lengths"][m["face_edges"]]
        chart = self.r["charts"][0]
        uv = chart["uv"]
        measured = np.linalg.norm(uv[:, [1, 2, 0]] - uv, axis=2)
        np.testing.assert_allclose(measured, lengths[chart["faces"]], rtol=1e-8)

    def test_deck_transformations_are_translations(self):
        self.assertEqual(len(self.r["deck_transformations"]), 2)
        for M in self.r["deck_transformations"]:
            np.testing.assert_allclose(M[:2, :2], np.eye(2), atol=1e-9)


class AtlasFiles(unittest.TestCase):
    def test_gltf_and_picture_are_written(self):
        with tempfile.TemporaryDirectory() as d:
            glb, svg = os.path.join(d, "atlas.glb"), os.path.join(d, "domain.svg")
            r = msp.atlas(data("torus.obj"), output=glb, picture=svg, checker=10, tiles=1)
            self.assertEqual(r["files"], [glb, svg])
            with open(glb, "rb") as f:
                head = f.read(20 + 4096)
            self.assertEqual(head[:4], b"glTF")
            self.assertIn(b"TEXCOORD_0", head)  # the chart coordinates
            with open(svg) as f:
                self.assertIn("<svg", f.read(200))

    def test_a_bad_output_name_is_refused(self):
        with self.assertRaisesRegex(msp.IOError, r"x\.png: unknown output format \(expected \.glb, \.gltf or \.obj\)"):
            msp.atlas(data("torus.obj"), output="x.png")
        with self.assertRaisesRegex(msp.InvalidInput, "tiles"):
            msp.atlas(data("torus.obj"), tiles=9)


class AtlasAgainstTheCli(unittest.TestCase):
    def test_the_report_has_the_keys_and_values_of_the_cli(self):
        mesh = data("eight.off")
        r = msp.atlas(mesh)
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "atlas.json")
            subprocess.run([os.environ["MSP_BINARY"], "atlas", mesh, "--json", out, "-q"], check=True,
                           stdout=subprocess.DEVNULL)
            with open(out) as f:
                cli = json.load(f)
        self.assertEqual(set(r["report"]), set(cli))
        for key in r["verification"]:
            self.assertIn(key, cli)
        for key in ("genus", "transition_group", "singular_vertex", "ok", "boundary_word"):
            self.assertEqual(r["report"][key], cli[key], key)
        self.assertEqual(len(r["transitions"]), len(cli["transitions"]))
        for t, c in zip(r["transitions"], cli["transitions"]):
            np.testing.assert_allclose(t["matrix"], np.array(c["matrix"]), atol=1e-12)


class GenusTwoAtlas(unittest.TestCase):
    def test_transitions_are_rotations_and_map_the_charts(self):
        r = msp.atlas(data("eight.off"))
        self.assertTrue(r["ok"], r["message"])
        self.assertGreaterEqual(r["singular_vertex"], 0)
        for t in r["transitions"]:
            R = t["matrix"][:2, :2]
            np.testing.assert_allclose(R.T @ R, np.eye(2), atol=1e-9)
            self.assertAlmostEqual(np.linalg.det(R), 1.0, delta=1e-9)
        check_chart_transitions(self, r, 1e-9)


if __name__ == "__main__":
    unittest.main()
