"""herd agents in Python: join a run, answer each observation with a velocity.

    agent = herd.join(id=4, domain=206)          # waits for the world's scenario
    law = make_law(agent.scenario)               # your code: observation -> (vx, vy)
    sys.exit(agent.run(law))                     # until the world ends the run

herd.main(make_law) does all three with the command line of herd-sheep (--id, --domain,
--run-id, ...) and herd's exit statuses.
"""
import argparse
import os
import sys


def _find_profiles():
    # The QoS profiles travel with the build (build/share/herd) or the install (PREFIX/share/herd);
    # a process that is not one of herd's binaries must be told where they are.
    if os.environ.get("HERD_PROFILES"):
        return
    here = os.path.dirname(os.path.abspath(__file__))
    for up in (2, 4, 5):
        candidate = os.path.join(here, *([os.pardir] * up), "share", "herd", "herd_profiles.xml")
        if os.path.isfile(candidate):
            os.environ["HERD_PROFILES"] = os.path.normpath(candidate)
            return


_find_profiles()

from ._herd import (Agent, Control, DdsError, Map, Observation, Phase, Scenario,  # noqa: E402
                    ScenarioError, astar, join, make_waypoints)

SHEEPDOG = 0  # the sheepdog's id in observations, commands and join()

EXIT_OK, EXIT_NOT_REACHED, EXIT_BAD_INPUT, EXIT_RUNTIME = 0, 1, 2, 3


def argument_parser(description, sheep=True):
    """The options herd-sheep (sheep=True) or herd-sheepdog takes, with the same meanings."""
    p = argparse.ArgumentParser(description=description)
    if sheep:
        p.add_argument("--id", type=int, required=True, help="this sheep's id in the scenario")
    p.add_argument("--domain", type=int, help="DDS domain id (default $HERD_DOMAIN, else 0)")
    p.add_argument("--run-id", default="", help="the run to serve (default: the one run found on the domain)")
    p.add_argument("--wait", type=float, default=60.0, help="seconds to wait for the scenario announcement")
    p.add_argument("--log-level", default="info", help="trace, debug, info, warn, error, critical, off")
    p.add_argument("--qos", default="", help="QoS set of the per-tick topics: reliable or best_effort")
    p.add_argument("--transport", default="", help="udp or shm (default $HERD_TRANSPORT, else udp)")
    p.add_argument("--udp", action="store_true", help="the same as --transport udp")
    p.add_argument("--keys", default="", help="keystore directory of `herd keys` (DDS Security)")
    p.add_argument("--faults", default="", help="fault plan file")
    p.add_argument("--discovery", default="", help="simple or static")
    p.add_argument("--static-endpoints", default="", help="static endpoint file (--discovery static)")
    p.add_argument("--hub", default="", help="ADDRESS:PORT of the world's participant: discovery as a unicast "
                   "star (default $HERD_HUB; herd run passes it from 64 sheep)")
    return p


def join_from(args, agent_id=None):
    """herd.join with the options of argument_parser()."""
    return join(args.id if agent_id is None else agent_id, domain=args.domain, run_id=args.run_id,
                wait=args.wait, qos=args.qos, transport="udp" if args.udp else args.transport, keys=args.keys,
                faults=args.faults, discovery=args.discovery, static_endpoints=args.static_endpoints,
                hub=args.hub, log_level=args.log_level)


def main(make_law, description, sheep=True, argv=None):
    """Parses the command line, joins, runs make_law(scenario) and returns herd's exit status:
    0 the run ended, 2 bad input (options, scenario), 3 runtime failure (DDS, the law raised)."""
    args = argument_parser(description, sheep).parse_args(argv)
    name = "sheep-%d" % args.id if sheep else "sheepdog"
    try:
        agent = join_from(args, None if sheep else SHEEPDOG)
        law = make_law(agent.scenario)
    except (ScenarioError, ValueError) as e:
        print("%s: %s" % (name, e), file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as e:  # DdsError, or the law's own setup failing
        print("%s: %s" % (name, e), file=sys.stderr)
        return EXIT_RUNTIME
    return agent.run(law)
