// Makes a DDS Security keystore with OpenSSL: the identity and permissions CAs, one identity
// (certificate, private key, signed permissions) per process, and the signed governance.
#pragma once

#include "herd/dds/grants.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace herd::dds {

/// A keystore file that cannot be made or read; the message names the file.
class KeystoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Validity of an issued certificate, in seconds from now (negative: in the past).
struct Validity {
  long from_s = -3600;             ///< an hour back, so that hosts whose clocks differ a little agree
  long to_s = 365L * 24 * 3600;    ///< a year
};

/// The files of one identity folder, DIR/<name>/ (the layout SROS2 uses for an enclave). A
/// process needs only this folder.
struct IdentityFiles {
  std::string dir;
  std::string identity_ca() const { return dir + "/identity_ca.cert.pem"; }
  std::string certificate() const { return dir + "/cert.pem"; }
  std::string private_key() const { return dir + "/key.pem"; }
  std::string permissions_ca() const { return dir + "/permissions_ca.cert.pem"; }
  std::string governance() const { return dir + "/governance.p7s"; }
  std::string permissions() const { return dir + "/permissions.p7s"; }
};

/// DIR/<name>/.
IdentityFiles identity_files(const std::string& keystore, const std::string& name);

/// Makes `dir`: private/ (the two CA keys: keep them off the hosts that run herd), public/ (the
/// CA certificates and the governance, plain and signed), and one identity folder per grant.
/// Every private key is created mode 0600 and was never readable by anyone else. Throws
/// KeystoreError, or herd::WriteError (herd/file_io.hpp) for a file that cannot be written whole.
void make_keystore(const std::string& dir, const std::vector<Grant>& grants, const Validity& validity = {});

/// (Re)issues one identity in an existing keystore with the CAs in dir/private and dir/public.
/// A new key replaces the old file; it is never written into it. Throws as make_keystore.
void issue_identity(const std::string& dir, const Grant& grant, const Validity& validity = {});

}  // namespace herd::dds
