"""The omnilrf Python module: solvers, errors as exceptions with the CLI's text, trajectories, APE
and RPE against a hand computation, and (with numpy) a match on N x 2 arrays. Stdlib + numpy."""
import math
import os
import sys
import tempfile
import unittest

import omnilrf

try:
    import numpy as np
except ImportError:  # the module itself needs numpy only for arrays
    np = None


def scratch_base():
    """$OMNILRF_TEST_TMP (set by CTest; created here) or the system temp folder."""
    base = os.environ.get("OMNILRF_TEST_TMP")
    if base:
        os.makedirs(base, exist_ok=True)
    return base


class Module(unittest.TestCase):
    def test_lists_the_registered_solvers(self):
        names = omnilrf.solvers()
        self.assertGreaterEqual(len(names), 10)
        self.assertIn("icp-point", names)
        keys = [o["key"] for o in omnilrf.solver_options("pso")]
        self.assertTrue(keys)

    def test_errors_are_exceptions_with_one_line(self):
        with self.assertRaises(omnilrf.InvalidOptions) as e:
            omnilrf.create_matcher("no-such-solver")
        self.assertIn("unknown solver 'no-such-solver'", str(e.exception))
        self.assertNotIn("\n", str(e.exception))
        self.assertTrue(issubclass(omnilrf.DataError, omnilrf.Error))
        self.assertTrue(issubclass(omnilrf.Error, RuntimeError))
        with self.assertRaises(omnilrf.DataError) as e:
            omnilrf.read_trajectory("/nonexistent/t.tum")
        self.assertIn("/nonexistent/t.tum", str(e.exception))

    def test_tum_round_trip_and_ape_rpe_by_hand(self):
        if np is None:
            self.skipTest("numpy not installed")
        ref = np.array([[0.0, 0, 0, 0], [1.0, 1, 0, 0], [2.0, 2, 0, 0]])
        est = ref.copy()
        est[:, 2] += [0.0, 0.3, 0.4]  # y errors 0, 0.3, 0.4
        path = os.path.join(tempfile.mkdtemp(dir=scratch_base()), "e.tum")
        omnilrf.write_trajectory(path, est)
        back = omnilrf.read_trajectory(path)
        self.assertTrue(np.allclose(back, est, atol=1e-9))
        ape = omnilrf.ape(ref, path)
        self.assertEqual(ape["pairs"], 3)
        self.assertAlmostEqual(ape["translation_m"]["rmse"], math.sqrt((0.09 + 0.16) / 3), 12)
        self.assertAlmostEqual(ape["translation_m"]["max"], 0.4, 12)
        self.assertAlmostEqual(ape["translation_m"]["median"], 0.3, 12)
        rpe = omnilrf.rpe(ref, est)  # 1 frame: relative y errors 0.3, 0.1
        self.assertEqual(rpe["pairs"], 2)
        self.assertAlmostEqual(rpe["translation_m"]["mean"], 0.2, 9)

    def test_match_recovers_a_small_offset(self):
        if np is None:
            self.skipTest("numpy not installed")
        t = np.linspace(0, 2 * np.pi, 240, endpoint=False)
        ref = np.c_[3 * np.cos(t), 2 * np.sin(t) + 0.4 * np.cos(3 * t)]
        x, y, th = 0.1, -0.05, 0.03
        c, s = math.cos(th), math.sin(th)
#source points = pose ^ -1 applied to the reference
        src = (ref - [x, y]) @ np.array([[c, -s], [s, c]])
        result = omnilrf.create_matcher("icp-line").match(ref, src, (0, 0, 0))
        for k in ("pose", "cost", "initial_cost", "iterations", "evaluations", "converged",
                  "termination", "message", "wall_time_seconds"):
            self.assertIn(k, result)
        px, py, pth = result["pose"]
        self.assertAlmostEqual(px, x, 2)
        self.assertAlmostEqual(py, y, 2)
        self.assertAlmostEqual(pth, th, 2)
        with self.assertRaises(omnilrf.InvalidInput) as e:
            omnilrf.match(ref[:, 0], src)
        self.assertIn("N x 2", str(e.exception))


if __name__ == "__main__":
    result = unittest.main(exit=False).result
    sys.exit(0 if result.wasSuccessful() else 1)
