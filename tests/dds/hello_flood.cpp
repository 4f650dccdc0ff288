// herd-test-hello-flood DOMAIN RUN_ID AGENT: says hello for AGENT of RUN_ID on herd/hello as fast
// as DDS takes it, until SIGTERM; for the test of a world whose constructor throws while its
// readers are being written to (test_world_lifetime.cpp). Exits 0 when a reader matched its
// writer at some point, 1 when none ever did (the test's premise failed).
#include "herd/dds/node.hpp"
#include "herd/dds/process.hpp"
#include "herd/dds/topics.hpp"

#include "herdPubSubTypes.h"

#include <cstdlib>
#include <cstdio>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: herd-test-hello-flood DOMAIN RUN_ID AGENT\n");
    return 2;
  }
  herd::install_stop_signals();
  herd::dds::Node node(std::atoi(argv[1]), "herd-test-hello-flood");
  auto& writer = node.writer<herd::msg::HelloPubSubType>(herd::dds::kHelloTopic, herd::dds::kNoticeWriter);
  herd::msg::Hello h;
  h.run_id(argv[2]);
  h.agent(std::atoi(argv[3]));
  h.protocol_version(herd::msg::HERD_PROTOCOL_VERSION);
  bool matched = false;
  std::uint64_t written = 0;
  while (!herd::stop_requested()) {
    matched = matched || writer.matched().current() > 0;
    for (int k = 0; k < 200; ++k) written += writer.write(h) ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // a core left for the world
  }
  std::fprintf(stderr, "herd-test-hello-flood: %llu hellos written, %s\n", static_cast<unsigned long long>(written),
               matched ? "matched" : "never matched");
  return matched ? 0 : 1;
}
