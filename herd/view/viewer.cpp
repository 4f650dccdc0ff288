// A running viewer: live feed or run files, behind the local web server.
#include "viewer.hpp"

#include "herd/dds/process.hpp"
#include "herd/run_files.hpp"
#include "herd/scenario.hpp"

#include <cstdio>

namespace herd::view {

Viewer::Viewer(const ViewerOptions& o) {
  if (o.run_dir.empty()) {
    dds::NodeOptions node;
    node.keys = o.keys;
    node.transport = o.transport;
    node.hub = o.hub;
    node.discovery_server = o.discovery_server;
    live_ = std::make_unique<LiveFeed>(o.domain, node);
  } else {
    load_run_dir(o.run_dir);  // every problem now, as one message, rather than in the page later
  }
  server_ = std::make_unique<ViewServer>(o.port, o.web_dir, live_.get(), o.run_dir);
}

int open_viewer(const ViewerOptions& options, std::unique_ptr<Viewer>& out) {
  try {
    out = std::make_unique<Viewer>(options);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "herd view: %s\n", e.what());
    return kExitBadInput;
  } catch (const ViewError& e) {
    std::fprintf(stderr, "herd view: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "herd view: %s\n", e.what());
    return kExitRuntime;
  }
  if (out->live())
    std::printf("herd view: %s (live, domain %d)\n", out->url().c_str(), options.domain);
  else
    std::printf("herd view: %s (replay of %s)\n", out->url().c_str(), options.run_dir.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace herd::view
