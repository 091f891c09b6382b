// DDS Security (docs/security.md): the files a secured participant needs and the Fast DDS 2.9
// builtin plugins they configure — authentication (builtin.PKI-DH: identity CA, the
// participant's certificate and private key), access control (builtin.Access-Permissions:
// permissions CA, the signed governance and permissions documents) and cryptography
// (builtin.AES-GCM-GMAC). The identity CA and the permissions CA are two files: Fast DDS 2.9.1
// mishandles a chain of trust with one CA for both (scripts/security.sh makes two).
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

namespace imupos::dds {

struct SecurityFiles {
  bool enabled = false;              // false: an open participant, the other fields unused
  std::string identity_ca;           // PEM certificate of the CA that signs identities
  std::string identity_certificate;  // PEM certificate of this participant, signed by it
  std::string private_key;           // PEM private key of that certificate
  std::string permissions_ca;        // PEM certificate of the CA that signs the documents
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions of this participant
};

// The files of identity NAME in a directory scripts/security.sh made (enabled):
// DIR/identity_ca.pem, DIR/permissions_ca.pem, DIR/governance.p7s, DIR/NAME/cert.pem,
// DIR/NAME/key.pem and DIR/NAME/permissions.p7s.
SecurityFiles SecurityFilesInDir(const std::string& dir, const std::string& identity);

// The six files by name ("identity_ca", ...), for checks and messages: files.*path.
struct SecurityFileField {
  const char* name;
  std::string SecurityFiles::*path;
};
const std::vector<SecurityFileField>& SecurityFileFields();

// What is wrong with the files of an enabled SecurityFiles, one line each ("private_key
// /x/key.pem: cannot be read: No such file or directory"); empty when each names a readable
// regular file (or when security is not enabled). Their contents are checked by Fast DDS when
// the participant is made.
std::vector<std::string> CheckSecurityFiles(const SecurityFiles& files);

// What Fast DDS would refuse in the files' contents, named by file, one line each; empty when
// none: the identity certificate must verify against the identity CA (and be within its
// validity period), the private key must be the certificate's, and the governance and the
// permissions must be S/MIME documents whose signature verifies against the permissions CA
// (a tampered or re-signed document does not), and the governance must not ask for RTPS
// protection (rtps_protection_kind other than NONE), which Fast DDS 2.9.1 cannot serve without
// aborting under load (docs/security.md). Fast DDS itself says only that the participant could
// not be created. Call after CheckSecurityFiles found nothing.
std::vector<std::string> VerifySecurityFiles(const SecurityFiles& files);

// "file:///abs/path" for a path (a relative one is made absolute against the working directory).
std::string FileUri(const std::string& path);

// Adds the dds.sec.* properties of the three builtin plugins for files to qos (nothing when not
// enabled).
void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastdds::dds::DomainParticipantQos* qos);

}  // namespace imupos::dds
