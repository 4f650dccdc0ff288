// The fault transport (fault_transport.hpp) on its own, over real UDP sockets: a delayed
// datagram reaches the channel it came in on, also after another channel of the same transport
// closed (Fast DDS closes a participant's channels one at a time), and never a channel that closed.
#include "herd/dds/discovery_server.hpp"
#include "herd/dds/fault_transport.hpp"

#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <thread>

namespace herd::dds {
namespace {

using namespace std::chrono_literals;
namespace fr = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;

struct Counting : fr::TransportReceiverInterface {
  std::atomic<int> received{0};
  void OnDataReceived(const eprosima::fastrtps::rtps::octet*, const uint32_t, const Locator_t&,
                      const Locator_t&) override {
    ++received;
  }
};

Locator_t local_port(int port) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, "127.0.0.1");
  l.port = static_cast<std::uint32_t>(port);
  return l;
}

// An RTPS header (no submessage) from the participant `prefix`, to 127.0.0.1:port.
void send_rtps(const GuidPrefix& prefix, int port) {
  std::uint8_t datagram[20] = {'R', 'T', 'P', 'S', 2, 3, 1, 15};
  std::memcpy(datagram + 8, prefix.data(), prefix.size());
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(sendto(fd, datagram, sizeof datagram, 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(sizeof datagram));
  close(fd);
}

TEST(FaultTransport, ClosingOneChannelKeepsWhatIsDelayedForAnother) {
  FaultPlan plan;
  LinkFault delay;
  delay.from = "sheep-1";
  delay.to = "world";
  delay.delay_ms = 300.0;
  plan.links.push_back(delay);
  auto peers = std::make_shared<PeerRegistry>();
  const GuidPrefix sheep{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  peers->add(sheep, "sheep-1");
  auto counters = std::make_shared<FaultCounters>();
  FaultTransportDescriptor descriptor(std::make_shared<fr::UDPv4TransportDescriptor>(), plan, "world", peers, counters);
  std::unique_ptr<fr::TransportInterface> transport(descriptor.create_transport());
  ASSERT_TRUE(transport->init());
  arm_message_faults();
  const int closing_port = free_udp_port("127.0.0.1"), staying_port = free_udp_port("127.0.0.1");
  Counting closing, staying;
  ASSERT_TRUE(transport->OpenInputChannel(local_port(closing_port), &closing, 65500));
  ASSERT_TRUE(transport->OpenInputChannel(local_port(staying_port), &staying, 65500));
  send_rtps(sheep, closing_port);
  send_rtps(sheep, staying_port);
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (counters->delayed < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  ASSERT_EQ(counters->delayed.load(), 2u) << "the datagrams were not both held back: the premise does not hold";
  EXPECT_EQ(closing.received + staying.received, 0) << "delivered before their delay";
  ASSERT_TRUE(transport->CloseInputChannel(local_port(closing_port)));
  std::this_thread::sleep_for(600ms);
  EXPECT_EQ(staying.received.load(), 1) << "the open channel's delayed datagram was dropped with the closed one's";
  EXPECT_EQ(closing.received.load(), 0) << "a delayed datagram reached a channel that had closed";
  EXPECT_TRUE(transport->CloseInputChannel(local_port(staying_port)));
}

}  // namespace
}  // namespace herd::dds
