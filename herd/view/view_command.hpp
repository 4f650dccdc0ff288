// `herd view [--domain N] [--port P] [RUN_DIR]`, and the viewer beside `herd run --view`.
#pragma once

#include "viewer.hpp"

#include "herd/dds/node.hpp"

#include <memory>
#include <optional>
#include <string>

namespace herd::cli {

struct ViewOptions {
  std::optional<int> domain;  ///< live: --domain, else $HERD_DOMAIN, else 0
  int port = 8765;            ///< 0: any free port
  std::string transport = "udp";  ///< live: the run's transport (herd run takes shm for small runs)
  std::string run_dir;        ///< a replay of this run; empty: live
  std::string keys;           ///< live, secure run: its keystore (the monitor's identity)
};

/// Serves until SIGINT or SIGTERM: 0; 2 bad input (port in use, a bad run directory); 3 DDS failed.
int view(const ViewOptions& options);

/// `herd run --view`, before anything starts: 0 when `port` is free, else 2 after one message.
int check_run_viewer_port(int port);

/// `herd run --view`: a live viewer on `domain` that discovers as `node` says (keys, transport,
/// hub or discovery server); 0, or the exit status after one message.
int open_run_viewer(int domain, int port, const dds::NodeOptions& node, std::unique_ptr<view::Viewer>& out);

/// After the run: the viewer stays (the page turns to the replay) until SIGINT or SIGTERM.
void keep_viewer_open(const view::Viewer& viewer);

}  // namespace herd::cli
