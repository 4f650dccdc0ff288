"""A law that answers with numpy arrays, then raises: the agent must leave with exit 3."""
import sys

import numpy as np

import herd


def make_law(scenario):
    def law(obs):
        if obs.tick >= 30:
            raise ZeroDivisionError("this law fails at tick %d" % obs.tick)
        return np.zeros(2)
    return law


if __name__ == "__main__":
    sys.exit(herd.main(make_law, "a law that fails"))
