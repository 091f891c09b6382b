#include "imupos/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <utility>

namespace imupos::dds {

SecurityFiles SecurityFilesInDir(const std::string& dir, const std::string& identity) {
  SecurityFiles files;
  files.enabled = true;
  files.identity_ca = dir + "/identity_ca.pem";
  files.permissions_ca = dir + "/permissions_ca.pem";
  files.governance = dir + "/governance.p7s";
  files.identity_certificate = dir + "/" + identity + "/cert.pem";
  files.private_key = dir + "/" + identity + "/key.pem";
  files.permissions = dir + "/" + identity + "/permissions.p7s";
  return files;
}

const std::vector<SecurityFileField>& SecurityFileFields() {
  static const std::vector<SecurityFileField> fields = {
      {"identity_ca", &SecurityFiles::identity_ca},
      {"identity_certificate", &SecurityFiles::identity_certificate},
      {"private_key", &SecurityFiles::private_key},
      {"permissions_ca", &SecurityFiles::permissions_ca},
      {"governance", &SecurityFiles::governance},
      {"permissions", &SecurityFiles::permissions}};
  return fields;
}

std::vector<std::string> CheckSecurityFiles(const SecurityFiles& files) {
  std::vector<std::string> problems;
  if (!files.enabled) return problems;
  for (const SecurityFileField& file : SecurityFileFields()) {
    const std::string& path = files.*file.path;
    if (path.empty()) {
      problems.push_back(std::string(file.name) + ": no file given");
      continue;
    }
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) {
      problems.push_back(std::string(file.name) + " " + path +
                         ": cannot be read: " + std::strerror(errno));
    } else if (!S_ISREG(info.st_mode)) {
      problems.push_back(std::string(file.name) + " " + path + ": is not a regular file");
    } else if (!std::ifstream(path).good()) {
      problems.push_back(std::string(file.name) + " " + path +
                         ": cannot be read: " + std::strerror(errno == 0 ? EACCES : errno));
    }
  }
  return problems;
}

namespace {

// OpenSSL objects owned.
struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;

// OpenSSL's last error as text (and the queue emptied), or "unknown error".
std::string OpensslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

Cert ReadCertificate(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return nullptr;
  return Cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

// A store trusting ca alone.
Store StoreOf(X509* ca) {
  Store store(X509_STORE_new());
  if (store && X509_STORE_add_cert(store.get(), ca) != 1) return nullptr;
  return store;
}

// Empty when the S/MIME document at path verifies against store (its signed text then in
// *text), else why not.
std::string VerifySigned(const std::string& path, X509_STORE* store, std::string* text) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) return "cannot be read";
  BIO* content_raw = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) return "is not an S/MIME signed document (" + OpensslError() + ")";
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1) {
    return "its signature does not verify against the permissions CA (tampered, or signed by "
           "another CA: " +
           OpensslError() + ")";
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  if (data != nullptr && size > 0) text->assign(data, static_cast<std::size_t>(size));
  return {};
}

// What a governance document's signed text asks for that Fast DDS 2.9.1 cannot serve: RTPS
// protection (rtps_protection_kind SIGN or ENCRYPT, in any domain rule), which aborts a
// participant once a protected message fills its buffer (docs/security.md, "Why no RTPS
// protection").
std::vector<std::string> UnservableGovernance(const std::string& text) {
  std::vector<std::string> problems;
  const std::string open = "<rtps_protection_kind>";
  const std::string close = "</rtps_protection_kind>";
  for (std::size_t at = text.find(open); at != std::string::npos; at = text.find(open, at)) {
    at += open.size();
    const std::size_t end = text.find(close, at);
    if (end == std::string::npos) break;
    const std::string value = text.substr(at, end - at);
    const char* blanks = " \t\r\n";
    const std::size_t first = value.find_first_not_of(blanks);
    const std::string kind = first == std::string::npos
                                 ? std::string()
                                 : value.substr(first, value.find_last_not_of(blanks) - first + 1);
    if (kind != "NONE") {
      problems.push_back("rtps_protection_kind " + kind +
                         ": must be NONE: Fast DDS 2.9.1 aborts a participant whose RTPS-protected "
                         "message fills its buffer (docs/security.md, \"Why no RTPS "
                         "protection\"); protect the topics, discovery and liveliness instead");
    }
  }
  return problems;
}

}  // namespace

