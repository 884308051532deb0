// idl/WIRE.md is the contract a foreign client follows: its numbering of
// every enumeration on the wire must be the code's, value by value, and its
// QoS table must say what qos.cpp makes.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"
#include "mhm/wire/qos.hpp"

namespace mhm::wire {
namespace {

std::string contract() {
  std::ifstream in(MHM_WIRE_MD);
  std::stringstream s;
  s << in.rdbuf();
  // One line: the numbering lists wrap anywhere.
  std::string text = s.str();
  for (char& c : text)
    if (c == '\n') c = ' ';
  std::string squeezed;
  for (char c : text)
    if (!(c == ' ' && !squeezed.empty() && squeezed.back() == ' ')) squeezed += c;
  return squeezed;
}

std::string spaced(std::string name) {
  for (char& c : name)
    if (c == '_') c = ' ';
  return name;
}

template <class Enum>
void expect_numbered(const std::string& doc, Enum last) {
  for (int v = 0; v <= static_cast<int>(last); ++v) {
    const std::string entry = std::to_string(v) + " " + spaced(core::to_string(static_cast<Enum>(v)));
    EXPECT_NE(doc.find(entry), std::string::npos) << "WIRE.md lacks \"" << entry << "\"";
  }
}

TEST(WireContract, EveryEnumerationIsNumberedAsTheCodeNumbersIt) {
  const std::string doc = contract();
  ASSERT_FALSE(doc.empty()) << MHM_WIRE_MD;
  expect_numbered(doc, core::RejectReason::Malformed);
  expect_numbered(doc, core::RequestState::Failed);
  expect_numbered(doc, core::ActionKind::Disconnect);
}

TEST(WireContract, TheReplyTopicIsTransientLocalAsTheContractSays) {
  const QosLimits l;
  EXPECT_EQ(qos::user_reply_writer(l).durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(qos::user_reply_reader(l).durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_NE(contract().find("| `mhm/user_reply` | `UserReply` | `client`, `seq` | TRANSIENT_LOCAL |"),
            std::string::npos);
}

}  // namespace
}  // namespace mhm::wire
