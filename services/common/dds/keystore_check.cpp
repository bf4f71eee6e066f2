#include "services/common/dds/keystore_check.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <memory>

#include "services/common/dds/security.h"

namespace xhmap::dds {

namespace {

struct Free {
  void operator()(BIO* p) const { BIO_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
};
template <typename T>
using Owned = std::unique_ptr<T, Free>;

Owned<X509> ReadCertificate(const std::string& path) {
  Owned<BIO> in(BIO_new_file(path.c_str(), "r"));
  if (!in) return nullptr;
  return Owned<X509>(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
}

// "2021-01-01 00:00:00 UTC" of an ASN1 time.
std::string TimeText(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return "?";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

void CheckCertificate(const std::string& dir, std::time_t now, std::vector<std::string>& problems) {
  const std::string path = dir + "/" + kCertificateFile;
  const Owned<X509> cert = ReadCertificate(path);
  if (!cert) {
    problems.push_back("certificate '" + path + "' is no PEM certificate");
    return;
  }
  if (X509_cmp_time(X509_get0_notAfter(cert.get()), &now) < 0) {
    problems.push_back("certificate '" + path + "' expired on " +
                       TimeText(X509_get0_notAfter(cert.get())));
  }
  if (X509_cmp_time(X509_get0_notBefore(cert.get()), &now) > 0) {
    problems.push_back("certificate '" + path + "' is not valid before " +
                       TimeText(X509_get0_notBefore(cert.get())));
  }
  const std::string ca_path = dir + "/" + kIdentityCaFile;
  const Owned<X509> ca = ReadCertificate(ca_path);
  EVP_PKEY* ca_key = ca ? X509_get0_pubkey(ca.get()) : nullptr;
  if (ca_key == nullptr || X509_verify(cert.get(), ca_key) != 1) {
    problems.push_back("certificate '" + path + "' is not signed by the identity CA '" + ca_path +
                       "'");
  }
  const std::string key_path = dir + "/" + kPrivateKeyFile;
  Owned<BIO> key_in(BIO_new_file(key_path.c_str(), "r"));
  const Owned<EVP_PKEY> key(
      key_in ? PEM_read_bio_PrivateKey(key_in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key || X509_check_private_key(cert.get(), key.get()) != 1) {
    problems.push_back("private key '" + key_path + "' does not belong to '" + path + "'");
  }
}

void CheckSigned(const std::string& dir, const char* file, std::vector<std::string>& problems) {
  const std::string path = dir + "/" + file;
  const std::string ca_path = dir + "/" + kPermissionsCaFile;
  const Owned<X509> ca = ReadCertificate(ca_path);
  Owned<X509_STORE> store(X509_STORE_new());
  if (!ca || !store || X509_STORE_add_cert(store.get(), ca.get()) != 1) {
    problems.push_back("permissions CA '" + ca_path + "' is no PEM certificate");
    return;
  }
  // The CA signs the documents itself: any purpose of its certificate.
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  Owned<BIO> in(BIO_new_file(path.c_str(), "r"));
  BIO* content = nullptr;
  const Owned<PKCS7> p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  const Owned<BIO> content_owner(content);
  if (!p7) {
    problems.push_back("'" + path + "' is no S/MIME signed document");
    return;
  }
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    problems.push_back("signature of '" + path + "' does not verify with the permissions CA '" +
                       ca_path + "' (changed after signing, or signed by another CA)");
  }
}

}  // namespace

std::vector<std::string> CheckEnclaveFiles(const std::string& enclave_dir, std::time_t now) {
  std::vector<std::string> problems;
  CheckCertificate(enclave_dir, now, problems);
  CheckSigned(enclave_dir, kGovernanceFile, problems);
  CheckSigned(enclave_dir, kPermissionsFile, problems);
  ERR_clear_error();  // nothing of this for the next OpenSSL user of this thread
  return problems;
}

}  // namespace xhmap::dds
