#!/usr/bin/env python3
"""A sheep for herd written in Python: the coleader/first-follower and follower laws (and the
leader's), from the method's own formulas, not herd's C++ law. Same options as herd-sheep:

    PYTHONPATH=build/python python3 examples/python/sheep.py --id 4 --domain 206
"""
import sys

import herd
from plane import add, circle_intersections, cross, norm, scale, sub, unit


def beta(e, eps_d):
    """0 inside the dead band |e| <= eps_d, a linear ramp up to 2 eps_d, then 1."""
    a = abs(e)
    if a <= eps_d:
        return 0.0
    if a < 2.0 * eps_d:
        return (a - eps_d) / eps_d
    return 1.0


def one_dof(p_i, p_j, d_ij, psi, eps_d, v_max):
    """Coleader or first follower: keep d_ij to target j, pushed by psi."""
    to_j = sub(p_j, p_i)
    e = norm(to_j) - d_ij
    sign = 1.0 if e > 0.0 else (-1.0 if e < 0.0 else 0.0)
    s = add(scale(beta(e, eps_d), scale(sign, unit(to_j))), psi)
    return scale(v_max * min(1.0, norm(s)), unit(s))


def follower_target(p_j, d_ij, p_l, d_il, side):
    """Where an ordinary follower stands: on C(p_j, d_ij) and C(p_l, d_il), on its side of j -> l."""
    points = circle_intersections(p_j, d_ij, p_l, d_il)
    if points:
        return points[0] if side >= 0 else points[1]
    total = d_ij + d_il
    fraction = d_ij / total if total > 0.0 else 0.5
    return add(p_j, scale(fraction, sub(p_l, p_j)))


def follower(p_i, target, eps_f, v_max):
    to_target = sub(target, p_i)
    return scale(v_max * min(1.0, norm(to_target) / eps_f), unit(to_target))


def make_law(scenario):
    """The law of this sheep, from its targets (out-edges) in the scenario."""
    targets = scenario.targets          # [(j, d_ij)]
    c = scenario.control
    v_max = scenario.max_speed
    side = 1
    if len(targets) == 2:               # the side of j -> l this follower holds in the shape
        shape = scenario.shape
        p_i, p_j, p_l = shape[scenario.id], shape[targets[0][0]], shape[targets[1][0]]
        side = 1 if cross(sub(p_l, p_j), sub(p_i, p_j)) >= 0.0 else -1
    print("sheep %d is a %s (Python law)" % (scenario.id, scenario.role), file=sys.stderr)

    def law(obs):
        # psi: the push away from the sheepdog, felt only when it is sensed (with c_F).
        psi = scale(c.eta, unit(sub(obs.c_F, obs.sheepdog))) if obs.sheepdog else (0.0, 0.0)
        seen = dict(obs.neighbours)
        if any(j not in seen for j, _ in targets):
            return (0.0, 0.0)           # a target out of sight: stand still
        if not targets:
            return scale(v_max, psi)    # leader
        if len(targets) == 1:
            (j, d), = targets
            return one_dof(obs.self, seen[j], d, psi, c.eps_d, v_max)
        (j, d_j), (l, d_l) = targets
        return follower(obs.self, follower_target(seen[j], d_j, seen[l], d_l, side), c.eps_f, v_max)

    return law


if __name__ == "__main__":
    sys.exit(herd.main(make_law, "a herd sheep whose law is written in Python"))
