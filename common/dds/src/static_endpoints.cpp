// Static endpoint discovery: the file that declares every writer and reader of a run, so that
// each participant matches them as soon as it knows the participant they belong to, with no
// endpoint discovery traffic (Fast DDS's STATIC EDP beside SIMPLE participant discovery).
#include "herd/dds/static_endpoints.hpp"

#include "herd/dds/node.hpp"
#include "herd/dds/topics.hpp"
#include "herd/file_io.hpp"

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <sstream>

namespace herd::dds {

namespace {

namespace xp = eprosima::fastrtps::xmlparser;
namespace rtps = eprosima::fastrtps;

struct EndpointQos {
  bool reliable;
  bool transient_local;
};

EndpointQos qos_of(const std::string& profile, bool writer) {
  if (writer) {
    rtps::PublisherAttributes a;
    if (xp::XMLProfileManager::fillPublisherAttributes(profile, a, false) != xp::XMLP_ret::XML_OK)
      throw DdsError("static endpoints: no writer profile '" + profile + "' in " + profiles_file());
    return {a.qos.m_reliability.kind == rtps::RELIABLE_RELIABILITY_QOS,
            a.qos.m_durability.kind == rtps::TRANSIENT_LOCAL_DURABILITY_QOS};
  }
  rtps::SubscriberAttributes a;
  if (xp::XMLProfileManager::fillSubscriberAttributes(profile, a, false) != xp::XMLP_ret::XML_OK)
    throw DdsError("static endpoints: no reader profile '" + profile + "' in " + profiles_file());
  return {a.qos.m_reliability.kind == rtps::RELIABLE_RELIABILITY_QOS,
          a.qos.m_durability.kind == rtps::TRANSIENT_LOCAL_DURABILITY_QOS};
}

void put_endpoint(std::ostringstream& out, const EndpointKind& e, const std::string& qos_set) {
  const std::string profile = e.per_tick ? qos_set + "." + e.profile : e.profile;
  const EndpointQos q = qos_of(profile, e.writer);
  const char* tag = e.writer ? "writer" : "reader";
  out << "    <" << tag << ">\n"
      << "      <userId>" << e.user_id << "</userId>\n"
      << "      <topicName>" << e.topic << "</topicName>\n"
      << "      <topicDataType>" << e.type << "</topicDataType>\n"
      << "      <topicKind>NO_KEY</topicKind>\n"
      << "      <reliabilityQos>" << (q.reliable ? "RELIABLE_RELIABILITY_QOS" : "BEST_EFFORT_RELIABILITY_QOS")
      << "</reliabilityQos>\n"
      << "      <durabilityQos>" << (q.transient_local ? "TRANSIENT_LOCAL_DURABILITY_QOS" : "VOLATILE_DURABILITY_QOS")
      << "</durabilityQos>\n"
      << "    </" << tag << ">\n";
}

}  // namespace

std::string static_endpoints_xml(int sheep, const std::string& qos) {
  load_profiles();
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      << "<!-- herd: every endpoint of a run of " << sheep << " sheep, QoS set " << qos
      << ". Fast DDS matches a remote endpoint by its user id alone; participant names are\n"
      << "     only for the reader. -->\n"
      << "<staticdiscovery>\n  <participant>\n    <name>herd</name>\n";
  for (const EndpointKind& e : run_endpoints(sheep)) put_endpoint(out, e, qos);
  out << "  </participant>\n</staticdiscovery>\n";
  return out.str();
}

void write_static_endpoints(const std::string& path, int sheep, const std::string& qos) {
  write_file_atomic(path, static_endpoints_xml(sheep, qos));
}

}  // namespace herd::dds
