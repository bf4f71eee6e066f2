#include "services/common/dds/socket_buffers.h"

#include <algorithm>
#include <fstream>

#include <fastdds/rtps/transport/SocketTransportDescriptor.h>

namespace xhmap::dds {

std::uint32_t RequestedReceiveBuffer(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  std::uint32_t requested = 0;
  for (const auto& transport : qos.transport().user_transports) {
    const auto* socket =
        dynamic_cast<const eprosima::fastdds::rtps::SocketTransportDescriptor*>(transport.get());
    if (socket != nullptr) requested = std::max(requested, socket->receiveBufferSize);
  }
  return requested;
}

std::optional<std::uint64_t> ReadReceiveBufferLimit(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t limit = 0;
  if (!(in >> limit)) return std::nullopt;
  return limit;
}

std::string ReceiveBufferWarning(std::uint32_t requested_bytes, std::uint64_t limit_bytes) {
  if (limit_bytes >= requested_bytes) return "";
  const std::string wanted = std::to_string(requested_bytes);
  return "net.core.rmem_max is " + std::to_string(limit_bytes) + " bytes, below the " + wanted +
         " the UDP transport asks for: large samples from peers without shared memory "
         "(another DDS vendor, another container or host) will be lost. Raise it with "
         "'sysctl -w net.core.rmem_max=" +
         wanted + "' (docker compose: sysctls net.core.rmem_max: " + wanted + ")";
}

}  // namespace xhmap::dds
