#include "services/common/dds/security.h"

#include <sys/stat.h>

#include <fstream>

namespace xhmap::dds {

namespace {

constexpr const char* kFilePrefix = "file://";

// Each file of an enclave and the Fast DDS property it goes into.
constexpr std::pair<const char*, const char*> kEnclaveFiles[] = {
    {kIdentityCaFile, "dds.sec.auth.builtin.PKI-DH.identity_ca"},
    {kCertificateFile, "dds.sec.auth.builtin.PKI-DH.identity_certificate"},
    {kPrivateKeyFile, "dds.sec.auth.builtin.PKI-DH.private_key"},
    {kPermissionsCaFile, "dds.sec.access.builtin.Access-Permissions.permissions_ca"},
    {kGovernanceFile, "dds.sec.access.builtin.Access-Permissions.governance"},
    {kPermissionsFile, "dds.sec.access.builtin.Access-Permissions.permissions"},
};

// rcl's lookup: "/" is the enclaves folder itself, "/a/b" is enclaves/a/b.
std::string EnclaveDir(std::string keystore, const std::string& enclave) {
  while (keystore.size() > 1 && keystore.back() == '/') keystore.pop_back();
  std::string dir = keystore + "/enclaves";
  if (enclave != "/") dir += enclave;
  while (dir.back() == '/') dir.pop_back();
  return dir;
}

void CheckEnclaveName(const std::string& enclave, const char* source) {
  if (enclave.empty() || enclave.front() != '/') {
    throw SecurityError(std::string(source) + ": enclave '" + enclave +
                        "' is not absolute (expected \"/\" or \"/a/b\")");
  }
}

// Under Enforce a SecurityError; under Permissive 'security' without
// security and with the warning.
Security Refuse(bool enforce, Security security, const std::string& why) {
  if (enforce) throw SecurityError("security (ROS_SECURITY_STRATEGY=Enforce): " + why);
  security.warnings.push_back(why +
                              "; running without security (ROS_SECURITY_STRATEGY is not "
                              "Enforce)");
  return security;
}

}  // namespace

PathState ProbePath(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return PathState::kMissing;
  if (S_ISDIR(st.st_mode)) return PathState::kDirectory;
  std::ifstream in(path, std::ios::binary);
  if (!in || !S_ISREG(st.st_mode)) return PathState::kUnreadable;
  return PathState::kReadableFile;
}

Security ResolveSecurity(const SecurityVariables& variables, const SecurityConfig& config,
                         const PathProbe& probe) {
  CheckEnclaveName(config.enclave, "dds.security.enclave");
  Security security;
  security.enclave = config.enclave;
  if (variables.enable != "true") return security;
  const bool enforce = variables.strategy == "Enforce";
  const std::string keystore = variables.keystore.empty() ? config.keystore : variables.keystore;
  if (keystore.empty()) {
    return Refuse(enforce, security,
                  "ROS_SECURITY_ENABLE is true but there is no keystore (set "
                  "ROS_SECURITY_KEYSTORE or dds.security.keystore)");
  }
  std::string enclave = config.enclave;
  if (!variables.enclave_override.empty()) {
    CheckEnclaveName(variables.enclave_override, "ROS_SECURITY_ENCLAVE_OVERRIDE");
    enclave = variables.enclave_override;
  }
  const std::string dir = EnclaveDir(keystore, enclave);
  if (probe(dir) != PathState::kDirectory) {
    return Refuse(enforce, security,
                  "enclave " + enclave + ": directory '" + dir + "' does not exist");
  }
  std::vector<std::pair<std::string, std::string>> properties;
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  for (const auto& [file, property] : kEnclaveFiles) {
    const std::string path = dir + "/" + file;
    const PathState state = probe(path);
    if (state == PathState::kReadableFile) {
      properties.emplace_back(property, kFilePrefix + path);
      continue;
    }
    const char* what = state == PathState::kMissing     ? "is missing"
                       : state == PathState::kDirectory ? "is a directory"
                                                        : "cannot be read";
    return Refuse(enforce, security, "enclave " + enclave + ": file '" + path + "' " + what);
  }
  security.enabled = true;
  security.enclave_dir = dir;
  security.properties = std::move(properties);
  return security;
}

std::string DescribeSecurity(const Security& security) {
  if (!security.enabled) return "security off";
  return "the security files of " + security.enclave_dir;
}

}  // namespace xhmap::dds
