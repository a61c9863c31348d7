#include "security_fault.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

namespace cgda::dds {

namespace fs = std::filesystem;

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, StoreCtxFree>;

// OpenSSL's reason for the last failure (its error queue emptied), or "".
std::string openssl_reason() {
  const unsigned long code = ERR_peek_last_error();
  ERR_clear_error();
  if (code == 0) return {};
  const char* reason = ERR_reason_error_string(code);
  return reason != nullptr ? std::string(reason) : fmt::format("OpenSSL error {:#x}", code);
}

std::string with_reason(std::string text) {
  const std::string reason = openssl_reason();
  return reason.empty() ? text : text + " (" + reason + ")";
}

std::string quoted(const fs::path& file) { return "'" + file.string() + "'"; }

// A PEM certificate, or the fault.
std::pair<Cert, std::string> read_certificate(const fs::path& file, const char* what) {
  Bio in(BIO_new_file(file.c_str(), "rb"));
  Cert cert(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!cert) return {nullptr, with_reason(fmt::format("the {} {} is not a PEM certificate", what, quoted(file)))};
  return {std::move(cert), std::string()};
}

// No passphrase: an encrypted key is refused, never asked for on a terminal.
int no_passphrase(char*, int, int, void*) { return 0; }

// The certificate's subject, as RFC 2253 writes it ("CN=host,O=cgda").
std::string subject_of(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

// A distinguished name's attributes, order left out ("CN=host,O=cgda" and
// "O=cgda, CN=host" are the same name).
std::set<std::pair<std::string, std::string>> attributes(const std::string& name) {
  std::set<std::pair<std::string, std::string>> out;
  const auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    const auto last = s.find_last_not_of(" \t\r\n");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  std::size_t begin = 0;
  while (begin <= name.size()) {
    const std::size_t end = std::min(name.find(',', begin), name.size());
    const std::string part = name.substr(begin, end - begin);
    if (const auto eq = part.find('='); eq != std::string::npos)
      out.emplace(trim(part.substr(0, eq)), trim(part.substr(eq + 1)));
    begin = end + 1;
  }
  return out;
}

// The text of every <tag>...</tag> in `xml`, in order.
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
    const std::size_t end = xml.find(close, at);
    if (end == std::string::npos) break;
    out.push_back(xml.substr(at + open.size(), end - at - open.size()));
  }
  return out;
}

// A signed S/MIME document checked against the permissions CA: its content
// (the XML), or the fault.
std::pair<std::string, std::string> signed_content(const fs::path& file, const char* what, X509* ca,
                                                   const fs::path& ca_file) {
  Bio in(BIO_new_file(file.c_str(), "rb"));
  BIO* detached = nullptr;
  Pkcs7 document(in ? SMIME_read_PKCS7(in.get(), &detached) : nullptr);
  Bio content(detached);
  if (!document) return {{}, with_reason(fmt::format("the {} {} is not an S/MIME signed document", what, quoted(file)))};
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(document.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    return {{},
            with_reason(fmt::format("the {} {} is not signed by the permissions CA {}", what, quoted(file),
                                    quoted(ca_file)))};
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return {size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string(), {}};
}

}  // namespace

std::string security_fault(const SecurityFiles& files) {
  ERR_clear_error();
  auto [identity_ca, fault] = read_certificate(files.identity_ca, "identity CA certificate");
  if (!fault.empty()) return fault;
  auto [certificate, cert_fault] = read_certificate(files.identity_certificate, "identity certificate");
  if (!cert_fault.empty()) return cert_fault;
  {
    Bio in(BIO_new_file(files.private_key.c_str(), "rb"));
    Key key(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, no_passphrase, nullptr) : nullptr);
    if (!key)
      return with_reason(fmt::format("the private key {} is not an unencrypted PEM private key",
                                     quoted(files.private_key)));
    if (X509_check_private_key(certificate.get(), key.get()) != 1) {
      ERR_clear_error();
      return fmt::format("the private key {} is not the key of the identity certificate {}", quoted(files.private_key),
                         quoted(files.identity_certificate));
    }
  }
  {
    Store store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), identity_ca.get());
    StoreCtx context(X509_STORE_CTX_new());
    X509_STORE_CTX_init(context.get(), store.get(), certificate.get(), nullptr);
    if (X509_verify_cert(context.get()) != 1) {
      const int error = X509_STORE_CTX_get_error(context.get());
      ERR_clear_error();
      return fmt::format("the identity certificate {} does not verify against the identity CA {}: {}",
                         quoted(files.identity_certificate), quoted(files.identity_ca),
                         X509_verify_cert_error_string(error));
    }
  }
  auto [permissions_ca, ca_fault] = read_certificate(files.permissions_ca, "permissions CA certificate");
  if (!ca_fault.empty()) return ca_fault;
  if (auto [_, f] = signed_content(files.governance, "governance document", permissions_ca.get(), files.permissions_ca);
      !f.empty())
    return f;
  auto [permissions, perm_fault] =
      signed_content(files.permissions, "permissions document", permissions_ca.get(), files.permissions_ca);
  if (!perm_fault.empty()) return perm_fault;

  // Fast DDS takes the grant whose subject is the certificate's.
  const std::string subject = subject_of(certificate.get());
  const auto wanted = attributes(subject);
  const auto subjects = elements(permissions, "subject_name");
  const auto grant = std::find_if(subjects.begin(), subjects.end(),
                                  [&](const std::string& s) { return attributes(s) == wanted; });
  if (grant == subjects.end())
    return fmt::format("the permissions document {} grants nothing to the identity certificate's subject '{}' (its "
                       "subject_name: '{}')",
                       quoted(files.permissions), subject, fmt::join(subjects, "', '"));
  const auto index = static_cast<std::size_t>(grant - subjects.begin());
  const auto not_before = elements(permissions, "not_before"), not_after = elements(permissions, "not_after");
  // ISO 8601 times of one length compare as text.
  const std::string now = fmt::format("{:%Y-%m-%dT%H:%M:%S}", std::chrono::time_point_cast<std::chrono::seconds>(
                                                                   std::chrono::system_clock::now()));
  if (index < not_before.size() && not_before[index].size() == now.size() && now < not_before[index])
    return fmt::format("the permissions document {} grants '{}' from {} only (UTC now: {})", quoted(files.permissions),
                       subject, not_before[index], now);
  if (index < not_after.size() && not_after[index].size() == now.size() && now > not_after[index])
    return fmt::format("the permissions document {} granted '{}' until {} (UTC now: {})", quoted(files.permissions),
                       subject, not_after[index], now);
  return {};
}

}  // namespace cgda::dds
