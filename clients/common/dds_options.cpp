#include "common/dds_options.hpp"

#include "imupos/cli/parse.hpp"
#include "imupos/cli/program.hpp"

namespace imupos::clients {

bool ParseDdsOption(const std::string& k, const std::string& v, DdsOptions* options) {
  if (k == "--domain") {
    if (!cli::ParseDomainId(v, &options->domain)) {
      throw cli::UsageError("--domain " + v + ": must be " + cli::DomainIdRule());
    }
  } else if (k == "--qos") {
    options->qos = v;
  } else if (k == "--dds-profile") {
    options->dds_profile = v;
  } else {
    return false;
  }
  return true;
}

}  // namespace imupos::clients
