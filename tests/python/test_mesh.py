"""msp.read_mesh, msp.inspect, msp.repair and the exceptions (docs/python.md)."""
import os
import subprocess
import tempfile
import unittest

import numpy as np

import msp
from support import data

TETRA_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


class ReadAndInspect(unittest.TestCase):
    def test_read_mesh_returns_the_arrays_of_the_file(self):
        V, F = msp.read_mesh(data("torus.obj"))
        self.assertEqual(V.shape, (2304, 3))
        self.assertEqual(F.shape, (4608, 3))
        self.assertEqual(V.dtype, np.float64)
        self.assertTrue(np.issubdtype(F.dtype, np.integer))
        self.assertEqual(F.min(), 0)
        self.assertEqual(F.max(), 2303)

    def test_inspect_gives_the_topology_of_a_file_and_of_its_arrays(self):
        r = msp.inspect(data("eight.off"))
        self.assertEqual(r["genus"], 2)
        self.assertEqual(r["euler_characteristic"], -2)
        self.assertTrue(r["valid"] and r["clean"])
        self.assertEqual(r["messages"], [])
        V, F = msp.read_mesh(data("eight.off"))
        a = msp.inspect(V, F)
        # Euler's formula on the arrays themselves: V - E + F.
        edges = {tuple(sorted(e)) for t in F for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
        self.assertEqual(a["euler_characteristic"], len(V) - len(edges) + len(F))
        for key in ("genus", "edges", "components", "boundary_loops", "orientable", "manifold"):
            self.assertEqual(a[key], r[key], key)

    def test_inspect_reports_defects_with_messages(self):
        V = np.vstack([TETRA_V, TETRA_V[:1]])  # vertex 4 duplicates vertex 0
        F = TETRA_F.copy()
        F[1] = [4, 1, 3]
        r = msp.inspect(V, F)
        self.assertFalse(r["clean"])
        self.assertEqual(r["defects"]["duplicate_vertices"], 1)
        self.assertTrue(any("duplicate" in m for m in r["messages"]))
        fixed = msp.inspect(V, F, repair=True)
        self.assertTrue(fixed["clean"])
        self.assertEqual(fixed["V"].shape, (4, 3))
        self.assertEqual(fixed["genus"], 0)

    def test_repair_welds_and_orients(self):
        V = np.vstack([TETRA_V, TETRA_V[:1]])
        F = TETRA_F.copy()
        F[1] = [4, 3, 1]  # the duplicate, and the face reversed
        V2, F2, info = msp.repair(V, F)
        self.assertEqual(info["welded_vertices"], 1)
        self.assertEqual(info["flipped_faces"], 1)
        self.assertEqual(V2.shape, (4, 3))
        self.assertEqual(info["vertex_map"][4], info["vertex_map"][0])
        self.assertTrue(msp.inspect(V2, F2)["clean"])


class Errors(unittest.TestCase):
    def test_a_missing_file_raises_msp_ioerror_naming_it(self):
        with self.assertRaises(msp.IOError) as c:
            msp.read_mesh("/nonexistent/mesh.obj")
        self.assertIsInstance(c.exception, OSError)
        self.assertIsInstance(c.exception, msp.Error)
        self.assertIn("/nonexistent/mesh.obj", str(c.exception))

    def test_a_garbage_file_raises_msp_ioerror(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.off")
            with open(path, "w") as f:
                f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n")  # truncated
            with self.assertRaises(msp.IOError) as c:
                msp.inspect(path)
            self.assertIn(path, str(c.exception))
            with self.assertRaises(msp.IOError):
                msp.atlas(path)

    def test_the_message_is_the_cli_message(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.obj")
            with open(path, "w") as f:
                f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")  # an index out of range
            with self.assertRaises(msp.IOError) as c:
                msp.atlas(path)
            cli = subprocess.run([os.environ["MSP_BINARY"], "atlas", path, "-q"], capture_output=True, text=True)
            self.assertEqual(cli.returncode, 3)
            self.assertEqual(cli.stderr.strip(), "msp atlas: error: " + str(c.exception))

    def test_bad_array_shapes_and_types_raise_invalid_input(self):
        with self.assertRaises(msp.InvalidInput) as c:
            msp.inspect(TETRA_V[:, :2], TETRA_F)
        self.assertIsInstance(c.exception, ValueError)
        self.assertIn("V must have shape (n, 3), got (4, 2)", str(c.exception))
        with self.assertRaisesRegex(msp.InvalidInput, r"F must hold integers"):
            msp.inspect(TETRA_V, TETRA_F.astype(float))
        with self.assertRaisesRegex(msp.InvalidInput, r"F\[3, 2\] = 9 is not a vertex index \(V has 4 rows\)"):
            F = TETRA_F.copy()
            F[3, 2] = 9
            msp.repair(TETRA_V, F)
        with self.assertRaisesRegex(msp.InvalidInput, "file name, or V"):
            msp.flow(TETRA_V)

    def test_an_unclean_surface_is_refused_like_the_cli_does(self):
        V = np.vstack([TETRA_V, TETRA_V[:1]])
        F = TETRA_F.copy()
        F[1] = [4, 1, 3]
        with self.assertRaisesRegex(msp.InvalidInput, r"\(V, F\): the mesh is not a clean surface:(.|\n)*run with --repair"):
            msp.flow(V, F)

    def test_bad_keyword_values_raise_invalid_input(self):
        with self.assertRaisesRegex(msp.InvalidInput, "scheme='ricci': not one of vertex-scaling, circle-packing, inversive-distance"):
            msp.flow(TETRA_V, TETRA_F, scheme="ricci")
        with self.assertRaisesRegex(msp.InvalidInput, "tol"):
            msp.atlas(TETRA_V, TETRA_F, tol=-1)
        with self.assertRaises(TypeError):  # options are keyword-only
            msp.flow(TETRA_V, TETRA_F, "yamabe")


if __name__ == "__main__":
    unittest.main()
