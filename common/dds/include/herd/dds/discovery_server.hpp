// The discovery server of a run: one Fast DDS SERVER participant that the run's processes reach
// through ROS_DISCOVERY_SERVER, so that each learns only the participants it shares a topic with.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <string>

namespace herd::dds {

/// A UDP port nobody holds on `address` now (the kernel's choice for port 0). Throws DdsError.
int free_udp_port(const std::string& address);

class DiscoveryServer {
 public:
  /// Starts the server (profile kDiscoveryServerProfile) listening on `address`:`port`; port 0
  /// takes a free one. Throws DdsError.
  explicit DiscoveryServer(int domain, const std::string& address = "127.0.0.1", int port = 0);
  ~DiscoveryServer();
  DiscoveryServer(const DiscoveryServer&) = delete;
  DiscoveryServer& operator=(const DiscoveryServer&) = delete;

  /// "127.0.0.1:40123": the value of ROS_DISCOVERY_SERVER for its clients.
  const std::string& locator() const { return locator_; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::string locator_;
};

}  // namespace herd::dds
