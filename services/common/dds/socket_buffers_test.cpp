#include "services/common/dds/socket_buffers.h"

#include <memory>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "services/common/testing/temp_dir.h"

namespace xhmap::dds {
namespace {

namespace edds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

TEST(SocketBuffersTest, RequestIsTheLargestUdpReceiveBuffer) {
  edds::DomainParticipantQos qos;
  EXPECT_EQ(RequestedReceiveBuffer(qos), 0u);
  auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
  qos.transport().user_transports.push_back(shm);
  EXPECT_EQ(RequestedReceiveBuffer(qos), 0u) << "shared memory has no socket";
  auto small = std::make_shared<rtps::UDPv4TransportDescriptor>();
  small->receiveBufferSize = 1000;
  auto large = std::make_shared<rtps::UDPv4TransportDescriptor>();
  large->receiveBufferSize = 4194304;
  qos.transport().user_transports.push_back(small);
  qos.transport().user_transports.push_back(large);
  EXPECT_EQ(RequestedReceiveBuffer(qos), 4194304u);
}

TEST(SocketBuffersTest, ShippedLocalhostProfileAsksForFourMebibytes) {
  ASSERT_EQ(edds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(
                XHMAP_QOS_PROFILES_FILE),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  for (const char* profile : {"localhost", "default", "udp"}) {
    edds::DomainParticipantQos qos;
    ASSERT_EQ(edds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                  profile, qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
        << profile;
    EXPECT_EQ(RequestedReceiveBuffer(qos), 4194304u) << profile;
  }
}

TEST(SocketBuffersTest, WarnsJustBelowTheRequestOnly) {
  EXPECT_EQ(ReceiveBufferWarning(4194304, 4194304), "");
  EXPECT_EQ(ReceiveBufferWarning(4194304, 8388608), "");
  EXPECT_EQ(ReceiveBufferWarning(0, 0), "");
  const std::string w = ReceiveBufferWarning(4194304, 4194303);
  EXPECT_NE(w.find("net.core.rmem_max is 4194303 bytes"), std::string::npos) << w;
  EXPECT_NE(w.find("sysctl -w net.core.rmem_max=4194304"), std::string::npos) << w;
  EXPECT_NE(w.find("sysctls"), std::string::npos) << w;
}

TEST(SocketBuffersTest, ReadsTheLimitFile) {
  const xhmap::testing::TempDir dir("socket_buffers");
  EXPECT_EQ(ReadReceiveBufferLimit(dir.Write("number", "212992\n")),
            std::optional<std::uint64_t>(212992));
  EXPECT_EQ(ReadReceiveBufferLimit(dir.Write("words", "many\n")), std::nullopt);
  EXPECT_EQ(ReadReceiveBufferLimit(dir.File("none")), std::nullopt);
  // This machine's own file is a number on Linux.
  EXPECT_TRUE(ReadReceiveBufferLimit(kReceiveBufferLimitFile).has_value());
}

}  // namespace
}  // namespace xhmap::dds
