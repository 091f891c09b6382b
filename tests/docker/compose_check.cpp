// compose_check: reads a docker compose file with yaml-cpp (no Docker engine or compose plugin
// needed) and checks the part of the compose specification docker/compose.yaml uses, strictly:
// unknown keys are errors, every service runs the one image with an exec-form command, bind
// mounts and the build context exist, depends_on names services (with a health check where it
// waits for health). It then prints every command (and health check) with the container paths
// in it mapped to host paths, so that tests/docker/compose_commands_test.sh can run them against
// the built or the installed binaries.
//
//   compose_check --compose FILE [--map CONTAINER=HOST]... [--path DIR]...
//                 [--resolve SERVICE:CONTAINER_PATH]
//   compose_check --exposure-only OVERLAY   only the ports and network_mode of an overlay file
// --map   a path of the image (longest prefix wins; a service's bind mounts win over the image)
// --path  the image's PATH, searched for a program named without a slash
// --resolve  print the host path of one container path as SERVICE sees it, and exit
// Output, one line per item, tab-separated:
//   SERVICE  command|healthcheck  PROFILES(comma-separated or -)  PROGRAM  ARG...
//   SERVICE  env  -  KEY=VALUE
// Exit codes: 0 valid, 1 the file breaks a rule (each problem on stderr), 2 usage error.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Mapping {
  std::string container;  // absolute, without a trailing slash
  fs::path host;
};

std::vector<std::string> g_errors;

void Error(const std::string& where, const std::string& what) {
  g_errors.push_back(where + ": " + what);
}

std::string Trimmed(std::string p) {
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

// The host path of a container path under the longest matching prefix, or empty.
fs::path MapPath(const std::string& container_path, const std::vector<Mapping>& maps) {
  const Mapping* best = nullptr;
  for (const auto& m : maps) {
    const auto& c = m.container;
    const bool match = container_path == c || (container_path.size() > c.size() &&
                                               container_path.compare(0, c.size(), c) == 0 &&
                                               container_path[c.size()] == '/');
    if (match && (best == nullptr || c.size() > best->container.size())) best = &m;
  }
  if (best == nullptr) return {};
  if (container_path.size() == best->container.size()) return best->host;
  return best->host / container_path.substr(best->container.size() + 1);
}

bool IsScalar(const YAML::Node& n) { return n && n.IsScalar(); }

// Compose durations: 1m30s, 10s, 500ms, ...
bool IsDuration(const std::string& s) {
  static const std::regex re("^([0-9]+(\\.[0-9]+)?(us|ms|s|m|h))+$");
  return std::regex_match(s, re);
}

void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& where) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (key.rfind("x-", 0) == 0) continue;  // extension fields are free-form by the spec
    if (allowed.count(key) == 0) Error(where, "unknown key '" + key + "'");
  }
}

// Whether a container port is one DDS uses: the RTPS ports of every domain (7400 + 250 * domain
// + offsets below 250, domains 0 to 232) or the port a discovery server's command listens on
// (fast-discovery-server -p, 11811 when not given).
bool IsDdsPort(long port, const std::vector<std::string>& command) {
  if (port >= 7400 && port < 7400 + 250 * 233) return true;
  if (command.empty() || command[0].find("fast-discovery-server") == std::string::npos) {
    return false;
  }
  long listen = 11811;
  for (std::size_t i = 1; i + 1 < command.size(); ++i) {
    if (command[i] == "-p" || command[i] == "--port") {
      listen = std::strtol(command[i + 1].c_str(), nullptr, 10);
    }
  }
  return port == listen;
}

struct Service {
  std::string name;
  std::vector<Mapping> mounts;  // this service's bind mounts
  std::string profiles = "-";
  std::vector<std::string> command;
  std::vector<std::string> healthcheck;  // after "CMD"; empty when disabled or absent
  bool healthcheck_disabled = false;
  std::map<std::string, std::string> environment;
};

