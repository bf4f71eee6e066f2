#ifndef XHMAP_DDS_SOCKET_BUFFERS_H_
#define XHMAP_DDS_SOCKET_BUFFERS_H_

#include <cstdint>
#include <optional>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

// UDP receive buffers large enough for what peers without shared memory
// send: a 640x480 32FC1 disparity (1.2 MB) arrives as a burst of about 20
// datagrams of 64 KB, which overflows Linux's default 208 KB buffer. Linux
// caps what a socket asks for at net.core.rmem_max without an error, so the
// shortfall is only visible as RcvbufErrors; the services say so at start.
namespace xhmap::dds {

inline constexpr const char* kReceiveBufferLimitFile = "/proc/sys/net/core/rmem_max";

// The largest receiveBufferSize [bytes] of the UDP transports in 'qos'
// (0 when it has none or they ask for the system default).
std::uint32_t RequestedReceiveBuffer(const eprosima::fastdds::dds::DomainParticipantQos& qos);

// The number in 'path' (net.core.rmem_max); nullopt when the file cannot be
// read or holds no number (e.g. another kernel).
std::optional<std::uint64_t> ReadReceiveBufferLimit(const std::string& path);

// A warning for a limit below the request, naming both and how to raise the
// limit (sysctl, compose sysctls); "" when the request fits.
std::string ReceiveBufferWarning(std::uint32_t requested_bytes, std::uint64_t limit_bytes);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_SOCKET_BUFFERS_H_
