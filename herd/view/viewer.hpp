// A running viewer: the live feed of a domain, or the files of one run, behind a local web server.
#pragma once

#include "live_feed.hpp"
#include "view_server.hpp"

#include <memory>
#include <string>

namespace herd::view {

struct ViewerOptions {
  int domain = 0;
  int port = 8765;        ///< 0: any free port
  std::string run_dir;    ///< empty: live on `domain`; else a replay of this run directory
  std::string web_dir;    ///< the page's files (share/herd/web beside the binaries)
  std::string keys;       ///< a secure run's keystore: the live feed joins as the `monitor`
  std::string transport = "udp";  ///< live: the run's transport (udp or shm), which the feed must share
  std::string hub;               ///< live: the run's hub (dds::NodeOptions::hub), empty without one
  std::string discovery_server;  ///< live: the run's discovery server, empty without one
};

class Viewer {
 public:
  /// Checks the run directory (a replay) or joins the domain (live), then listens.
  /// Throws ScenarioError (a bad run directory), ViewError (the port), dds::DdsError.
  explicit Viewer(const ViewerOptions& options);

  std::string url() const { return server_->url(); }
  bool live() const { return live_ != nullptr; }

 private:
  std::unique_ptr<LiveFeed> live_;
  std::unique_ptr<ViewServer> server_;
};

/// Starts a viewer and prints its URL, or prints one message and returns the exit status
/// (2: bad run directory or port, 3: DDS failed) with `out` left empty.
int open_viewer(const ViewerOptions& options, std::unique_ptr<Viewer>& out);

}  // namespace herd::view
