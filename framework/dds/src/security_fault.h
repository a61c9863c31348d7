// Why Fast DDS may have refused a participant's DDS Security files, in cgda's
// words: Fast DDS 2.9 says only that the participant could not be made (and
// logs nothing at its default verbosity). Private to cgda_dds.
#pragma once

#include <string>

#include "cgda/dds/security.h"

namespace cgda::dds {

// The first of these checks that fails, naming the file(s) and the check;
// empty when all pass:
// - the CA certificates and the identity certificate are PEM certificates,
//   the private key an unencrypted PEM key, the documents S/MIME;
// - the private key is the certificate's;
// - the certificate verifies against the identity CA (signature and
//   validity dates);
// - the governance and permissions documents are signed by the
//   permissions CA;
// - the permissions' <subject_name> is the certificate's subject, and the
//   time now is inside their <validity>.
std::string security_fault(const SecurityFiles& files);

}  // namespace cgda::dds
