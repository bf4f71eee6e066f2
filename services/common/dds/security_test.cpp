#include "services/common/dds/security.h"

#include <cstdlib>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "services/common/dds/environment.h"

namespace xhmap::dds {
namespace {

constexpr char kKeystore[] = "/keys";
constexpr char kCameraDir[] = "/keys/enclaves/xhmap/camera";
constexpr const char* kFiles[] = {kIdentityCaFile,    kCertificateFile, kPrivateKeyFile,
                                  kPermissionsCaFile, kGovernanceFile,  kPermissionsFile};

// A file system of the paths it was given; every other path is missing.
class FakeFiles {
 public:
  // The enclave folder 'dir' with all its files readable.
  void AddEnclave(const std::string& dir) {
    paths_[dir] = PathState::kDirectory;
    for (const char* file : kFiles) paths_[dir + "/" + file] = PathState::kReadableFile;
  }
  void Set(const std::string& path, PathState state) { paths_[path] = state; }
  void Remove(const std::string& path) { paths_.erase(path); }
  PathProbe Probe() const {
    return [this](const std::string& path) {
      const auto it = paths_.find(path);
      return it == paths_.end() ? PathState::kMissing : it->second;
    };
  }

 private:
  std::map<std::string, PathState> paths_;
};

SecurityVariables Enabled(const std::string& strategy = "Enforce") {
  SecurityVariables v;
  v.enable = "true";
  v.strategy = strategy;
  v.keystore = kKeystore;
  return v;
}

SecurityConfig Camera() { return SecurityConfig{"/xhmap/camera", ""}; }

std::string Property(const Security& s, const std::string& name) {
  for (const auto& [key, value] : s.properties) {
    if (key == name) return value;
  }
  return "";
}

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override { files_.AddEnclave(kCameraDir); }
  Security Resolve(const SecurityVariables& v, const SecurityConfig& c = Camera()) const {
    return ResolveSecurity(v, c, files_.Probe());
  }
  FakeFiles files_;
};

TEST_F(SecurityTest, EnforceWithEveryFileSetsThePluginsAndFiles) {
  const Security s = Resolve(Enabled());
  ASSERT_TRUE(s.enabled);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.enclave, "/xhmap/camera");
  EXPECT_EQ(s.enclave_dir, kCameraDir);
  EXPECT_EQ(s.properties.size(), 9u);
  EXPECT_EQ(Property(s, "dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(Property(s, "dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(Property(s, "dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  const std::string uri = std::string("file://") + kCameraDir + "/";
  EXPECT_EQ(Property(s, "dds.sec.auth.builtin.PKI-DH.identity_ca"), uri + "identity_ca.cert.pem");
  EXPECT_EQ(Property(s, "dds.sec.auth.builtin.PKI-DH.identity_certificate"), uri + "cert.pem");
  EXPECT_EQ(Property(s, "dds.sec.auth.builtin.PKI-DH.private_key"), uri + "key.pem");
  EXPECT_EQ(Property(s, "dds.sec.access.builtin.Access-Permissions.permissions_ca"),
            uri + "permissions_ca.cert.pem");
  EXPECT_EQ(Property(s, "dds.sec.access.builtin.Access-Permissions.governance"),
            uri + "governance.p7s");
  EXPECT_EQ(Property(s, "dds.sec.access.builtin.Access-Permissions.permissions"),
            uri + "permissions.p7s");
}

TEST_F(SecurityTest, OnlyTheExactStringTrueEnables) {
  for (const char* value : {"", "1", "TRUE", "True", "true ", " true", "yes", "on"}) {
    SecurityVariables v = Enabled();
    v.enable = value;
    const Security s = Resolve(v);
    EXPECT_FALSE(s.enabled) << "'" << value << "'";
    EXPECT_TRUE(s.properties.empty());
    EXPECT_TRUE(s.warnings.empty());
    EXPECT_EQ(s.enclave, "/xhmap/camera");  // announced all the same
  }
  EXPECT_TRUE(Resolve(Enabled()).enabled);
}

TEST_F(SecurityTest, DisabledNeedsNoKeystore) {
  SecurityVariables v;
  v.strategy = "Enforce";
  EXPECT_FALSE(Resolve(v).enabled);
}

TEST_F(SecurityTest, OnlyTheExactStringEnforceEnforces) {
  files_.Remove(std::string(kCameraDir) + "/" + kPermissionsFile);
  EXPECT_THROW(Resolve(Enabled("Enforce")), SecurityError);
  for (const char* strategy : {"", "Permissive", "enforce", "ENFORCE", "Enforce "}) {
    const Security s = Resolve(Enabled(strategy));
    EXPECT_FALSE(s.enabled) << "'" << strategy << "'";
    EXPECT_TRUE(s.properties.empty());
    ASSERT_EQ(s.warnings.size(), 1u) << "'" << strategy << "'";
    EXPECT_NE(s.warnings[0].find("permissions.p7s"), std::string::npos) << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("without security"), std::string::npos) << s.warnings[0];
  }
}

TEST_F(SecurityTest, EveryMissingFileIsNamed) {
  for (const char* file : kFiles) {
    const std::string path = std::string(kCameraDir) + "/" + file;
    files_.Remove(path);
    try {
      Resolve(Enabled());
      ADD_FAILURE() << "no error without " << file;
    } catch (const SecurityError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + path + "' is missing"), std::string::npos)
          << e.what();
    }
    files_.Set(path, PathState::kReadableFile);
    EXPECT_TRUE(Resolve(Enabled()).enabled);
  }
}

TEST_F(SecurityTest, UnreadableFileOrDirectoryInPlaceOfAFileIsRefused) {
  const std::string key = std::string(kCameraDir) + "/" + kPrivateKeyFile;
  files_.Set(key, PathState::kUnreadable);
  try {
    Resolve(Enabled());
    ADD_FAILURE() << "no error for an unreadable key";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + key + "' cannot be read"), std::string::npos)
        << e.what();
  }
  files_.Set(key, PathState::kDirectory);
  EXPECT_THROW(Resolve(Enabled()), SecurityError);
  EXPECT_EQ(Resolve(Enabled("Permissive")).warnings.size(), 1u);
}

