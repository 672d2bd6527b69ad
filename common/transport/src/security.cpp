#include "roamer/transport/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "roamer/transport/dds.h"

namespace roamer::transport {

namespace {

const char* const kEnvDir = "ROAMER_SECURITY_DIR";
const char* const kEnvIdentity = "ROAMER_SEC_IDENTITY";
const char* const kEnvExplicit[] = {"ROAMER_SEC_IDENTITY_CA", "ROAMER_SEC_CERT",
                                    "ROAMER_SEC_KEY",         "ROAMER_SEC_PERMISSIONS_CA",
                                    "ROAMER_SEC_GOVERNANCE",  "ROAMER_SEC_PERMISSIONS",
                                    "ROAMER_SEC_CRL"};

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : std::string();
}

// "file:///a/b", "file:/a/b" and "/a/b" all name /a/b.
std::string StripFileUri(const std::string& s) {
  if (s.rfind("file://", 0) == 0) return s.substr(7);
  if (s.rfind("file:", 0) == 0) return s.substr(5);
  return s;
}

std::string OpenSslError() {
  std::string out;
  while (unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof(buf));
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? "unknown OpenSSL error" : out;
}

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct CtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct CrlFree {
  void operator()(X509_CRL* c) const { X509_CRL_free(c); }
};
using BioPtr = std::unique_ptr<BIO, BioFree>;

BioPtr OpenReadable(const std::string& what, const std::string& path) {
  if (path.empty()) throw TransportError("security: no " + what + " file given");
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  if (!b)
    throw TransportError("security: cannot read " + what + " " + path + ": " +
                         std::strerror(errno));
  return b;
}

std::unique_ptr<X509, X509Free> LoadCert(const std::string& what, const std::string& path) {
  BioPtr b = OpenReadable(what, path);
  std::unique_ptr<X509, X509Free> x(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!x)
    throw TransportError("security: " + what + " " + path +
                         " is not a PEM certificate: " + OpenSslError());
  return x;
}

std::string NotAfter(X509* x) {
  BioPtr b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), X509_get0_notAfter(x));
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string NotBefore(X509* x) {
  BioPtr b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), X509_get0_notBefore(x));
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// A store trusting one CA; with a CRL the leaf is checked against it.
std::unique_ptr<X509_STORE, StoreFree> StoreOf(X509* ca, const std::string& crl_path) {
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1)
    throw TransportError("security: cannot build a certificate store: " + OpenSslError());
  if (!crl_path.empty()) {
    BioPtr b = OpenReadable("identity CRL", crl_path);
    std::unique_ptr<X509_CRL, CrlFree> crl(
        PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
    if (!crl)
      throw TransportError("security: identity CRL " + crl_path +
                           " is not a PEM CRL: " + OpenSslError());
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  return store;
}

// A signed document (governance, permissions) verified the way the Access-Permissions plugin does:
// S/MIME, the signer chaining to the permissions CA.
void CheckSigned(const std::string& what, const std::string& path, X509* permissions_ca,
                 const std::string& ca_path) {
  BioPtr in = OpenReadable(what, path);
  BIO* content_raw = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7)
    throw TransportError("security: " + what + " " + path +
                         " is not an S/MIME signed document: " + OpenSslError());
  auto store = StoreOf(permissions_ca, "");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    throw TransportError("security: " + what + " " + path +
                         " is not signed by the permissions CA " + ca_path + ": " + OpenSslError());
}

}  // namespace

bool SecurityEnvironmentSet() {
  if (!Env(kEnvDir).empty()) return true;
  for (const char* v : kEnvExplicit)
    if (!Env(v).empty()) return true;
  return false;
}

