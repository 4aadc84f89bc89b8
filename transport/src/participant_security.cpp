// DDS-Security: enclave checks with OpenSSL (the library Fast DDS's builtin plugins use) and the
// participant properties that turn the plugins on.

#include "dockplan/transport/participant_security.hpp"

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <iomanip>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "dockplan/transport/participant.hpp"

namespace dockplan::transport {
namespace fs = std::filesystem;

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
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
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw TransportError("security: '" + path + "' " + what);
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(path, "is missing (an enclave needs it)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (!in || !(text << in.rdbuf())) fail(path, "is not readable");
  return text.str();
}

Bio memory_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

Cert load_certificate(const std::string& path) {
  const std::string text = read_file(path);
  Cert cert(PEM_read_bio_X509(memory_bio(text).get(), nullptr, nullptr, nullptr));
  if (!cert) fail(path, "is not a PEM certificate");
  return cert;
}

std::string asn1_time(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

const char* const kClockHint = " (validity is checked on this machine's wall clock; is it set?)";

void check_validity(const std::string& path, X509* cert) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) >= 0) {
    fail(path, "is not valid before " + asn1_time(X509_get0_notBefore(cert)) + ", now is " + utc_now() +
                   kClockHint);
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) <= 0) {
    fail(path, "expired " + asn1_time(X509_get0_notAfter(cert)) + ", now is " + utc_now() + kClockHint);
  }
}

std::string subject_rfc2253(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// The XML signed in an S/MIME file, after checking the signature against the CA.
std::string signed_content(const std::string& path, X509* ca, const std::string& ca_path) {
  const std::string text = read_file(path);
  BIO* content_raw = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(memory_bio(text).get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(path, "is not an S/MIME signed file (sign the .xml with the permissions CA: openssl smime -sign)");
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "is not signed by the permissions CA '" + ca_path + "'");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

// The text of the first <tag>…</tag> in xml[from, to), or npos in `at` when there is none.
std::string element(const std::string& xml, const std::string& tag, std::size_t from, std::size_t to,
                    std::size_t* at = nullptr) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const auto begin = xml.find(open, from);
  if (begin == std::string::npos || begin >= to) {
    if (at) *at = std::string::npos;
    return {};
  }
  const auto end = xml.find(close, begin);
  if (end == std::string::npos || end > to) {
    if (at) *at = std::string::npos;
    return {};
  }
  if (at) *at = begin;
  return trim(xml.substr(begin + open.size(), end - begin - open.size()));
}

// "YYYY-MM-DDTHH:MM:SS" (UTC, the permissions schema's dateTime without zone) as seconds since 1970.
bool parse_date(const std::string& text, std::time_t* out) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return false;
  *out = timegm(&tm);
  return true;
}

void check_grant(const EnclaveFiles& files, const std::string& xml, const std::string& subject) {
  std::vector<std::string> subjects;
  for (std::size_t pos = 0;;) {
    const auto grant = xml.find("<grant", pos);
    if (grant == std::string::npos) break;
    auto end = xml.find("</grant>", grant);
    if (end == std::string::npos) end = xml.size();
    pos = end;
    const std::string grant_subject = element(xml, "subject_name", grant, end);
    subjects.push_back(grant_subject);
    if (grant_subject != subject) continue;
    const std::string not_before = element(xml, "not_before", grant, end);
    const std::string not_after = element(xml, "not_after", grant, end);
    std::time_t begin = 0, finish = 0;
    if (!parse_date(not_before, &begin)) fail(files.permissions, "grant of '" + subject + "': not_before '" + not_before + "' is not YYYY-MM-DDTHH:MM:SS");
    if (!parse_date(not_after, &finish)) fail(files.permissions, "grant of '" + subject + "': not_after '" + not_after + "' is not YYYY-MM-DDTHH:MM:SS");
    const std::time_t now = std::time(nullptr);
    if (now < begin) fail(files.permissions, "grant of '" + subject + "' is not valid before " + not_before + ", now is " + utc_now() + kClockHint);
    if (now > finish) fail(files.permissions, "grant of '" + subject + "' expired " + not_after + ", now is " + utc_now() + kClockHint);
    return;
  }
  std::string listed;
  for (const auto& s : subjects) listed += (listed.empty() ? "'" : ", '") + s + "'";
  fail(files.permissions, "has no grant for the subject of '" + files.certificate + "', '" + subject +
                              "' (RFC 2253 order; its grants: " + (listed.empty() ? "none" : listed) + ")");
}

}  // namespace

