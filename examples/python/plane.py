"""Plane geometry for the example laws: points are (x, y) tuples of floats.

The arithmetic is herd's own (common/src/geometry.cpp, laws.cpp), operation for operation, so
that a Python law commands the very same doubles as the built-in one.
"""
import math


def add(a, b):
    return (a[0] + b[0], a[1] + b[1])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1])


def scale(k, a):
    return (k * a[0], k * a[1])


def norm(a):
    # sqrt(x^2 + y^2) as Eigen's norm() computes it; math.hypot rounds differently.
    return math.sqrt(a[0] * a[0] + a[1] * a[1])


def unit(a):
    """a / |a|, or (0, 0) when |a| < 1e-12: no law ever yields NaN."""
    n = norm(a)
    if not n >= 1e-12:
        return (0.0, 0.0)
    return (a[0] / n, a[1] / n)


def cross(a, b):
    """z of (a, 0) x (b, 0): > 0 when b is left of a."""
    return a[0] * b[1] - a[1] * b[0]


def circle_intersections(a, ra, b, rb):
    """The points where circles C(a, ra) and C(b, rb) meet, left of a -> b first; None if they do not."""
    ab = sub(b, a)
    d = norm(ab)
    if d < 1e-12:
        return None
    tol = 1e-12 * max(1.0, ra, rb)
    if d > ra + rb + tol or d < abs(ra - rb) - tol:
        return None
    along = (d * d + ra * ra - rb * rb) / (2.0 * d)
    h = math.sqrt(max(0.0, ra * ra - along * along))
    u = (ab[0] / d, ab[1] / d)
    left = (-u[1], u[0])
    base = add(a, scale(along, u))
    return add(base, scale(h, left)), sub(base, scale(h, left))
