#pragma once
// DDS-Security for the participant factory (docs/security.md): Fast DDS's builtin plugins
// (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC crypto) configured from a ROS 2 SROS2
// enclave folder. Fast DDS refuses a bad enclave with only "initialization error" in its log, so
// the enclave is checked here first and every error names the file and what is wrong with it.

#include <string>
#include <string_view>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace dockplan::transport {

/// The six files of an enclave (absolute paths), as `scripts/make-security.sh` and
/// `ros2 security create_enclave` lay them out.
struct EnclaveFiles {
  std::string dir;
  std::string identity_ca;     ///< identity_ca.cert.pem: the CA that issued every peer's cert
  std::string certificate;     ///< cert.pem: this participant's identity
  std::string private_key;     ///< key.pem: its key (unencrypted PEM)
  std::string permissions_ca;  ///< permissions_ca.cert.pem: the CA that signed governance and grants
  std::string governance;      ///< governance.p7s: what the domain protects (signed)
  std::string permissions;     ///< permissions.p7s: what this identity may publish and subscribe (signed)
};

/// `dir` itself when it is an enclave (holds cert.pem), else `dir/role` when that is one: a
/// command with one role accepts its enclave or the keystore's `enclaves` folder, and a command
/// that runs several roles (sim, servo-bench) finds each. Throws TransportError naming the paths
/// tried.
std::string ResolveEnclave(const std::string& dir, std::string_view role);

/// Checks the enclave in `dir` the way Fast DDS will, but says what is wrong: every file present
/// and readable; the certificate valid now and issued by the identity CA, the key its key;
/// governance and permissions signed by the permissions CA; a grant for the certificate's subject
/// (RFC 2253 order) that is valid now. Validity is on the wall clock: a station without a set
/// clock fails, and the message says so. Throws TransportError naming the file.
EnclaveFiles CheckEnclave(const std::string& dir);

/// Turns on the builtin security plugins with these files (participant properties `dds.sec.*`).
void AddSecurity(const EnclaveFiles& files, eprosima::fastdds::dds::DomainParticipantQos* qos);

/// AES blocks (16 bytes) one session key encrypts before the crypto plugin derives the next one,
/// as the participant and endpoint property Fast DDS reads. Its default, 32 blocks, derived a key
/// (an HMAC-SHA256, slow under OpenSSL 3.0's locks) for nearly every sample of a service's size:
/// nearly a quarter of a secured service's CPU. 2^20 blocks (16 MiB per key) is far inside
/// AES-GCM's limits; DataWriterQos and DataReaderQos carry it too (topic_qos.cpp).
inline constexpr std::string_view kSessionKeyBlocksProperty = "dds.sec.crypto.maxblockspersession";
inline constexpr std::string_view kSessionKeyBlocks = "1048576";

}  // namespace dockplan::transport