std::vector<std::string> StringList(const YAML::Node& n, const std::string& where) {
  std::vector<std::string> out;
  if (!n || !n.IsSequence()) {
    Error(where, "must be a list of strings (exec form)");
    return out;
  }
  for (const auto& e : n) {
    if (!e.IsScalar()) {
      Error(where, "every element must be a string");
      continue;
    }
    out.push_back(e.as<std::string>());
  }
  return out;
}

// What a service exposes on the host: its published ports (only on the host's loopback, one port
// each) and host networking (refused). Also run alone on overlay files (--exposure-only).
void CheckExposure(const YAML::Node& s, const std::string& where) {
  if (s["ports"]) {
    // HOST_ADDRESS:HOST_PORT:CONTAINER_PORT[/udp|/tcp], one port each. Without an address docker
    // publishes on every interface of the host; a range publishes many ports at once.
    static const std::regex port("^(([0-9.]+):)?([0-9]+):([0-9]+)(/(udp|tcp))?$");
    static const std::regex range("^(.*:)?[0-9]+-[0-9]+:[0-9]+-[0-9]+(/(udp|tcp))?$");
    const std::vector<std::string> command = s["command"] && s["command"].IsSequence()
                                                 ? s["command"].as<std::vector<std::string>>()
                                                 : std::vector<std::string>{};
    for (const auto& p : StringList(s["ports"], where + ".ports")) {
      std::smatch m;
      if (std::regex_match(p, range)) {
        Error(where + ".ports", "'" + p +
                                    "' publishes a range of ports (DDS's RTPS range is "
                                    "never to be opened on the host)");
      } else if (!std::regex_match(p, m, port)) {
        Error(where + ".ports", "'" + p + "' is not HOST_ADDRESS:HOST_PORT:CONTAINER_PORT[/udp]");
      } else if (m[2].str().rfind("127.", 0) != 0) {
        const std::string what = IsDdsPort(std::strtol(m[4].str().c_str(), nullptr, 10), command)
                                     ? "a DDS port (RTPS, or the discovery server's -p)"
                                     : "a port";
        Error(where + ".ports", "'" + p + "' publishes " + what +
                                    " beyond the host's loopback: only 127.x.x.x:PORT:PORT may "
                                    "be published");
      }
    }
  }
  if (s["network_mode"] && s["network_mode"].as<std::string>("") == "host") {
    Error(where + ".network_mode",
          "host puts the container's DDS sockets on every interface of the host: the demo keeps "
          "DDS on the compose network (docs/docker.md: host networking with "
          "service.dds_interfaces)");
  }
}