std::vector<std::string> VerifySecurityFiles(const SecurityFiles& files) {
  std::vector<std::string> problems;
  if (!files.enabled) return problems;
  const auto problem = [&problems](const char* name, const std::string& path,
                                   const std::string& what) {
    problems.push_back(std::string(name) + " " + path + ": " + what);
  };
  Cert identity_ca = ReadCertificate(files.identity_ca);
  if (!identity_ca) problem("identity_ca", files.identity_ca, "is not a PEM certificate");
  Cert certificate = ReadCertificate(files.identity_certificate);
  if (!certificate) {
    problem("identity_certificate", files.identity_certificate, "is not a PEM certificate");
  }
  if (identity_ca && certificate) {
    Store store = StoreOf(identity_ca.get());
    std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
    if (!store || !ctx ||
        X509_STORE_CTX_init(ctx.get(), store.get(), certificate.get(), nullptr) != 1) {
      problem("identity_certificate", files.identity_certificate,
              "cannot be checked: " + OpensslError());
    } else if (X509_verify_cert(ctx.get()) != 1) {
      problem("identity_certificate", files.identity_certificate,
              std::string("does not verify against identity_ca ") + files.identity_ca + ": " +
                  X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
    }
  }
  {
    Bio bio(BIO_new_file(files.private_key.c_str(), "r"));
    Key key(bio ? PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!key) {
      problem("private_key", files.private_key, "is not a PEM private key without passphrase");
    } else if (certificate && X509_check_private_key(certificate.get(), key.get()) != 1) {
      problem("private_key", files.private_key,
              "is not the key of identity_certificate " + files.identity_certificate);
    }
  }
  Cert permissions_ca = ReadCertificate(files.permissions_ca);
  if (!permissions_ca) {
    problem("permissions_ca", files.permissions_ca, "is not a PEM certificate");
  } else {
    Store store = StoreOf(permissions_ca.get());
    const std::pair<const char*, const std::string*> documents[] = {
        {"governance", &files.governance}, {"permissions", &files.permissions}};
    std::string governance_text;
    for (const auto& [name, path] : documents) {
      std::string text;
      const std::string why = store ? VerifySigned(*path, store.get(), &text) : OpensslError();
      if (!why.empty()) problem(name, *path, why);
      if (path == &files.governance) governance_text = text;
    }
    for (const std::string& unservable : UnservableGovernance(governance_text)) {
      problem("governance", files.governance, unservable);
    }
  }
  ERR_clear_error();
  return problems;
}

std::string FileUri(const std::string& path) {
  if (!path.empty() && path.front() == '/') return "file://" + path;
  std::string cwd(4096, '\0');
  if (::getcwd(cwd.data(), cwd.size()) == nullptr) return "file://" + path;
  cwd.resize(std::strlen(cwd.c_str()));
  return "file://" + cwd + "/" + path;
}

void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastdds::dds::DomainParticipantQos* qos) {
  if (!files.enabled) return;
  auto& properties = qos->properties().properties();
  const auto add = [&properties](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add(auth + "identity_ca", FileUri(files.identity_ca));
  add(auth + "identity_certificate", FileUri(files.identity_certificate));
  add(auth + "private_key", FileUri(files.private_key));
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add(access + "permissions_ca", FileUri(files.permissions_ca));
  add(access + "governance", FileUri(files.governance));
  add(access + "permissions", FileUri(files.permissions));
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace imupos::dds
