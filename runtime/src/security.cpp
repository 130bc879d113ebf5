#include "security.hpp"

#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace servoflow {

namespace {

template <class T, void (*F)(T*)> struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;

constexpr int kMaxDomain = 232;

[[noreturn]] void fail(const std::string& what) {
  unsigned long e = ERR_get_error();
  std::string detail;
  if (e) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    detail = std::string(" (") + buf + ")";
  }
  ERR_clear_error();
  throw std::runtime_error(what + detail);
}

void write_file(const fs::path& f, const std::string& text, bool secret = false) {
  {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("security: cannot write " + f.string());
    out << text;
  }
  if (secret) chmod(f.c_str(), 0600);
}

Cert read_cert(const fs::path& f) {
  Bio b(BIO_new_file(f.c_str(), "r"));
  if (!b) throw std::runtime_error("security: cannot read " + f.string());
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail("security: " + f.string() + " is not a PEM certificate");
  return c;
}

Key read_key(const fs::path& f) {
  Bio b(BIO_new_file(f.c_str(), "r"));
  if (!b) throw std::runtime_error("security: cannot read " + f.string());
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) fail("security: " + f.string() + " is not a PEM private key");
  return k;
}

std::string pem_of(X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(b.get(), c);
  char* data = nullptr;
  long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string pem_of(EVP_PKEY* k) {
  Bio b(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr);
  char* data = nullptr;
  long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string subject_of(X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string time_text(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// ISO 8601 (the permissions' validity), `offset_s` from now.
std::string iso_time(long long offset_s) {
  std::time_t t = std::time(nullptr) + static_cast<std::time_t>(offset_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext) fail("security: cannot make a certificate extension");
  X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
}

Key make_key() {
  Key k(EVP_EC_gen("P-256"));
  if (!k) fail("security: cannot make an EC P-256 key");
  return k;
}

// A certificate for `key` named O=servoflow, CN=`cn`, signed by `issuer_key` (self-signed when
// `issuer` is null: the CA).
Cert make_cert(EVP_PKEY* key, const std::string& cn, X509* issuer, EVP_PKEY* issuer_key, long long from_s, long long to_s) {
  Cert c(X509_new());
  X509_set_version(c.get(), 2);
  std::uint64_t serial = 0;
  RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial);
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(c.get()), serial >> 1);
  X509_gmtime_adj(X509_getm_notBefore(c.get()), static_cast<long>(from_s));
  X509_gmtime_adj(X509_getm_notAfter(c.get()), static_cast<long>(to_s));
  X509_set_pubkey(c.get(), key);
  X509_NAME* name = X509_get_subject_name(c.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("servoflow"), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509* signer = issuer ? issuer : c.get();
  X509_set_issuer_name(c.get(), X509_get_subject_name(signer));
  if (!issuer) {
    add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_ext(c.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(c.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_ext(c.get(), signer, NID_subject_key_identifier, "hash");
  if (X509_sign(c.get(), issuer_key, EVP_sha256()) == 0) fail("security: cannot sign the certificate of " + cn);
  return c;
}

// S/MIME, detached, text: the form Fast DDS's Access-Permissions plugin reads.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) fail("security: cannot sign a document");
  Bio data(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), data.get(), flags) != 1) fail("security: cannot write a signed document");
  char* buf = nullptr;
  long n = BIO_get_mem_data(out.get(), &buf);
  return std::string(buf, static_cast<std::size_t>(n));
}

// The signed document's content if its signature verifies against `ca`; else throws.
std::string smime_verify(const fs::path& file, X509* ca, const std::string& what) {
  Bio f(BIO_new_file(file.c_str(), "r"));
  if (!f) throw std::runtime_error("security: " + what + " " + file.string() + " is missing");
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(f.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail("security: " + what + " " + file.string() + " is not an S/MIME signed document");
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    ERR_clear_error();
    throw std::runtime_error("security: the signature of " + what + " " + file.string() +
                             " does not verify against ca.cert.pem: the file was changed after it was signed, or "
                             "another CA signed it (run `servoflow security init` again)");
  }
  char* buf = nullptr;
  long n = BIO_get_mem_data(out.get(), &buf);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string domains_xml() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxDomain) + "</max></id_range></domains>";
}

// No unauthenticated participant joins; discovery, liveliness, every submessage and every
// topic's data are encrypted; reading and writing a topic need a grant.
std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      )" + domains_xml() + R"(
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string topics_xml(const char* kind, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string s = std::string("        <") + kind + "><topics>\n";
  for (const auto& t : topics) s += "          <topic>" + xml_escape(t) + "</topic>\n";
  return s + "        </topics></" + kind + ">\n";
}

std::string permissions_xml(const IdentityGrant& g, const std::string& subject, long long from_s, long long to_s) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" + xml_escape(g.name) + R"(">
      <subject_name>)" + xml_escape(subject) + R"(</subject_name>
      <validity><not_before>)" + iso_time(from_s) + "</not_before><not_after>" + iso_time(to_s) + R"(</not_after></validity>
      <allow_rule>
        )" + domains_xml() + "\n" + topics_xml("publish", g.publish) + topics_xml("subscribe", g.subscribe) +
         R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

std::vector<std::string> identities_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "cert.pem")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void check_validity(X509* c, const std::string& what) {
  if (X509_cmp_current_time(X509_get0_notAfter(c)) < 0)
    throw std::runtime_error("security: " + what + " expired on " + time_text(X509_get0_notAfter(c)) +
                             " (make new credentials with `servoflow security init`)");
  if (X509_cmp_current_time(X509_get0_notBefore(c)) > 0)
    throw std::runtime_error("security: " + what + " is not valid before " + time_text(X509_get0_notBefore(c)) +
                             " (is this machine's clock right?)");
}

}  // namespace