Service ReadService(const std::string& name, const YAML::Node& s, const fs::path& dir,
                    const std::set<std::string>& all_services) {
  const std::string where = "services." + name;
  Service svc;
  svc.name = name;
  if (!s.IsMap()) {
    Error(where, "must be a mapping");
    return svc;
  }
  CheckKeys(s,
            {"image", "build", "command", "volumes", "environment", "healthcheck", "depends_on",
             "restart", "profiles", "ports", "stop_grace_period", "network_mode", "ipc"},
            where);
  if (!IsScalar(s["image"])) Error(where, "needs an image");
  if (s["build"]) {
    const YAML::Node b = s["build"];
    if (!b.IsMap() || !IsScalar(b["context"]) || !IsScalar(b["dockerfile"])) {
      Error(where + ".build", "needs context and dockerfile");
    } else {
      CheckKeys(b, {"context", "dockerfile"}, where + ".build");
      const fs::path context = dir / b["context"].as<std::string>();
      if (!fs::is_directory(context))
        Error(where + ".build.context", context.string() + " is not a directory");
      const fs::path dockerfile = context / b["dockerfile"].as<std::string>();
      if (!fs::is_regular_file(dockerfile)) {
        Error(where + ".build.dockerfile", dockerfile.string() + " does not exist");
      }
    }
  }
  svc.command = StringList(s["command"], where + ".command");
  if (svc.command.empty()) Error(where + ".command", "is missing or empty");

  if (s["volumes"]) {
    for (const auto& v : StringList(s["volumes"], where + ".volumes")) {
      // SRC:DST or SRC:DST:MODE; a bind mount's SRC is a path (./ ../ or /).
      const auto first = v.find(':');
      if (first == std::string::npos) {
        Error(where + ".volumes", "'" + v + "' is not SRC:DST");
        continue;
      }
      const auto second = v.find(':', first + 1);
      const std::string src = v.substr(0, first);
      const std::string dst =
          v.substr(first + 1, second == std::string::npos ? std::string::npos : second - first - 1);
      const std::string mode = second == std::string::npos ? "rw" : v.substr(second + 1);
      if (mode != "ro" && mode != "rw")
        Error(where + ".volumes", "'" + v + "': mode must be ro or rw");
      if (dst.empty() || dst[0] != '/')
        Error(where + ".volumes", "'" + v + "': target must be absolute");
      if (src.rfind("./", 0) == 0 || src.rfind("../", 0) == 0 || src.rfind('/', 0) == 0) {
        const fs::path host = fs::weakly_canonical(src[0] == '/' ? fs::path(src) : dir / src);
        if (!fs::exists(host))
          Error(where + ".volumes", "'" + v + "': " + host.string() + " does not exist");
        svc.mounts.push_back({Trimmed(dst), host});
      } else {
        Error(where + ".volumes", "'" + v + "': only bind mounts are used here");
      }
    }
  }
  if (s["environment"]) {
    const YAML::Node e = s["environment"];
    if (!e.IsMap()) {
      Error(where + ".environment", "must be a mapping KEY: value");
    } else {
      for (const auto& kv : e) {
        if (!kv.second.IsScalar() && !kv.second.IsNull()) {
          Error(where + ".environment",
                "value of " + kv.first.as<std::string>() + " must be a string");
          continue;
        }
        svc.environment[kv.first.as<std::string>()] =
            kv.second.IsNull() ? "" : kv.second.as<std::string>();
      }
    }
  }
  if (s["healthcheck"]) {
    const YAML::Node h = s["healthcheck"];
    CheckKeys(h, {"test", "interval", "timeout", "start_period", "retries", "disable"},
              where + ".healthcheck");
    if (h["disable"]) {
      svc.healthcheck_disabled = h["disable"].as<bool>(false);
      if (!svc.healthcheck_disabled)
        Error(where + ".healthcheck.disable", "only 'true' is meaningful");
      if (h["test"]) Error(where + ".healthcheck", "disable and test together");
    } else {
      auto test = StringList(h["test"], where + ".healthcheck.test");
      if (test.size() < 2 || test[0] != "CMD") {
        Error(where + ".healthcheck.test", "must be [\"CMD\", program, args...]");
      } else {
        svc.healthcheck.assign(test.begin() + 1, test.end());
      }
      for (const char* k : {"interval", "timeout", "start_period"}) {
        if (h[k] && (!IsScalar(h[k]) || !IsDuration(h[k].as<std::string>()))) {
          Error(where + ".healthcheck." + k, "must be a duration such as 10s");
        }
      }
      if (h["retries"] && h["retries"].as<int>(-1) < 1)
        Error(where + ".healthcheck.retries", "must be >= 1");
    }
  }
  if (s["depends_on"]) {
    const YAML::Node d = s["depends_on"];
    if (!d.IsMap()) {
      Error(where + ".depends_on", "must be a mapping service: {condition: ...}");
    } else {
      for (const auto& kv : d) {
        const std::string dep = kv.first.as<std::string>();
        if (all_services.count(dep) == 0) Error(where + ".depends_on", "unknown service " + dep);
        const std::string cond = kv.second["condition"].as<std::string>("");
        if (cond != "service_started" && cond != "service_healthy" &&
            cond != "service_completed_successfully") {
          Error(where + ".depends_on." + dep,
                "condition '" + cond + "' is not a compose condition");
        }
      }
    }
  }
  if (s["restart"]) {
    const std::string r = s["restart"].as<std::string>("");
    if (r != "no" && r != "always" && r != "on-failure" && r != "unless-stopped") {
      Error(where + ".restart", "'" + r + "' is not no | always | on-failure | unless-stopped");
    }
  }
  if (s["profiles"]) {
    std::string joined;
    for (const auto& p : StringList(s["profiles"], where + ".profiles"))
      joined += (joined.empty() ? "" : ",") + p;
    if (!joined.empty()) svc.profiles = joined;
  }
  CheckExposure(s, where);
  if (s["stop_grace_period"] && !IsDuration(s["stop_grace_period"].as<std::string>(""))) {
    Error(where + ".stop_grace_period", "must be a duration");
  }
  return svc;
}

