#!/usr/bin/python3
"""Unit tests of scripts/sweep_stats.py: the Wilson interval and the quartiles of a sweep's tables."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import sweep_stats as st  # noqa: E402


class Wilson(unittest.TestCase):
    def test_reference_values(self):
        # Wilson (1927) / Newcombe (1998) table: 8 of 10 -> [0.490, 0.943]; 0 of 10 -> [0, 0.278].
        lo, hi = st.wilson(8, 10)
        self.assertAlmostEqual(lo, 0.4902, places=4)
        self.assertAlmostEqual(hi, 0.9433, places=4)
        lo, hi = st.wilson(0, 10)
        self.assertEqual(lo, 0.0)
        self.assertAlmostEqual(hi, 0.2775, places=4)

    def test_all_successes_is_not_a_point(self):
        lo, hi = st.wilson(10, 10)
        self.assertAlmostEqual(lo, 0.7225, places=4)
        self.assertAlmostEqual(hi, 1.0, places=12)

    def test_narrows_with_more_runs(self):
        a = st.wilson(5, 10)
        b = st.wilson(50, 100)
        self.assertLess(b[1] - b[0], a[1] - a[0])
        self.assertAlmostEqual((a[0] + a[1]) / 2, 0.5)

    def test_no_run_and_bad_counts(self):
        self.assertIsNone(st.wilson(0, 0))
        with self.assertRaises(ValueError):
            st.wilson(3, 2)


class Spread(unittest.TestCase):
    def test_quartiles_interpolate(self):
        xs = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
        self.assertAlmostEqual(st.quantile(xs, 0.25), 3.25)
        self.assertAlmostEqual(st.quantile(xs, 0.5), 5.5)
        self.assertAlmostEqual(st.quantile(xs, 0.75), 7.75)
        self.assertEqual(st.quantile([4.0], 0.25), 4.0)
        self.assertIsNone(st.quantile([], 0.5))

    def test_iqr_from_five_values_range_below(self):
        self.assertEqual(st.spread([5, 1, 4, 2, 3]), (3, 2, 4, "iqr"))
        self.assertEqual(st.spread([7, 1, 4, 100]), (5.5, 1, 100, "range"))
        self.assertEqual(st.spread([None, 2.0]), (2.0, 2.0, 2.0, "range"))
        self.assertIsNone(st.spread([None]))

    def test_outlier_moves_range_not_iqr(self):
        base = [10, 11, 12, 13, 14, 15, 16, 17]
        a = st.spread(base)
        b = st.spread(base[:-1] + [1000])
        self.assertEqual(a[0], b[0])
        self.assertAlmostEqual(a[2], b[2])

    def test_formats(self):
        self.assertEqual(st.fmt_spread((58.1, 58.1, 58.1, "range"), "%.1f"), "58.1")
        self.assertEqual(st.fmt_spread((3, 2, 4, "iqr"), "%.1f"), "3.0 [2.0, 4.0]")
        self.assertEqual(st.fmt_rate(8, 10), "80 % (8/10) [49, 94]")
        self.assertEqual(st.fmt_rate(0, 0), "-")


if __name__ == "__main__":
    unittest.main()
