#include "common/dds_options.hpp"

#include "imupos/cli/parse.hpp"
#include "imupos/cli/program.hpp"
#include "imupos/dds/convert.hpp"

namespace imupos::clients {

void AddDdsOptions(CLI::App& app, DdsOptions* options) {
  cli::AddDomainId(app, &options->domain, "DDS domain");
  app.add_option("--qos", options->qos,
                 "QoS profile file (default: the shipped config/imupos_qos.xml)")
      ->type_name("FILE");
  app.add_option("--dds-profile", options->dds_profile,
                 "network | network_udp | loopback | loopback_udp: where the DDS traffic may go "
                 "(docs/topics.md)")
      ->type_name("NAME")
      ->capture_default_str();
  app.add_option("--dds-interfaces", options->interfaces,
                 "IPv4 addresses of this host, comma-separated: the only interfaces the DDS "
                 "traffic over UDP may use (default: the profile's own choice; docs/security.md)")
      ->type_name("ADDRESSES")
      ->check(CLI::Validator(
          [](std::string& value) { return cli::InterfaceAddressesProblem(value); }, ""));
  SecurityOptions& security = options->security;
  const std::string group = "DDS Security (docs/security.md; none: an open participant)";
  CLI::Option* dir =
      app.add_option("--security-dir", security.dir,
                     "the directory scripts/security.sh made: the CAs and governance in it, "
                     "the identity's certificate, key and permissions in DIR/NAME/")
          ->type_name("DIR")
          ->group(group);
  CLI::Option* identity =
      app.add_option("--identity", security.identity,
                     "whose identity in --security-dir (device-0, client-0, operator, ...)")
          ->type_name("NAME")
          ->group(group);
  dir->needs(identity);
  identity->needs(dir);
  dds::SecurityFiles& files = security.files;
  const auto file = [&app, &group](const std::string& name, std::string* value,
                                   const std::string& help) {
    app.add_option(name, *value, help + " (replaces --security-dir's)")
        ->type_name("FILE")
        ->group(group);
  };
  file("--identity-ca", &files.identity_ca, "PEM certificate of the identity CA");
  file("--identity-certificate", &files.identity_certificate, "PEM certificate of this client");
  file("--private-key", &files.private_key, "PEM private key of that certificate");
  file("--permissions-ca", &files.permissions_ca, "PEM certificate of the permissions CA");
  file("--governance", &files.governance, "S/MIME-signed governance");
  file("--permissions", &files.permissions, "S/MIME-signed permissions of this client");
}

dds::SecurityFiles SecurityFilesOf(const SecurityOptions& options) {
  dds::SecurityFiles resolved;
  if (!options.dir.empty()) resolved = dds::SecurityFilesInDir(options.dir, options.identity);
  bool any = resolved.enabled;
  for (const dds::SecurityFileField& file : dds::SecurityFileFields()) {
    const std::string& given = options.files.*file.path;
    if (given.empty()) continue;
    resolved.*file.path = given;
    any = true;
  }
  if (!any) return {};
  resolved.enabled = true;
  std::string missing;
  for (const dds::SecurityFileField& file : dds::SecurityFileFields()) {
    if (!(resolved.*file.path).empty()) continue;
    std::string option = file.name;
    for (char& c : option) c = c == '_' ? '-' : c;
    missing += (missing.empty() ? "--" : ", --") + option;
  }
  if (!missing.empty()) {
    throw cli::UsageError("DDS Security needs --security-dir DIR --identity NAME or every file: " +
                          missing + " missing");
  }
  return resolved;
}

std::vector<std::string> InterfacesOf(const DdsOptions& options) {
  std::vector<std::string> addresses;
  const std::string broken = cli::ParseInterfaceAddresses(options.interfaces, &addresses);
  if (!broken.empty()) {
    throw cli::UsageError("--dds-interfaces " + options.interfaces + ": " +
                          cli::InterfaceAddressesRule() + ": " + broken);
  }
  return addresses;
}

CLI::Option* AddDeviceId(CLI::App& app, const std::string& name, std::string* value,
                         const std::string& help) {
  return app.add_option(name, *value, help)
      ->type_name("ID")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.empty() || v.size() > dds::kMaxDeviceIdLength
                       ? "'" + v + "' must have 1 to 15 characters"
                       : std::string();
          },
          ""));
}

}  // namespace imupos::clients