std::string identity_subject(const std::string& graph_name, const std::string& identity) {
  return "CN=servoflow/" + graph_name + "/" + identity + ",O=servoflow";
}

Credentials check_credentials(const std::string& dir_text, const std::string& identity) {
  const fs::path dir = fs::absolute(dir_text);
  if (!fs::is_directory(dir))
    throw std::runtime_error("security: " + dir.string() + " is not a folder (make it with `servoflow security init " +
                             dir_text + " --graph GRAPH`)");
  const fs::path id_dir = dir / identity;
  if (!fs::exists(id_dir / "cert.pem")) {
    std::string valid;
    for (const auto& n : identities_in(dir)) valid += (valid.empty() ? "" : ", ") + n;
    throw std::runtime_error("security: " + dir.string() + " has no identity '" + identity + "'; it has: " +
                             (valid.empty() ? "none" : valid));
  }
  Cert ca = read_cert(dir / "ca.cert.pem");
  check_validity(ca.get(), "the CA certificate " + (dir / "ca.cert.pem").string());
  Cert cert = read_cert(id_dir / "cert.pem");
  const std::string what = "the certificate of '" + identity + "' (" + (id_dir / "cert.pem").string() + ")";
  Key ca_pub(X509_get_pubkey(ca.get()));
  if (X509_verify(cert.get(), ca_pub.get()) != 1) {
    ERR_clear_error();
    throw std::runtime_error("security: " + what + " is not signed by " + (dir / "ca.cert.pem").string());
  }
  check_validity(cert.get(), what);
  Key key = read_key(id_dir / "key.pem");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw std::runtime_error("security: " + (id_dir / "key.pem").string() + " is not the key of " + what);
  }
  smime_verify(dir / "governance.p7s", ca.get(), "the governance");
  const std::string perms = smime_verify(id_dir / "permissions.p7s", ca.get(), "the permissions of '" + identity + "'");
  const std::string subject = subject_of(cert.get());
  if (perms.find("<subject_name>" + xml_escape(subject) + "</subject_name>") == std::string::npos)
    throw std::runtime_error("security: the permissions of '" + identity + "' grant nothing to " + subject +
                             ", the subject of its certificate");
  Credentials c;
  c.identity_ca = c.permissions_ca = (dir / "ca.cert.pem").string();
  c.certificate = (id_dir / "cert.pem").string();
  c.private_key = (id_dir / "key.pem").string();
  c.governance = (dir / "governance.p7s").string();
  c.permissions = (id_dir / "permissions.p7s").string();
  return c;
}

void write_credentials(const std::string& dir_text, const std::string& graph_name, const std::vector<IdentityGrant>& grants,
                       long long valid_from_s, long long valid_to_s) {
  const fs::path dir = dir_text;
  fs::create_directories(dir);
  Key ca_key;
  Cert ca;
  if (fs::exists(dir / "ca.cert.pem") && fs::exists(dir / "ca.key.pem")) {
    ca = read_cert(dir / "ca.cert.pem");
    ca_key = read_key(dir / "ca.key.pem");
  } else {
    ca_key = make_key();
    // The CA outlives its identities by a day, so an identity's own dates decide its validity.
    ca = make_cert(ca_key.get(), "servoflow CA", nullptr, ca_key.get(), std::min(valid_from_s, 0LL) - 86400,
                   std::max(valid_to_s, 0LL) + 86400);
    write_file(dir / "ca.key.pem", pem_of(ca_key.get()), true);
    write_file(dir / "ca.cert.pem", pem_of(ca.get()));
  }
  const std::string gov = governance_xml();
  write_file(dir / "governance.xml", gov);
  write_file(dir / "governance.p7s", smime_sign(gov, ca.get(), ca_key.get()));
  for (const IdentityGrant& g : grants) {
    const fs::path id_dir = dir / g.name;
    fs::create_directories(id_dir);
    Key key = make_key();
    Cert cert = make_cert(key.get(), "servoflow/" + graph_name + "/" + g.name, ca.get(), ca_key.get(), valid_from_s,
                          valid_to_s);
    write_file(id_dir / "key.pem", pem_of(key.get()), true);
    write_file(id_dir / "cert.pem", pem_of(cert.get()));
    const std::string perms = permissions_xml(g, subject_of(cert.get()), valid_from_s, valid_to_s);
    write_file(id_dir / "permissions.xml", perms);
    write_file(id_dir / "permissions.p7s", smime_sign(perms, ca.get(), ca_key.get()));
  }
}

}  // namespace servoflow
