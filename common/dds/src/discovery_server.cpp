// The discovery server of a run: one Fast DDS SERVER participant that the run's processes reach
// through ROS_DISCOVERY_SERVER, so that each learns only the participants it shares a topic with.
#include "herd/dds/discovery_server.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace herd::dds {

namespace {
using eprosima::fastrtps::types::ReturnCode_t;
}  // namespace

int free_udp_port(const std::string& address) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw DdsError(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    close(fd);
    throw DdsError("discovery server address '" + address + "' is not an IPv4 address");
  }
  socklen_t len = sizeof a;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  const int error = errno;
  close(fd);
  if (!ok) throw DdsError("cannot bind a UDP port on " + address + ": " + std::strerror(error));
  return ntohs(a.sin_port);
}

DiscoveryServer::DiscoveryServer(int domain, const std::string& address, int port) {
  load_profiles();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kDiscoveryServerProfile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError("profile '" + kDiscoveryServerProfile + "' is missing from " + profiles_file());
  if (port == 0) port = free_udp_port(address);
  eprosima::fastrtps::rtps::Locator_t locator;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  locator.port = static_cast<std::uint32_t>(port);
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
  qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(locator);
  qos.name("herd-discovery-server");
  participant_ = factory->create_participant(domain, qos, nullptr, fdds::StatusMask::none());
  if (!participant_) throw DdsError("cannot start a discovery server on " + address + ":" + std::to_string(port));
  locator_ = address + ":" + std::to_string(port);
}

DiscoveryServer::~DiscoveryServer() {
  if (participant_) fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace herd::dds
