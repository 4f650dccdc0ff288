// `herd view`, and the viewer beside `herd run --view`.
#include "view_command.hpp"

#include "../paths.hpp"

#include "herd/dds/end_process.hpp"
#include "herd/dds/log.hpp"
#include "herd/dds/process.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace herd::cli {

namespace {
void wait_for_stop() {
  while (!stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}
}  // namespace

int view(const ViewOptions& o) {
  setup_logging("herd-view", "warn");
  install_stop_signals();
  view::ViewerOptions v;
  v.port = o.port;
  v.run_dir = o.run_dir;
  v.keys = o.keys;
  v.transport = o.transport;
  v.web_dir = share_file("web").string();
  if (o.run_dir.empty()) {
    try {
      CommonOptions common;
      common.domain = o.domain;
      v.domain = resolve_domain(common);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "herd view: %s\n", e.what());
      return kExitBadInput;
    }
  }
  std::unique_ptr<view::Viewer> viewer;
  if (const int bad = view::open_viewer(v, viewer)) return bad;
  wait_for_stop();
  // A run it watches goes on: it would remove a participant that left (end_process.hpp).
  end_process(0);
}

int check_run_viewer_port(int port) {
  try {
    view::ViewServer::check_port(port);
  } catch (const view::ViewError& e) {
    std::fprintf(stderr, "herd view: %s\n", e.what());
    return kExitBadInput;
  }
  return 0;
}

int open_run_viewer(int domain, int port, const dds::NodeOptions& node, std::unique_ptr<view::Viewer>& out) {
  view::ViewerOptions v;
  v.keys = node.keys;
  v.transport = node.transport;
  v.hub = node.hub;
  v.discovery_server = node.discovery_server;
  v.domain = domain;
  v.port = port;
  v.web_dir = share_file("web").string();
  return view::open_viewer(v, out);
}

void keep_viewer_open(const view::Viewer& viewer) {
  if (stop_requested()) return;
  std::printf("the run ended; its replay stays at %s until Ctrl-C\n", viewer.url().c_str());
  std::fflush(stdout);
  wait_for_stop();
}

}  // namespace herd::cli
