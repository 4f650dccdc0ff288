// herd-sheepdog: map, A*, waypoints and the positioning/pushing laws. It observes everything,
// writes its velocity command and publishes its status (phase, waypoint, plan). Its strategy is
// the one the scenario names in the registry, run by the SDK's entry point, as a user's is.
#include "herd/agent.hpp"

int main(int argc, char** argv) { return herd::run_sheepdog(argc, argv); }
