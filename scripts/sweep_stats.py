"""The statistics of a herd sweep's tables and plots: spread of a figure over seeds, success rate.

A cell's figure is given as its median with its interquartile range (linear interpolation
between order statistics, as numpy's default) when it has at least 5 values, and with its
minimum and maximum below that, where quartiles of 2-4 values say little.  A success rate
comes with its 95 % Wilson score interval, which stays inside [0, 1] and is not empty at
0/n or n/n, unlike the normal approximation.
"""

import math

MIN_FOR_IQR = 5
Z95 = 1.959963984540054  # the 97.5 % quantile of the standard normal


def quantile(values, q):
    """The q-quantile (0 <= q <= 1) of the values, by linear interpolation; None when empty."""
    xs = sorted(v for v in values if v is not None)
    if not xs:
        return None
    if not 0.0 <= q <= 1.0:
        raise ValueError("quantile: q must lie in [0, 1], got %r" % q)
    pos = q * (len(xs) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def spread(values):
    """(median, low, high, kind): kind "iqr" (low, high the quartiles) from MIN_FOR_IQR values,
    "range" (min, max) below; None when there is no value."""
    xs = [v for v in values if v is not None]
    if not xs:
        return None
    if len(xs) >= MIN_FOR_IQR:
        return (quantile(xs, 0.5), quantile(xs, 0.25), quantile(xs, 0.75), "iqr")
    return (quantile(xs, 0.5), min(xs), max(xs), "range")


def wilson(successes, n, z=Z95):
    """The Wilson score interval (low, high) of a success rate successes/n; None when n is 0."""
    if n <= 0:
        return None
    if not 0 <= successes <= n:
        raise ValueError("wilson: successes must lie in [0, n], got %r of %r" % (successes, n))
    p = successes / float(n)
    z2 = z * z
    centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n)
    half = z * math.sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def fmt_spread(s, spec):
    """'median [low, high]' (the kind is said in the table's header), '-' when there is none."""
    if s is None:
        return "-"
    med, lo, hi, _ = s
    if lo == hi:
        return spec % med
    return "%s [%s, %s]" % (spec % med, spec % lo, spec % hi)


def fmt_rate(successes, n):
    """'80 % (8/10) [49, 94]': the rate, the counts and the Wilson interval in per cent."""
    w = wilson(successes, n)
    if w is None:
        return "-"
    return "%.0f %% (%d/%d) [%.0f, %.0f]" % (100.0 * successes / n, successes, n, 100 * w[0], 100 * w[1])