std::string ResolveEnclave(const std::string& dir, std::string_view role) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw TransportError("security: '" + dir + "' is not a folder");
  if (fs::exists(fs::path(dir) / "cert.pem", ec)) return dir;
  const fs::path sub = fs::path(dir) / std::string(role);
  if (fs::exists(sub / "cert.pem", ec)) return sub.string();
  throw TransportError("security: '" + dir + "' is neither an enclave (no cert.pem) nor a keystore folder with a '" +
                       std::string(role) + "' enclave (no " + (sub / "cert.pem").string() +
                       "; scripts/make-security.sh OUT makes OUT/enclaves/" + std::string(role) + ")");
}

EnclaveFiles CheckEnclave(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw TransportError("security: '" + dir + "' is not a folder");
  const fs::path root = fs::absolute(dir, ec);
  EnclaveFiles files;
  files.dir = root.string();
  files.identity_ca = (root / "identity_ca.cert.pem").string();
  files.certificate = (root / "cert.pem").string();
  files.private_key = (root / "key.pem").string();
  files.permissions_ca = (root / "permissions_ca.cert.pem").string();
  files.governance = (root / "governance.p7s").string();
  files.permissions = (root / "permissions.p7s").string();
  // Every file's presence first, so a half-copied enclave names its first missing file.
  for (const auto* path : {&files.identity_ca, &files.certificate, &files.private_key, &files.permissions_ca,
                           &files.governance, &files.permissions}) {
    read_file(*path);
  }

  const Cert identity_ca = load_certificate(files.identity_ca);
  const Cert cert = load_certificate(files.certificate);
  check_validity(files.identity_ca, identity_ca.get());
  check_validity(files.certificate, cert.get());
  if (X509_verify(cert.get(), X509_get0_pubkey(identity_ca.get())) != 1) {
    fail(files.certificate, "is not issued by the identity CA '" + files.identity_ca + "'");
  }
  {
    const std::string text = read_file(files.private_key);
    std::unique_ptr<EVP_PKEY, KeyFree> key(
        PEM_read_bio_PrivateKey(memory_bio(text).get(), nullptr, nullptr, const_cast<char*>("")));
    if (!key) fail(files.private_key, "is not an unencrypted PEM private key");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      fail(files.private_key, "is not the key of '" + files.certificate + "'");
    }
  }

  const Cert permissions_ca = load_certificate(files.permissions_ca);
  check_validity(files.permissions_ca, permissions_ca.get());
  const std::string governance = signed_content(files.governance, permissions_ca.get(), files.permissions_ca);
  if (governance.find("<domain_access_rules>") == std::string::npos) {
    fail(files.governance, "signs no <domain_access_rules> (is it a permissions file?)");
  }
  const std::string permissions = signed_content(files.permissions, permissions_ca.get(), files.permissions_ca);
  if (permissions.find("<permissions>") == std::string::npos) {
    fail(files.permissions, "signs no <permissions> (is it a governance file?)");
  }
  check_grant(files, permissions, subject_rfc2253(cert.get()));
  return files;
}

void AddSecurity(const EnclaveFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  auto& properties = qos->properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    for (auto& p : properties) {
      if (p.name() == name) {
        p.value() = value;
        return;
      }
    }
    properties.emplace_back(name, value);
  };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(pki + "identity_ca", "file://" + files.identity_ca);
  set(pki + "identity_certificate", "file://" + files.certificate);
  set(pki + "private_key", "file://" + files.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", "file://" + files.permissions_ca);
  set(access + "governance", "file://" + files.governance);
  set(access + "permissions", "file://" + files.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  set(std::string(kSessionKeyBlocksProperty), std::string(kSessionKeyBlocks));
}

}  // namespace dockplan::transport
