#include "pki.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mhm/manager_dds/protocol.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::launch {

namespace {

namespace topics = wire::topics;
using Names = std::vector<std::string>;

std::string domains() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(wire::kMaxDomain) + "</max></id_range></domains>";
}

std::string list(const char* outer, const char* inner, const Names& items) {
  std::string out = std::string("<") + outer + ">";
  for (const auto& i : items) out += std::string("<") + inner + ">" + i + "</" + inner + ">";
  return out + "</" + outer + ">";
}

// One rule per topic set and direction: Fast DDS decides by the first rule
// that names a topic, and pools the partitions of all the criteria of that
// rule, so two topic sets with different partitions in one rule would let
// each use the other's. No partitions: the default partition only.
std::string rule(const char* direction, const Names& topic_names, const Names& partitions) {
  std::string criteria = list("topics", "topic", topic_names);
  if (!partitions.empty()) criteria += list("partitions", "partition", partitions);
  return "<allow_rule>" + domains() + "<" + direction + ">" + criteria + "</" + direction + "></allow_rule>";
}

std::string stamp(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

PkiIdentity identity(const std::string& name, const std::vector<std::string>& rules, std::time_t now) {
  PkiIdentity id{name, "CN=" + name + ",O=mhm", {}};
  std::ostringstream x;
  // Valid from a day ago (clocks of a plant's hosts differ a little) to
  // before 2038 (Fast DDS 2.9 reads the dates into a 32-bit time).
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"" << name << "\"><subject_name>"
    << id.subject << "</subject_name><validity><not_before>" << stamp(now - 86400)
    << "</not_before><not_after>2037-12-31T23:59:59</not_after></validity>\n";
  for (const auto& r : rules) x << r << "\n";
  x << "<default>DENY</default></grant></permissions></dds>\n";
  id.permissions_xml = x.str();
  return id;
}

}  // namespace

std::string governance_xml() {
  // Nothing unauthenticated joins; discovery, liveliness and every RTPS
  // message are encrypted, and so is each topic's data and metadata; every
  // topic's readers and writers are checked against the permissions.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><domain_access_rules><domain_rule>" + domains() +
         "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"
         "<enable_join_access_control>true</enable_join_access_control>"
         "<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"
         "<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>"
         "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"
         "<topic_access_rules><topic_rule><topic_expression>*</topic_expression>"
         "<enable_discovery_protection>true</enable_discovery_protection>"
         "<enable_liveliness_protection>true</enable_liveliness_protection>"
         "<enable_read_access_control>true</enable_read_access_control>"
         "<enable_write_access_control>true</enable_write_access_control>"
         "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"
         "<data_protection_kind>ENCRYPT</data_protection_kind>"
         "</topic_rule></topic_access_rules></domain_rule></domain_access_rules></dds>\n";
}

std::vector<PkiIdentity> pki_identities(const core::PlantConfig& cfg, std::time_t now) {
  const Names state{topics::kReport, topics::kAgentStatus};
  const Names to_clients{topics::kUserReply, topics::kRequestStatus, topics::kPlantState};
  std::vector<PkiIdentity> out;
  out.push_back(identity("manager",
                         {rule("publish", {topics::kCommand}, wire::every_agent_partition(cfg)),
                          rule("publish", to_clients, {}), rule("subscribe", state, wire::kEveryAgent),
                          // "*" also matches the default partition, a kiosk's without a role (protocol.hpp).
                          rule("subscribe", {topics::kUserRequest}, {"*"}), rule("subscribe", {topics::kHint}, {})},
                         now));
  // An agent's partition is its name, and its identity's.
  for (const std::string& name : wire::every_agent_partition(cfg)) {
    core::AgentId a;
    core::parse_agent(name, a);
    // The snapshot tells an agent whether the manager hears it (ManagerLinkWatch).
    std::vector<std::string> rules{rule("publish", state, wire::partition_of(a)),
                                   rule("subscribe", {topics::kCommand}, wire::command_partitions(a, cfg)),
                                   rule("subscribe", {topics::kPlantState}, {})};
    if (const auto peers = wire::peer_partitions(a, cfg); !peers.empty())
      rules.push_back(rule("subscribe", state, peers));
    out.push_back(identity(name, rules, now));
  }
  for (const auto role : manager_dds::kRoles) {
    out.push_back(identity(manager_dds::to_string(role),
                           {rule("publish", {topics::kUserRequest}, manager_dds::request_partition(role)),
                            rule("publish", {topics::kHint}, {}), rule("subscribe", to_clients, {})},
                           now));
  }
  out.push_back(
      identity("viewer",
               {rule("subscribe", {topics::kRequestStatus, topics::kPlantState}, {}),
                rule("subscribe", {topics::kAgentStatus, topics::kCommand, topics::kReport}, wire::kEveryAgent)},
               now));
  return out;
}

std::string write_pki_documents(const core::PlantConfig& cfg, const std::string& dir) {
  namespace fs = std::filesystem;
  const auto write = [](const fs::path& file, const std::string& text) -> std::string {
    std::error_code made;
    fs::create_directories(file.parent_path(), made);
    std::ofstream out(file);
    out << text;
    out.close();
    return out ? std::string() : "cannot write " + file.string();
  };
  if (auto err = write(fs::path(dir) / "governance.xml", governance_xml()); !err.empty()) return err;
  std::string names;
  for (const auto& id : pki_identities(cfg, std::time(nullptr))) {
    if (auto err = write(fs::path(dir) / id.name / "permissions.xml", id.permissions_xml); !err.empty()) return err;
    names += id.name + " " + id.subject + "\n";
  }
  return write(fs::path(dir) / "identities.txt", names);
}

}  // namespace mhm::launch