// Maps one argument: absolute paths must exist on the host under a mount or the image's map.
std::string MapArg(const std::string& arg, const std::vector<Mapping>& maps,
                   const std::string& where) {
  if (arg.empty() || arg[0] != '/') return arg;
  const fs::path host = MapPath(arg, maps);
  if (host.empty()) {
    Error(where, arg + " is neither in a bind mount nor in the image");
    return arg;
  }
  if (!fs::exists(host)) Error(where, arg + " -> " + host.string() + " does not exist");
  return host.string();
}

std::string MapProgram(const std::string& program, const std::vector<Mapping>& maps,
                       const std::vector<std::string>& path, const std::string& where) {
  if (program.find('/') != std::string::npos) return MapArg(program, maps, where);
  for (const auto& dir : path) {
    const fs::path host = MapPath(dir + "/" + program, maps);
    if (!host.empty() && fs::exists(host)) return host.string();
  }
  Error(where, "program " + program + " is not in the image's PATH");
  return program;
}

// What a service sees: its bind mounts, and the image's paths a mount does not cover.
std::vector<Mapping> MapsOf(const Service& svc, const std::vector<Mapping>& image) {
  std::vector<Mapping> maps = svc.mounts;
  for (const auto& m : image) {
    bool shadowed = false;
    for (const auto& mount : svc.mounts) {
      shadowed = shadowed || !MapPath(m.container, {mount}).empty();
    }
    if (!shadowed) maps.push_back(m);
  }
  return maps;
}

