"""A sheepdog that stands still and claims the goal from its first tick: the world must refuse it."""
import sys

import herd


def make_law(scenario):
    def law(obs):
        return (0.0, 0.0), herd.Phase.DONE, 1
    return law


if __name__ == "__main__":
    sys.exit(herd.main(make_law, "a sheepdog that claims the goal at once", sheep=False))
