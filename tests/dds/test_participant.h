#ifndef XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_
#define XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_

#include <cstdlib>
#include <random>
#include <string>

#include "services/common/dds/participant.h"

namespace xhmap::testing {

// Options of a participant in an in-process DDS test: the localhost profile
// of the project's profiles file (found through XHMAP_SOURCE_DIR) on a domain
// in 100..199 picked once per test process, so that the participants of one
// test find each other and those of tests running beside it rarely do.
inline dds::ParticipantOptions TestParticipantOptions(const std::string& name) {
  static const int domain = std::random_device()() % 100 + 100;
  dds::ParticipantOptions o;
  o.domain_id = domain;
  o.transport_profile = "localhost";
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  o.profiles_file = std::string(source ? source : ".") + "/qos_profiles/xhmap_profiles.xml";
  o.name = name;
  return o;
}

}  // namespace xhmap::testing

#endif  // XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_
