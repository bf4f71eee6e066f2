#ifndef XHMAP_DDS_KEYSTORE_CHECK_H_
#define XHMAP_DDS_KEYSTORE_CHECK_H_

#include <ctime>
#include <string>
#include <vector>

namespace xhmap::dds {

// Why Fast DDS would refuse the files of an enclave folder (see
// ResolveSecurity), one line each naming the file; empty when none of these
// checks fails:
//   cert.pem         not yet valid or expired at 'now', not signed by
//                    identity_ca.cert.pem, or not the public half of key.pem
//   governance.p7s,  not an S/MIME document whose signature verifies with
//   permissions.p7s  permissions_ca.cert.pem (changed after signing, or
//                    signed by another CA)
// Fast DDS' own log names none of this, so the participant adds it to its
// error when the plugins refuse it.
std::vector<std::string> CheckEnclaveFiles(const std::string& enclave_dir, std::time_t now);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_KEYSTORE_CHECK_H_
