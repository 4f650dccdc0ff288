// Who may publish and subscribe to what in a secure run (least privilege), and the DDS Security
// governance and permissions documents that say so.
#include "herd/dds/grants.hpp"

#include "herd/dds/topics.hpp"

#include <sstream>

namespace herd::dds {

namespace {
// Keys are made before the run picks its domain: they hold on every domain id Fast DDS can use.
constexpr int kMinDomain = 0, kMaxDomain = 232;

const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n";

std::string domains(const std::string& indent) {
  std::ostringstream s;
  s << indent << "<domains><id_range><min>" << kMinDomain << "</min><max>" << kMaxDomain
    << "</max></id_range></domains>\n";
  return s.str();
}

std::string topic_rule(const std::string& expression, const char* metadata, const char* data) {
  std::ostringstream s;
  s << "        <topic_rule>\n"
    << "          <topic_expression>" << expression << "</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>" << metadata << "</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << data << "</data_protection_kind>\n"
    << "        </topic_rule>\n";
  return s.str();
}

std::string topics(const char* kind, const std::vector<std::string>& names) {
  if (names.empty()) return "";
  std::ostringstream s;
  s << "        <" << kind << "><topics>\n";
  for (const std::string& n : names) s << "          <topic>" << n << "</topic>\n";
  s << "        </topics></" << kind << ">\n";
  return s.str();
}
}  // namespace

std::vector<std::string> identity_names(const std::vector<int>& sheep_ids) {
  std::vector<std::string> names;
  for (const Grant& g : run_grants(sheep_ids)) names.push_back(g.name);
  return names;
}

std::vector<Grant> run_grants(const std::vector<int>& sheep_ids) {
  std::vector<Grant> grants;
  // The world also reads its own scenario topic, to notice another run's world on the domain;
  // only the monitor may read the state it publishes for observers.
  Grant world{"world", {kScenarioTopic, kControlTopic, kClockTopic, kStateTopic},
              {kHelloTopic, kFaultNoticeTopic, kScenarioTopic}};
  std::vector<int> agents{0};
  agents.insert(agents.end(), sheep_ids.begin(), sheep_ids.end());
  for (int id : agents) {
    world.publish.push_back(observation_topic(id));
    world.subscribe.push_back(command_topic(id));
  }
  grants.push_back(world);
  for (int id : agents) {
    Grant agent{agent_name(id), {command_topic(id), kHelloTopic}, {kScenarioTopic, kControlTopic, observation_topic(id)}};
    if (id == 0) agent.publish.push_back(kSheepdogStatusTopic);
    grants.push_back(agent);
  }
  grants.push_back({"supervisor", {kFaultNoticeTopic}, {kClockTopic, kControlTopic}});
  grants.push_back({"monitor", {}, all_topics(static_cast<int>(sheep_ids.size()))});
  return grants;
}

std::string governance_xml() {
  std::ostringstream s;
  s << kHeader << "     xsi:noNamespaceSchemaLocation=\"omg_shared_ca_domain_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << domains("      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    // What an agent senses is secret from the others; every message is signed already (RTPS).
    << topic_rule("herd/obs/*", "NONE", "ENCRYPT")
    << topic_rule("herd/*", "NONE", "NONE")
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return s.str();
}

std::string permissions_xml(const Grant& grant, const std::string& subject, const GrantValidity& validity) {
  std::ostringstream s;
  s << kHeader << "     xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << grant.name << "\">\n"
    << "      <subject_name>" << subject << "</subject_name>\n"
    << "      <validity><not_before>" << validity.not_before << "</not_before><not_after>" << validity.not_after
    << "</not_after></validity>\n"
    << "      <allow_rule>\n"
    << domains("        ") << topics("publish", grant.publish) << topics("subscribe", grant.subscribe)
    << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return s.str();
}

}  // namespace herd::dds