TEST_F(SecurityTest, MissingEnclaveFolder) {
  const SecurityConfig tilt{"/xhmap/tilt", ""};
  try {
    Resolve(Enabled(), tilt);
    ADD_FAILURE() << "no error for a missing enclave";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("'/keys/enclaves/xhmap/tilt' does not exist"),
              std::string::npos)
        << e.what();
  }
  const Security s = Resolve(Enabled("Permissive"), tilt);
  EXPECT_FALSE(s.enabled);
  EXPECT_EQ(s.warnings.size(), 1u);
  // A file where the folder should be is no enclave either.
  files_.Set("/keys/enclaves/xhmap/tilt", PathState::kReadableFile);
  EXPECT_THROW(Resolve(Enabled(), tilt), SecurityError);
}

TEST_F(SecurityTest, KeystoreFromTheVariableElseTheConfiguration) {
  SecurityVariables v = Enabled();
  v.keystore = "";
  EXPECT_THROW(Resolve(v), SecurityError);  // neither
  const Security s = Resolve(v, SecurityConfig{"/xhmap/camera", kKeystore});
  EXPECT_TRUE(s.enabled);
  // The variable wins over the configuration.
  v.keystore = kKeystore;
  EXPECT_EQ(Resolve(v, SecurityConfig{"/xhmap/camera", "/elsewhere"}).enclave_dir, kCameraDir);
  v.keystore = "/elsewhere";
  EXPECT_THROW(Resolve(v, SecurityConfig{"/xhmap/camera", kKeystore}), SecurityError);
  v.keystore = "";
  v.strategy = "Permissive";
  const Security none = Resolve(v);
  EXPECT_FALSE(none.enabled);
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_NE(none.warnings[0].find("ROS_SECURITY_KEYSTORE"), std::string::npos);
}

TEST_F(SecurityTest, TrailingSlashesOfTheKeystoreAreIgnored) {
  SecurityVariables v = Enabled();
  v.keystore = "/keys//";
  EXPECT_EQ(Resolve(v).enclave_dir, kCameraDir);
}

TEST_F(SecurityTest, OverrideChoosesTheFilesButNotTheAnnouncedEnclave) {
  files_.AddEnclave("/keys/enclaves/xhmap/viewer");
  SecurityVariables v = Enabled();
  v.enclave_override = "/xhmap/viewer";
  const Security s = Resolve(v);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.enclave_dir, "/keys/enclaves/xhmap/viewer");
  EXPECT_EQ(s.enclave, "/xhmap/camera");
  // An override of an enclave that is not in the keystore fails though the
  // configured one is there.
  v.enclave_override = "/xhmap/nobody";
  EXPECT_THROW(Resolve(v), SecurityError);
  v.enclave_override = "";  // empty: no override
  EXPECT_EQ(Resolve(v).enclave_dir, kCameraDir);
}

TEST_F(SecurityTest, RootEnclaveIsTheEnclavesFolder) {
  files_.AddEnclave("/keys/enclaves");
  const Security s = Resolve(Enabled(), SecurityConfig{});
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.enclave_dir, "/keys/enclaves");
  EXPECT_EQ(s.enclave, "/");
}

TEST_F(SecurityTest, EnclaveNamesMustBeAbsolute) {
  EXPECT_THROW(Resolve(Enabled(), SecurityConfig{"xhmap/camera", ""}), SecurityError);
  EXPECT_THROW(Resolve(SecurityVariables(), SecurityConfig{"", ""}), SecurityError);
  SecurityVariables v = Enabled("Permissive");
  v.enclave_override = "xhmap/camera";
  EXPECT_THROW(Resolve(v), SecurityError);
  v.enclave_override = "/xhmap/camera";
  EXPECT_TRUE(Resolve(v).enabled);
}

TEST(SecurityVariablesTest, ReadsTheFourVariables) {
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", "/k", 1);
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/e", 1);
  const SecurityVariables v = ReadSecurityVariables();
  EXPECT_EQ(v.enable, "true");
  EXPECT_EQ(v.strategy, "Enforce");
  EXPECT_EQ(v.keystore, "/k");
  EXPECT_EQ(v.enclave_override, "/e");
  for (const char* name : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE",
                           "ROS_SECURITY_ENCLAVE_OVERRIDE"}) {
    unsetenv(name);
  }
  const SecurityVariables unset = ReadSecurityVariables();
  EXPECT_EQ(unset.enable, "");
  EXPECT_EQ(unset.keystore, "");
}

TEST(ProbePathTest, TellsFilesFoldersAndMissingPaths) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = std::string(tmp != nullptr ? tmp : "/tmp");
  EXPECT_EQ(ProbePath(dir), PathState::kDirectory);
  EXPECT_EQ(ProbePath(dir + "/xhmap-no-such-file-here"), PathState::kMissing);
  EXPECT_EQ(ProbePath("/proc/self/status"), PathState::kReadableFile);
}

}  // namespace
}  // namespace xhmap::dds
