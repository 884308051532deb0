#pragma once
// The DDS Security documents of a plant, before signing (launch/make-pki.sh
// signs them with the plant's CA): one governance for the domain, and one
// identity per process with least-privilege permissions, from the same
// partitions the processes use (mhm/wire/partitions.hpp,
// mhm/manager_dds/protocol.hpp), so a larger plant file gets matching ones.
//
// Identities: `manager`; each agent by its name (`linear_element/2`, ...):
// it writes reports and its status in its own partition only, reads the
// commands of its partition and its interlock peers', and its peers'
// reports and statuses; `kiosk` and `operator` (requests in their role's
// partition, hints; replies, request statuses, the snapshot); `viewer`
// (the dashboard, mhm_launch: reads everything, writes nothing).

#include <ctime>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"

namespace mhm::launch {

struct PkiIdentity {
  std::string name;     // the identity's directory below the PKI directory
  std::string subject;  // its certificate's subject, as the permissions name it ("CN=manager,O=mhm")
  std::string permissions_xml;
};

std::string governance_xml();
// Every identity of the plant; permissions valid from `now` on.
std::vector<PkiIdentity> pki_identities(const core::PlantConfig& cfg, std::time_t now);

// Writes governance.xml, identities.txt (a line per identity: name, then
// subject) and NAME/permissions.xml under `dir`; the error, or empty.
std::string write_pki_documents(const core::PlantConfig& cfg, const std::string& dir);

}  // namespace mhm::launch
