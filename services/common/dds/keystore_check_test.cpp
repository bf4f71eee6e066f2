#include "services/common/dds/keystore_check.h"

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::dds {
namespace {

namespace fs = std::filesystem;

// A keystore of scripts/security.sh with the enclave /xhmap/listener, made
// once for every test here, and a second one of other CAs.
class KeystoreCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new xhmap::testing::TempDir("keystore_check_test");
    for (const char* name : {"keys", "other"}) {
      const std::string keystore = folder_->File(name);
      ASSERT_EQ(Script("create-keystore " + keystore), 0);
      ASSERT_EQ(Script("create-enclave " + keystore + " /xhmap/listener"), 0);
    }
  }
  static void TearDownTestSuite() {
    delete folder_;
    folder_ = nullptr;
  }
  static int Script(const std::string& arguments) {
    return std::system(("bash " XHMAP_SECURITY_SCRIPT " " + arguments + " >&2").c_str());
  }
  static std::string Enclave(const char* keystore) {
    return folder_->File(std::string(keystore) + "/enclaves/xhmap/listener");
  }
  // A copy of the enclave folder of 'keys' to spoil (links copied as files).
  std::string Copy(const std::string& name) const {
    const std::string dir = folder_->File(name);
    fs::remove_all(dir);
    fs::copy(Enclave("keys"), dir);
    return dir;
  }
  static std::string Only(const std::vector<std::string>& problems) {
    EXPECT_EQ(problems.size(), 1u);
    std::string all;
    for (const std::string& p : problems) all += p + "\n";
    return all;
  }

  static xhmap::testing::TempDir* folder_;
};

xhmap::testing::TempDir* KeystoreCheckTest::folder_ = nullptr;

TEST_F(KeystoreCheckTest, FilesOfTheScriptPass) {
  EXPECT_TRUE(CheckEnclaveFiles(Enclave("keys"), std::time(nullptr)).empty());
}

TEST_F(KeystoreCheckTest, CertificateOutsideItsValidity) {
  const std::time_t now = std::time(nullptr);
  constexpr std::time_t kElevenYears = 11L * 365 * 24 * 3600;  // past the 10 years
  EXPECT_NE(Only(CheckEnclaveFiles(Enclave("keys"), now + kElevenYears)).find("expired on "),
            std::string::npos);
  EXPECT_NE(Only(CheckEnclaveFiles(Enclave("keys"), now - 24 * 3600)).find("not valid before "),
            std::string::npos);
  EXPECT_TRUE(CheckEnclaveFiles(Enclave("keys"), now + 3600).empty());
}

TEST_F(KeystoreCheckTest, CertificateOfAnotherCa) {
  const std::string dir = Copy("other_cert");
  fs::copy_file(Enclave("other") + "/cert.pem", dir + "/cert.pem",
                fs::copy_options::overwrite_existing);
  fs::copy_file(Enclave("other") + "/key.pem", dir + "/key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(
      Only(CheckEnclaveFiles(dir, std::time(nullptr))).find("is not signed by the identity CA"),
      std::string::npos);
}

TEST_F(KeystoreCheckTest, KeyOfAnotherCertificate) {
  const std::string dir = Copy("other_key");
  fs::copy_file(Enclave("other") + "/key.pem", dir + "/key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(Only(CheckEnclaveFiles(dir, std::time(nullptr))).find("does not belong to"),
            std::string::npos);
}

TEST_F(KeystoreCheckTest, ChangedOrForeignSignedDocuments) {
  const std::string dir = Copy("changed");
  std::stringstream text;
  text << std::ifstream(dir + "/permissions.p7s").rdbuf();
  std::string p7s = text.str();
  const std::string topic = "<topic>rt/tilt/imu</topic>";
  ASSERT_NE(p7s.find(topic), std::string::npos);
  p7s.replace(p7s.find(topic), topic.size(), "<topic>rt/*</topic>");
  std::ofstream(dir + "/permissions.p7s") << p7s;
  EXPECT_NE(Only(CheckEnclaveFiles(dir, std::time(nullptr)))
                .find("signature of '" + dir + "/permissions.p7s' does not verify"),
            std::string::npos);
  const std::string foreign = Copy("foreign");
  fs::copy_file(Enclave("other") + "/governance.p7s", foreign + "/governance.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(Only(CheckEnclaveFiles(foreign, std::time(nullptr)))
                .find("signature of '" + foreign + "/governance.p7s' does not verify"),
            std::string::npos);
}

TEST_F(KeystoreCheckTest, UnreadableDocumentsAreNamed) {
  const std::string dir = Copy("garbage");
  std::ofstream(dir + "/governance.p7s") << "not a signed document\n";
  EXPECT_NE(Only(CheckEnclaveFiles(dir, std::time(nullptr))).find("is no S/MIME signed document"),
            std::string::npos);
}

}  // namespace
}  // namespace xhmap::dds
