// Makes a DDS Security keystore with OpenSSL: the identity and permissions CAs, one identity
// (certificate, private key, signed permissions) per process, and the signed governance.
#include "herd/dds/keystore.hpp"

#include "openssl_types.hpp"

#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509v3.h>

#include "herd/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <ctime>
#include <filesystem>
#include <memory>
#include <sstream>

namespace herd::dds {

namespace fs = std::filesystem;

namespace {

using namespace ssl;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  if (e == 0) return "unknown OpenSSL error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  return buf;
}

[[noreturn]] void fail(const std::string& what) { throw KeystoreError(what + ": " + openssl_error()); }

// The two authorities of DDS Security: one vouches for who a participant is, the other signs
// what it may do.
struct Authority {
  Cert cert;
  Key key;
};

const char* kIdentityCa = "identity_ca";
const char* kPermissionsCa = "permissions_ca";

Key new_key() {
  // ECDSA P-256: one of the two algorithms Fast DDS's PKI-DH accepts (with RSA-2048), and cheap.
  EVP_PKEY* k = EVP_EC_gen("prime256v1");
  if (!k) fail("cannot make an EC key");
  return Key(k);
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext) fail(std::string("cannot make the certificate extension ") + value);
  X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
}

/// A certificate for `key`, issued by `issuer` (nullptr: self-signed, a CA).
Cert make_cert(const std::string& common_name, EVP_PKEY* key, const Authority* issuer, const Validity& v) {
  Cert c(X509_new());
  if (!c) fail("cannot allocate a certificate");
  X509_set_version(c.get(), 2);
  std::unique_ptr<BIGNUM, Deleter<BIGNUM, BN_free>> serial(BN_new());
  if (!serial || !BN_rand(serial.get(), 63, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) ||
      !BN_to_ASN1_INTEGER(serial.get(), X509_get_serialNumber(c.get())))
    fail("cannot make a serial number");
  X509_gmtime_adj(X509_getm_notBefore(c.get()), v.from_s);
  X509_gmtime_adj(X509_getm_notAfter(c.get()), v.to_s);
  X509_set_pubkey(c.get(), key);
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("herd"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(common_name.c_str()),
                             -1, -1, 0);
  X509* issuer_cert = issuer ? issuer->cert.get() : c.get();
  X509_set_issuer_name(c.get(), X509_get_subject_name(issuer_cert));
  if (issuer) {
    add_extension(c.get(), issuer_cert, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(c.get(), issuer_cert, NID_key_usage, "critical,digitalSignature,keyAgreement");
  } else {
    add_extension(c.get(), issuer_cert, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature too: the permissions CA signs the S/MIME documents with this very key.
    add_extension(c.get(), issuer_cert, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  }
  add_extension(c.get(), issuer_cert, NID_subject_key_identifier, "hash");
  if (!X509_sign(c.get(), issuer ? issuer->key.get() : key, EVP_sha256())) fail("cannot sign " + common_name);
  return c;
}

/// A private key: born 0600 in a file of its own (O_EXCL, so never an older file another user
/// can open, nor the inode of the key it replaces), every byte checked, renamed into place.
void write_secret(const fs::path& path, const std::string& text) {
  const std::string tmp = path.string() + ".tmp";
  if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) throw WriteError(tmp, std::string("cannot remove: ") + std::strerror(errno));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw WriteError(tmp, std::string("cannot create: ") + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw WriteError(tmp, std::string(what) + ": " + (err ? std::strerror(err) : "short write"));
  };
  // The umask can only take bits from 0600; fchmod gives back an owner bit a strict one took.
  if (::fchmod(fd, 0600) != 0) fail("cannot set mode 0600");
  for (std::size_t done = 0; done < text.size();) {
    errno = 0;
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("write failed");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("write failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw WriteError(tmp, std::string("write failed: ") + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw WriteError(path.string(), "cannot rename " + tmp + " to it: " + std::strerror(errno));
}

/// A public file (certificate, governance, permissions): checked like every other write.
void write_public(const fs::path& path, const std::string& text) { write_file_atomic(path.string(), text); }

std::string to_pem(X509* cert) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_X509(b.get(), cert)) fail("cannot write a certificate");
  return text(b.get());
}

std::string to_pem(EVP_PKEY* key) {
  Bio b(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr)) fail("cannot write a key");
  return text(b.get());
}

/// `document` as a clear-signed S/MIME message, what `openssl smime -sign -text` writes and what
/// Fast DDS reads (SMIME_read_PKCS7, PKCS7_verify with PKCS7_TEXT).
std::string smime_sign(const std::string& document, const Authority& signer) {
  Bio in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Pkcs7 p7(PKCS7_sign(signer.cert.get(), signer.key.get(), nullptr, in.get(), flags));
  if (!p7) fail("cannot sign a document");
  Bio out(BIO_new(BIO_s_mem()));
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags)) fail("cannot write a signed document");
  return text(out.get());
}