void PrintLine(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].find_first_of("\t\n") != std::string::npos) {
      Error("output", "a field holds a tab or a newline: " + fields[i]);
    }
    line += (i ? "\t" : "") + fields[i];
  }
  std::printf("%s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string compose;
  std::vector<Mapping> image;
  std::vector<std::string> path;
  std::string resolve;
  std::string exposure_only;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "compose_check: %s needs a value\n", k.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (k == "--compose") {
      compose = v;
    } else if (k == "--map") {
      const auto eq = v.find('=');
      if (eq == std::string::npos || v[0] != '/') {
        std::fprintf(stderr, "compose_check: --map %s: use /CONTAINER/PATH=HOST_PATH\n", v.c_str());
        return 2;
      }
      image.push_back({Trimmed(v.substr(0, eq)), fs::path(v.substr(eq + 1))});
    } else if (k == "--path") {
      path.push_back(Trimmed(v));
    } else if (k == "--resolve") {
      resolve = v;
    } else if (k == "--exposure-only") {
      exposure_only = v;
    } else {
      std::fprintf(stderr, "compose_check: unknown argument %s\n", k.c_str());
      return 2;
    }
  }
  if (!exposure_only.empty()) {
    // An overlay (compose.secure.yaml) is not a whole file: only what it would expose is checked.
    YAML::Node overlay;
    try {
      overlay = YAML::LoadFile(exposure_only);
    } catch (const YAML::Exception& e) {
      std::fprintf(stderr, "%s: not valid YAML: %s\n", exposure_only.c_str(), e.what());
      return 1;
    }
    if (overlay["services"] && overlay["services"].IsMap()) {
      for (const auto& kv : overlay["services"]) {
        if (kv.second.IsMap()) CheckExposure(kv.second, "services." + kv.first.as<std::string>());
      }
    }
    for (const auto& e : g_errors)
      std::fprintf(stderr, "%s: %s\n", exposure_only.c_str(), e.c_str());
    return g_errors.empty() ? 0 : 1;
  }
  if (compose.empty()) {
    std::fprintf(stderr, "compose_check: --compose FILE is required\n");
    return 2;
  }

  YAML::Node root;
  try {
    root = YAML::LoadFile(compose);
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "%s: not valid YAML: %s\n", compose.c_str(), e.what());
    return 1;
  }
  const fs::path dir = fs::absolute(compose).parent_path();
  std::vector<Service> services;
  if (!root.IsMap()) {
    Error(compose, "the top level must be a mapping");
  } else {
    // No top-level name: Compose v1 (Debian 12's docker-compose 1.29) refuses the whole file
    // with it ("'name' does not match any of the regexes: '^x-'"); -p names the project.
    if (root["name"]) Error(compose, "a top-level name: key: Compose v1 refuses the file (use -p)");
    CheckKeys(root, {"name", "services", "networks", "volumes"}, compose);
    const YAML::Node s = root["services"];
    if (!s || !s.IsMap() || s.size() == 0) {
      Error(compose, "needs a non-empty services mapping");
    } else {
      std::set<std::string> names;
      for (const auto& kv : s) names.insert(kv.first.as<std::string>());
      std::string first_image;
      for (const auto& kv : s) {
        services.push_back(ReadService(kv.first.as<std::string>(), kv.second, dir, names));
        const std::string img = kv.second["image"].as<std::string>("");
        if (first_image.empty()) first_image = img;
        if (img != first_image)
          Error("services." + services.back().name,
                "runs image " + img + ", not the one image " + first_image);
      }
      // A dependency that waits for health needs a health check.
      for (const auto& kv : s) {
        if (!kv.second["depends_on"] || !kv.second["depends_on"].IsMap()) continue;
        for (const auto& dep : kv.second["depends_on"]) {
          if (dep.second["condition"].as<std::string>("") != "service_healthy") continue;
          for (const auto& other : services) {
            if (other.name == dep.first.as<std::string>() && other.healthcheck.empty()) {
              Error("services." + kv.first.as<std::string>() + ".depends_on",
                    other.name + " is awaited healthy but has no health check");
            }
          }
        }
      }
    }
  }

  if (!resolve.empty()) {
    const auto colon = resolve.find(':');
    for (const auto& svc : services) {
      if (colon == std::string::npos || svc.name != resolve.substr(0, colon)) continue;
      std::printf("%s\n",
                  MapArg(resolve.substr(colon + 1), MapsOf(svc, image), "--resolve").c_str());
    }
  } else {
    for (const auto& svc : services) {
      const std::vector<Mapping> maps = MapsOf(svc, image);
      const std::string where = "services." + svc.name;
      if (!svc.command.empty()) {
        std::vector<std::string> f = {svc.name, "command", svc.profiles,
                                      MapProgram(svc.command[0], maps, path, where + ".command")};
        for (std::size_t i = 1; i < svc.command.size(); ++i) {
          f.push_back(MapArg(svc.command[i], maps, where + ".command"));
        }
        PrintLine(f);
      }
      if (!svc.healthcheck.empty()) {
        std::vector<std::string> f = {
            svc.name, "healthcheck", svc.profiles,
            MapProgram(svc.healthcheck[0], maps, path, where + ".healthcheck")};
        for (std::size_t i = 1; i < svc.healthcheck.size(); ++i) {
          f.push_back(MapArg(svc.healthcheck[i], maps, where + ".healthcheck"));
        }
        PrintLine(f);
      }
      for (const auto& [k, v] : svc.environment) PrintLine({svc.name, "env", "-", k + "=" + v});
    }
  }
  for (const auto& e : g_errors) std::fprintf(stderr, "%s: %s\n", compose.c_str(), e.c_str());
  return g_errors.empty() ? 0 : 1;
}
