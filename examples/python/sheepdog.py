#!/usr/bin/env python3
"""A sheepdog for herd written in Python: the positioning and pushing laws and the phase logic
along the waypoints, from the method's own formulas. The path is herd's: the scenario's
waypoints (A* over the grid map, then the waypoint loop, computed by the module); the map tells
whether pbar can be stood on. Same options as herd-sheepdog:

    PYTHONPATH=build/python python3 examples/python/sheepdog.py --domain 206
"""
import sys

import herd
from plane import add, norm, scale, sub, unit


def dog_lambda(p_s, c_F, R):
    """Keeps the sheepdog off the formation: away from c_F while closer than 2R."""
    if norm(sub(p_s, c_F)) < 2.0 * R:
        return scale(-1.0, unit(sub(c_F, p_s)))
    return (0.0, 0.0)


def pbar(c_F, p_d, R):
    """Where the sheepdog stands to push c_F towards p_d."""
    return add(c_F, scale(2.0 * R, unit(sub(c_F, p_d))))


def positioning(p_s, c_F, p_d, R, k):
    mu = unit(sub(pbar(c_F, p_d, R), p_s))
    return scale(k, unit(add(mu, dog_lambda(p_s, c_F, R))))


def pushing(p_s, c_F, p_d, R, eta_bar, k):
    mu = scale(-1.0, unit(sub(p_d, p_s)))
    xi = scale(eta_bar, unit(sub(c_F, p_s)))
    return scale(k, unit(add(add(mu, xi), dog_lambda(p_s, c_F, R))))


class Sheepdog:
    """Positioning until it stands at pbar, then pushing until c_F reaches the waypoint."""

    def __init__(self, scenario):
        self.waypoints = scenario.waypoints
        self.goal, self.R, self.k = scenario.goal, scenario.R_F, scenario.max_speed
        self.c, self.map, self.stall_after = scenario.control, scenario.map, scenario.stall_after_s
        self.phase, self.waypoint, self.blocked_since = herd.Phase.POSITIONING, 1, -1.0
        self.last_tick = None

    def p_d(self):
        last = self.waypoint + 1 >= len(self.waypoints)
        return self.goal if last else self.waypoints[self.waypoint]

    def restore(self, phase, waypoint):
        self.phase = phase
        self.waypoint = min(max(waypoint, 1), len(self.waypoints) - 1)
        self.blocked_since = -1.0

    def advance(self, p_s, c_F, t):
        """The phase changes of this tick: waypoint reached, pbar reached, pbar blocked."""
        P = herd.Phase
        if self.phase == P.PUSHING and norm(sub(c_F, self.p_d())) < self.c.tol_waypoint:
            if self.waypoint + 1 >= len(self.waypoints):
                self.phase = P.DONE
                log(t, "goal reached")
            else:
                self.waypoint += 1
                self.phase = P.POSITIONING
                log(t, "waypoint reached; positioning towards waypoint %d" % self.waypoint)
        if self.phase == P.POSITIONING:
            target = pbar(c_F, self.p_d(), self.R)
            if self.map.is_blocked(target):
                self.blocked_since = t if self.blocked_since < 0.0 else self.blocked_since
                if t - self.blocked_since >= self.stall_after:
                    self.phase = P.STALLED
                    log(t, "stalled: pbar (%.2f, %.2f) cannot be stood on" % target)
            else:
                self.blocked_since = -1.0
            if self.phase == P.POSITIONING and norm(sub(p_s, target)) < self.c.tol_position:
                self.phase = P.PUSHING
                log(t, "pushing towards waypoint %d" % self.waypoint)

    def __call__(self, obs):
        # A restarted sheepdog, or a world resumed from its checkpoint, carries on from what the
        # world last heard.
        if self.last_tick is None or obs.tick <= self.last_tick:
            self.restore(obs.resume_phase, obs.resume_waypoint)
        self.last_tick = obs.tick
        p_s, c_F = obs.self, obs.c_F
        self.advance(p_s, c_F, obs.t)
        if self.phase == herd.Phase.POSITIONING:
            v = positioning(p_s, c_F, self.p_d(), self.R, self.k)
        elif self.phase == herd.Phase.PUSHING:
            v = pushing(p_s, c_F, self.p_d(), self.R, self.c.eta_bar, self.k)
        else:
            v = (0.0, 0.0)
        return v, self.phase, self.waypoint


def log(t, event):
    print("t=%.2f %s" % (t, event), file=sys.stderr)


def make_law(scenario):
    if scenario.strategy != "paper":
        print("sheepdog: this example drives the paper's strategy, not '%s'" % scenario.strategy, file=sys.stderr)
    print("sheepdog: %d waypoints, path %.2f m, R_F %.3f m" % (len(scenario.waypoints), scenario.path_length,
                                                             scenario.R_F), file=sys.stderr)
    return Sheepdog(scenario)


if __name__ == "__main__":
    sys.exit(herd.main(make_law, "a herd sheepdog whose laws are written in Python", sheep=False))