SecurityFiles ResolveSecurityFiles(const std::string& identity) {
  SecurityFiles f;
  f.identity = Env(kEnvIdentity).empty() ? identity : Env(kEnvIdentity);
  const std::string dir = Env(kEnvDir);
  auto pick = [&](const char* var, const std::string& rel, bool per_identity) -> std::string {
    const std::string v = Env(var);
    if (!v.empty()) return StripFileUri(v);
    if (dir.empty()) return {};
    if (per_identity && f.identity.empty()) return {};
    return dir + "/" + (per_identity ? f.identity + "/" : std::string()) + rel;
  };
  f.identity_ca = pick("ROAMER_SEC_IDENTITY_CA", "identity_ca.pem", false);
  f.certificate = pick("ROAMER_SEC_CERT", "cert.pem", true);
  f.private_key = pick("ROAMER_SEC_KEY", "key.pem", true);
  f.permissions_ca = pick("ROAMER_SEC_PERMISSIONS_CA", "permissions_ca.pem", false);
  f.governance = pick("ROAMER_SEC_GOVERNANCE", "governance.p7s", false);
  f.permissions = pick("ROAMER_SEC_PERMISSIONS", "permissions.p7s", true);
  f.identity_crl = StripFileUri(Env("ROAMER_SEC_CRL"));
  if (f.identity_crl.empty() && !dir.empty()) {
    struct stat st;
    const std::string crl = dir + "/identity_crl.pem";
    if (::stat(crl.c_str(), &st) == 0) f.identity_crl = crl;
  }
  const std::pair<const char*, const std::string*> required[] = {
      {"ROAMER_SEC_IDENTITY_CA", &f.identity_ca}, {"ROAMER_SEC_CERT", &f.certificate},
      {"ROAMER_SEC_KEY", &f.private_key},         {"ROAMER_SEC_PERMISSIONS_CA", &f.permissions_ca},
      {"ROAMER_SEC_GOVERNANCE", &f.governance},   {"ROAMER_SEC_PERMISSIONS", &f.permissions}};
  for (const auto& [var, value] : required) {
    if (value->empty())
      throw TransportError(std::string("security: the secure profile needs ") + kEnvDir + " or " +
                           var + " (identity '" + f.identity + "')");
  }
  return f;
}

void CheckSecurityFiles(const SecurityFiles& f) {
  ERR_clear_error();
  {
    struct stat st;
    if (::stat(f.private_key.c_str(), &st) != 0)
      throw TransportError("security: cannot read private key " + f.private_key + " of identity '" +
                           f.identity + "': " + std::strerror(errno));
    if (st.st_mode & (S_IRWXG | S_IRWXO)) {
      char mode[8];
      std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(st.st_mode & 07777));
      throw TransportError("security: private key " + f.private_key +
                           " is accessible to group or others (mode " + mode +
                           "); it must be readable only by the service's user (chmod 0400)");
    }
  }
  auto ca = LoadCert("identity CA", f.identity_ca);
  auto cert = LoadCert("certificate", f.certificate);
  std::unique_ptr<EVP_PKEY, KeyFree> key;
  {
    BioPtr b = OpenReadable("private key", f.private_key);
    key.reset(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key)
      throw TransportError("security: private key " + f.private_key +
                           " is not an unencrypted PEM key: " + OpenSslError());
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw TransportError("security: private key " + f.private_key +
                         " does not belong to certificate " + f.certificate);

  auto store = StoreOf(ca.get(), f.identity_crl);
  std::unique_ptr<X509_STORE_CTX, CtxFree> ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1)
    throw TransportError("security: cannot verify certificates: " + OpenSslError());
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_CERT_HAS_EXPIRED) why += " (not after " + NotAfter(cert.get()) + ")";
    if (err == X509_V_ERR_CERT_NOT_YET_VALID) why += " (not before " + NotBefore(cert.get()) + ")";
    if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
        err == X509_V_ERR_CERT_SIGNATURE_FAILURE)
      why += ": not signed by the identity CA";
    throw TransportError("security: certificate " + f.certificate + " of identity '" + f.identity +
                         "' rejected against identity CA " + f.identity_ca + ": " + why);
  }
  auto permissions_ca = LoadCert("permissions CA", f.permissions_ca);
  CheckSigned("governance", f.governance, permissions_ca.get(), f.permissions_ca);
  CheckSigned("permissions", f.permissions, permissions_ca.get(), f.permissions_ca);
}

}  // namespace roamer::transport
