#pragma once
// DDS Security credentials of a graph (servoflow security init) and their checks at start. The
// files are made and checked with OpenSSL's libcrypto; Fast DDS's builtin plugins read them.
//
// Layout of a security folder:
//   ca.cert.pem ca.key.pem      the certificate authority (identity CA and permissions CA)
//   governance.xml .p7s         domain rules: authenticated, encrypted, access-controlled topics
//   <identity>/cert.pem key.pem the identity's certificate and private key (EC P-256)
//   <identity>/permissions.xml .p7s   what the identity may publish and subscribe
// Identities: every process of the graph, "all" (the whole graph in one process), "observer".

#include <cstdint>
#include <string>
#include <vector>

namespace servoflow {

// Absolute paths of what a participant needs.
struct Credentials {
  std::string identity_ca, certificate, private_key;
  std::string permissions_ca, governance, permissions;
};

// Finds the identity's files in `dir` and checks them the way Fast DDS will, so that a problem is
// reported by name instead of as "cannot create a participant": files present, certificate
// signed by the CA and valid now, key matching it, governance and permissions signed by the CA
// (not changed since), permissions granted to this certificate's subject. Throws
// std::runtime_error with the reason.
Credentials check_credentials(const std::string& dir, const std::string& identity);

// What an identity may do, in DDS topic names ("sf/motor/command").
struct IdentityGrant {
  std::string name;  // folder name: a process, "all", "observer"
  std::vector<std::string> publish, subscribe;
};

// Writes the CA (unless `dir` has one: then it is reused), the governance and one identity per
// grant, all signed. Certificates are valid from `valid_from_s` to `valid_to_s` seconds from now
// (negative = in the past: how the tests make an expired certificate). Throws std::runtime_error.
void write_credentials(const std::string& dir, const std::string& graph_name, const std::vector<IdentityGrant>& grants,
                       long long valid_from_s, long long valid_to_s);

// The subject a graph's identity certificate names.
std::string identity_subject(const std::string& graph_name, const std::string& identity);

}  // namespace servoflow
