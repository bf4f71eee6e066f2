#ifndef XHMAP_DDS_SECURITY_H_
#define XHMAP_DDS_SECURITY_H_

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace xhmap::dds {

// The ROS 2 security variables; unset and empty both read as "".
struct SecurityVariables {
  std::string enable;            // ROS_SECURITY_ENABLE
  std::string strategy;          // ROS_SECURITY_STRATEGY
  std::string keystore;          // ROS_SECURITY_KEYSTORE
  std::string enclave_override;  // ROS_SECURITY_ENCLAVE_OVERRIDE
};

// What a program's own configuration says (a service's dds.security section).
struct SecurityConfig {
  // The enclave this participant belongs to; rcl's --enclave, "/" by default.
  std::string enclave = "/";
  // Used when ROS_SECURITY_KEYSTORE is empty.
  std::string keystore;
};

// The enclave files rmw looks for, each under its security property.
inline constexpr const char* kIdentityCaFile = "identity_ca.cert.pem";
inline constexpr const char* kCertificateFile = "cert.pem";
inline constexpr const char* kPrivateKeyFile = "key.pem";
inline constexpr const char* kPermissionsCaFile = "permissions_ca.cert.pem";
inline constexpr const char* kGovernanceFile = "governance.p7s";
inline constexpr const char* kPermissionsFile = "permissions.p7s";

// A participant's security, resolved.
struct Security {
  bool enabled = false;
  // Announced in USER_DATA as "enclave=<enclave>;": the configured enclave,
  // not the override (as rcl).
  std::string enclave = "/";
  // The enclave folder the files come from; empty when not enabled.
  std::string enclave_dir;
  // Fast DDS participant properties (plugins and file:// URIs) when enabled.
  std::vector<std::pair<std::string, std::string>> properties;
  // Why a Permissive participant runs without security, one line each.
  std::vector<std::string> warnings;
};

// A keystore that cannot be used under Enforce, or an enclave name that is
// not absolute: bad configuration (services exit with status 2).
class SecurityError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class PathState { kMissing, kDirectory, kUnreadable, kReadableFile };
// Looks at one path of the file system.
using PathProbe = std::function<PathState(const std::string& path)>;
// stat(2), then opening a file for reading.
PathState ProbePath(const std::string& path);

// rcl's and rmw's rules:
//   ROS_SECURITY_ENABLE          security only when exactly "true"
//   ROS_SECURITY_STRATEGY        exactly "Enforce": a keystore that cannot
//                                be used is an error (SecurityError naming
//                                the folder or file); anything else is
//                                Permissive: the participant runs without
//                                security, with a warning saying why
//   ROS_SECURITY_KEYSTORE        the keystore; when empty config.keystore;
//                                neither: unusable
//   ROS_SECURITY_ENCLAVE_OVERRIDE  when not empty, the enclave whose files
//                                are used instead of config.enclave
// The files are <keystore>/enclaves<enclave>/{identity_ca.cert.pem,
// cert.pem, key.pem, permissions_ca.cert.pem, governance.p7s,
// permissions.p7s} (the enclave "/" is <keystore>/enclaves itself); each
// must be a readable file. Enclave names must start with '/' (SecurityError
// whatever the strategy).
Security ResolveSecurity(const SecurityVariables& variables, const SecurityConfig& config,
                         const PathProbe& probe = ProbePath);

// For messages: "the security files of DIR" or "security off".
std::string DescribeSecurity(const Security& security);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_SECURITY_H_
