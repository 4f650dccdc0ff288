// The HTTP side of `herd view`: static page, replay JSON, live state as Server-Sent Events.
#include "view_server.hpp"

#include "herd/dds/log.hpp"
#include "herd/run_files.hpp"
#include "herd/scenario.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>

namespace herd::view {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
// How long a page waits for the supervisor's final summary.json after the world's end.
constexpr auto kSummaryWait = 5s;
// A comment line now and then: a page that went away is noticed at the next write.
constexpr auto kKeepalive = 2s;

void json_reply(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body, "application/json");
}

std::string error_json(const std::string& message) { return nlohmann::json{{"error", message}}.dump(); }

ViewError port_in_use(int port) {
  return ViewError("port " + std::to_string(port) + " on 127.0.0.1 is in use (or not allowed): choose another "
                   "with --port P, or --port 0 for any free port");
}

std::string sse(const char* event, const std::string& data) {
  return std::string("event: ") + event + "\ndata: " + data + "\n\n";
}
}  // namespace

void ViewServer::check_port(int port) {
  if (port == 0) return;
  const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
  if (sock < 0) throw port_in_use(port);
  int yes = 1;
  setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(sock, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0 && ::listen(sock, 1) == 0;
  ::close(sock);
  if (!ok) throw port_in_use(port);
}

ViewServer::ViewServer(int port, const std::string& web_dir, const LiveFeed* live, std::string replay_dir)
    : server_(std::make_unique<httplib::Server>()), live_(live), replay_dir_(std::move(replay_dir)) {
  if (!fs::exists(fs::path(web_dir) / "index.html"))
    throw ViewError(web_dir + "/index.html: missing: the page is installed beside the binaries at build time");
  // httplib's default adds SO_REUSEPORT, which would let a second viewer share a port in use.
  server_->set_socket_options([](int sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  if (!server_->set_mount_point("/", web_dir)) throw ViewError(web_dir + ": cannot serve the page from here");
  routes();
  if (port == 0) {
    port_ = server_->bind_to_any_port("127.0.0.1");
    if (port_ <= 0) throw ViewError("cannot listen on 127.0.0.1 at any port");
  } else {
    if (!server_->bind_to_port("127.0.0.1", port))
      throw port_in_use(port);
    port_ = port;
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

ViewServer::~ViewServer() {
  stopping_ = true;
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string ViewServer::replay(const std::string& dir) {
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (dir != cached_dir_) {
    cached_json_ = run_json(load_run_dir(dir)).dump();
    cached_dir_ = dir;
  }
  return cached_json_;
}

void ViewServer::routes() {
  server_->Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json info{{"mode", live_ ? "live" : "replay"}};
    if (live_) info["domain"] = live_->domain();
    else info["run_dir"] = replay_dir_;
    json_reply(res, 200, info.dump());
  });

  server_->Get("/api/replay", [this](const httplib::Request&, httplib::Response& res) {
    std::string dir = replay_dir_;
    if (live_) {
      const LiveSnapshot now = live_->now();
      if (now.end.empty() || now.run_dir.empty())
        return json_reply(res, 409, error_json("no live run has ended yet on domain " + std::to_string(live_->domain())));
      dir = now.run_dir;
      // herd run completes summary.json after the world's end: give it a moment.
      const auto until = std::chrono::steady_clock::now() + kSummaryWait;
      while (!fs::exists(fs::path(dir) / "summary.json") && std::chrono::steady_clock::now() < until && !stopping_)
        std::this_thread::sleep_for(50ms);
    }
    try {
      json_reply(res, 200, replay(dir));
    } catch (const ScenarioError& e) {
      json_reply(res, 422, error_json(e.what()));
    }
  });

  server_->Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    if (!live_) return json_reply(res, 404, error_json("a replay has no live events"));
    res.set_header("Cache-Control", "no-store");
    auto seen = std::make_shared<LiveSnapshot>();
    auto last_write = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider("text/event-stream", [this, seen, last_write](std::size_t, httplib::DataSink& sink) {
      if (stopping_) return false;
      const LiveSnapshot now = live_->wait_newer(*seen, 250ms);
      if (stopping_) return false;
      std::string out;
      if (now.run_version != seen->run_version && !now.run.empty()) out += sse("run", now.run);
      if (now.state_version != seen->state_version && !now.state.empty()) out += sse("state", now.state);
      if (now.end_version != seen->end_version && !now.end.empty()) out += sse("end", now.end);
      seen->run_version = now.run_version;
      seen->state_version = now.state_version;
      seen->end_version = now.end_version;
      const auto t = std::chrono::steady_clock::now();
      if (out.empty() && t - *last_write > kKeepalive) out = ": keepalive\n\n";
      if (out.empty()) return true;
      *last_write = t;
      return sink.write(out.data(), out.size());
    });
  });
}

}  // namespace herd::view