Cert read_cert(const fs::path& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw KeystoreError(path.string() + ": cannot read");
  X509* c = PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr);
  if (!c) fail(path.string() + ": not a PEM certificate");
  return Cert(c);
}

Key read_key(const fs::path& path) {
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) throw KeystoreError(path.string() + ": cannot read");
  EVP_PKEY* k = PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr);
  if (!k) fail(path.string() + ": not a PEM private key");
  return Key(k);
}

Authority load_authority(const fs::path& dir, const char* name) {
  return {read_cert(dir / "public" / (std::string(name) + ".cert.pem")),
          read_key(dir / "private" / (std::string(name) + ".key.pem"))};
}

Authority make_authority(const fs::path& dir, const char* name, const std::string& common_name, const Validity& v) {
  Authority a;
  a.key = new_key();
  a.cert = make_cert(common_name, a.key.get(), nullptr, v);
  write_secret(dir / "private" / (std::string(name) + ".key.pem"), to_pem(a.key.get()));
  write_public(dir / "public" / (std::string(name) + ".cert.pem"), to_pem(a.cert.get()));
  return a;
}

/// "2025-01-31T12:00:00" (UTC), s seconds from now.
std::string grant_time(long s) {
  const std::time_t t = std::time(nullptr) + s;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void make_dirs(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw KeystoreError(dir.string() + ": cannot create: " + ec.message());
}

}  // namespace

IdentityFiles identity_files(const std::string& keystore, const std::string& name) {
  return {(fs::path(keystore) / name).string()};
}

void issue_identity(const std::string& dir, const Grant& grant, const Validity& validity) {
  const Authority identity_ca = load_authority(dir, kIdentityCa);
  const Authority permissions_ca = load_authority(dir, kPermissionsCa);
  const IdentityFiles f = identity_files(dir, grant.name);
  make_dirs(f.dir);
  Key key = new_key();
  Cert cert = make_cert(grant.name, key.get(), &identity_ca, validity);
  write_secret(f.private_key(), to_pem(key.get()));
  write_public(f.certificate(), to_pem(cert.get()));
  write_public(f.identity_ca(), to_pem(identity_ca.cert.get()));
  write_public(f.permissions_ca(), to_pem(permissions_ca.cert.get()));
  const std::string permissions =
      permissions_xml(grant, rfc2253_subject(cert.get()), {grant_time(validity.from_s), grant_time(validity.to_s)});
  write_public(f.dir + "/permissions.xml", permissions);
  write_public(f.permissions(), smime_sign(permissions, permissions_ca));
  copy_file_checked((fs::path(dir) / "public" / "governance.p7s").string(), f.governance());
}

void make_keystore(const std::string& dir, const std::vector<Grant>& grants, const Validity& validity) {
  const fs::path root(dir);
  make_dirs(root / "private");
  make_dirs(root / "public");
  if (::chmod((root / "private").c_str(), 0700) != 0)
    throw KeystoreError((root / "private").string() + ": cannot set mode 0700: " + std::strerror(errno));
  // The CAs outlive the identities they issue: a renewed identity needs no new CA.
  Validity ca_validity{validity.from_s, std::max(validity.to_s, 10L * 365 * 24 * 3600)};
  make_authority(root, kIdentityCa, "herd identity CA", ca_validity);
  const Authority permissions_ca = make_authority(root, kPermissionsCa, "herd permissions CA", ca_validity);
  const std::string governance = governance_xml();
  write_public(root / "public" / "governance.xml", governance);
  write_public(root / "public" / "governance.p7s", smime_sign(governance, permissions_ca));
  for (const Grant& g : grants) issue_identity(dir, g, validity);
}

}  // namespace herd::dds
