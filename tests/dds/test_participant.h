#ifndef XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_
#define XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_

#include <chrono>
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

// Waits up to 'timeout' for a sample of 'reader' (a dds::Reader) and takes
// it into 'out'; false when none came.
template <typename Reader, typename Message>
bool TakeWithin(Reader& reader, Message& out, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    reader.Wait(std::chrono::milliseconds(100));
    if (reader.Take(out)) return true;
  }
  return false;
}

}  // namespace xhmap::testing

#endif  // XHMAP_TESTS_DDS_TEST_PARTICIPANT_H_
