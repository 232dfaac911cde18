#include "comm/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <filesystem>
#include <memory>

#include "core/error.hpp"

namespace wadc::comm {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Certificate = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void Reject(const std::string& file, const std::string& expected) {
  ERR_clear_error();  // OpenSSL's queue would otherwise surface in Fast DDS's next message
  throw InputError(file + ": " + expected + " (docs/security.md; `wadc security init` makes them)");
}

Bio OpenFile(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) Reject(file, "missing: expected a file here");
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) Reject(file, "cannot be read");
  return bio;
}

Certificate ReadCertificate(const std::string& file) {
  Bio bio = OpenFile(file);
  Certificate c(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!c) Reject(file, "expected a PEM X.509 certificate");
  if (X509_cmp_current_time(X509_get0_notBefore(c.get())) >= 0 ||
      X509_cmp_current_time(X509_get0_notAfter(c.get())) <= 0) {
    Reject(file, "the certificate is not valid now (see its notBefore and notAfter)");
  }
  return c;
}

void CheckIdentity(const SecurityFiles& f, X509* ca) {
  const Certificate certificate = ReadCertificate(f.certificate);
  Key ca_key(X509_get_pubkey(ca));
  if (!ca_key || X509_verify(certificate.get(), ca_key.get()) != 1) {
    Reject(f.certificate, "expected a certificate signed by the CA of " + f.ca_certificate +
                              " (is it another security folder's?)");
  }
  Bio bio = OpenFile(f.private_key);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) Reject(f.private_key, "expected an unencrypted PEM private key");
  if (X509_check_private_key(certificate.get(), key.get()) != 1) {
    Reject(f.private_key, "expected the private key of " + f.certificate);
  }
}

// As Fast DDS reads them: S/MIME, signed by the permissions CA, the text signed as text.
void CheckSignedDocument(const std::string& file, X509* ca) {
  Bio bio = OpenFile(file);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  const Bio content_owner(content);
  if (!p7) Reject(file, "expected an S/MIME signed document (openssl smime -sign -text)");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  const Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    Reject(file,
           "expected a document signed by the CA of this folder (the signature does not verify)");
  }
}

std::string FileUri(const std::string& file) { return "file://" + fs::absolute(file).string(); }

}  // namespace

SecurityFiles SecurityFilesOf(const std::string& dir, const std::string& identity) {
  const fs::path d(dir), own = d / "identities" / identity;
  return {(d / "ca.cert.pem").string(), (d / "governance.p7s").string(),
          (own / "cert.pem").string(), (own / "key.pem").string(),
          (own / "permissions.p7s").string()};
}

void CheckSecurityFiles(const SecurityFiles& files) {
  const Certificate ca = ReadCertificate(files.ca_certificate);
  CheckIdentity(files, ca.get());
  CheckSignedDocument(files.governance, ca.get());
  CheckSignedDocument(files.permissions, ca.get());
}

std::string SubjectName(const std::string& certificate_file) {
  Bio bio = OpenFile(certificate_file);
  const Certificate c(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!c) Reject(certificate_file, "expected a PEM X.509 certificate");
  const Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(c.get()), 0,
                     XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* text = nullptr;
  const long length = BIO_get_mem_data(out.get(), &text);
  return std::string(text, static_cast<std::size_t>(length));
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& f) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  // One CA signs the identities and the documents: it is both trust anchors.
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", FileUri(f.ca_certificate)},
          {auth + "identity_certificate", FileUri(f.certificate)},
          {auth + "private_key", FileUri(f.private_key)},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", FileUri(f.ca_certificate)},
          {access + "governance", FileUri(f.governance)},
          {access + "permissions", FileUri(f.permissions)},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

}  // namespace wadc::comm
