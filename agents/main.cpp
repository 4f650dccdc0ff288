// herd-sheep: one sheep. It knows only its id; role, targets, distances and gains come from the
// scenario topic. Its law is the one the scenario names in the registry, run by the SDK's
// entry point, as a user's own sheep is.
#include "herd/agent.hpp"

int main(int argc, char** argv) { return herd::run_sheep(argc, argv, {}); }
