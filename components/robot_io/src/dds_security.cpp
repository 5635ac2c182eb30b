#include "vantage/robot_io/dds_security.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "vantage/common/file_io.hpp"

extern "C" char** environ;

namespace vantage::robot_io {
namespace {

// Runs `openssl args...` (paths in args are absolute or relative to the working directory), its
// output into dir/.openssl.log; throws naming `step` with openssl's first output line.
void openssl(const std::filesystem::path& dir, const std::string& step,
             std::vector<std::string> args) {
  args.insert(args.begin(), "openssl");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::filesystem::path log = dir / ".openssl.log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "openssl", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    throw std::runtime_error("security init: " + step + ": cannot run openssl (" +
                             std::strerror(rc) + "; install Debian's openssl package)");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string output;
  try {
    output = read_file(log);
  } catch (const std::exception&) {
  }
  std::filesystem::remove(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string first = output.substr(0, output.find('\n'));
    throw std::runtime_error("security init: " + step + ": openssl failed" +
                             (first.empty() ? std::string() : ": " + first));
  }
}

std::string utc_time(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

std::string xml_text(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '&') {
      out += "&amp;";
    } else if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else {
      out += c;
    }
  }
  return out;
}

std::string domains_xml(const SecurityProfileOptions& o, const char* indent) {
  std::ostringstream os;
  os << indent << "<domains><id_range><min>" << o.domain_min << "</min><max>" << o.domain_max
     << "</max></id_range></domains>\n";
  return os.str();
}

// Governance: authenticated, access-controlled and encrypted everything (DDS Security 1.1).
std::string governance_xml(const SecurityProfileOptions& o) {
  std::ostringstream os;
  os << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
)" << domains_xml(o, "      ")
     << R"(      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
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
  return os.str();
}

std::string topics_xml(const char* kind, const std::vector<std::string>& topics) {
  if (topics.empty()) return {};
  std::ostringstream os;
  os << "        <" << kind << ">\n          <topics>\n";
  for (const std::string& t : topics) os << "            <topic>" << xml_text(t) << "</topic>\n";
  os << "          </topics>\n        </" << kind << ">\n";
  return os.str();
}

// The certificate's subject as the permissions document names it (RFC 4514, no spaces: Cyclone
// compares it field by field and a space breaks the match).
std::string subject_name(const std::string& role) {
  return "CN=" + role + ",O=Vantage,C=US";
}

std::string permissions_xml(const SecurityProfileOptions& o, const SecurityRole& role) {
  const std::time_t now = std::time(nullptr);
  std::ostringstream os;
  os << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")"
     << role.name << R"(_grant">
      <subject_name>)"
     << subject_name(role.name) << R"(</subject_name>
      <validity>
        <not_before>)"
     << utc_time(now - 86400) << "</not_before>\n        <not_after>"
     << utc_time(now + static_cast<std::time_t>(o.valid_days) * 86400) << R"(</not_after>
      </validity>
      <allow_rule>
)" << domains_xml(o, "        ")
     << topics_xml("publish", role.publish) << topics_xml("subscribe", role.subscribe)
     << R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return os.str();
}

}  // namespace

std::vector<SecurityRole> security_roles(const RobotIoConfig& io) {
  const std::vector<std::string> robot_topics = {
      dds_topic_name(io.depth_topic), dds_topic_name(io.camera_info_topic),
      dds_topic_name(io.pose_topic), dds_topic_name(io.joint_state_topic),
      dds_topic_name(io.clock_topic)};
  const std::string trajectory = dds_topic_name(io.trajectory_topic);
  const std::vector<std::string> viewer_topics = {dds_topic_name(io.marker_topic),
                                                  dds_topic_name(io.path_topic)};
  SecurityRole controller{"controller", {trajectory}, robot_topics};
  controller.publish.insert(controller.publish.end(), viewer_topics.begin(), viewer_topics.end());
  controller.publish.push_back("vantage/*");  // telemetry (docs/telemetry.md)
  SecurityRole sim_robot{"sim_robot", robot_topics, {trajectory}};
  SecurityRole viewer{"viewer", {}, viewer_topics};
  viewer.subscribe.push_back("vantage/*");
  return {controller, sim_robot, viewer};
}

void write_security_profile(const SecurityProfileOptions& o) {
  if (o.domain_min < 0 || o.domain_max < o.domain_min || o.domain_max > 230)
    throw std::runtime_error("security init: domains: expected 0 <= min <= max <= 230");
  if (o.valid_days < 1) throw std::runtime_error("security init: valid days: expected >= 1");
  if (o.roles.empty()) throw std::runtime_error("security init: no roles");
  std::error_code ec;
  std::filesystem::create_directories(o.dir, ec);
  if (ec) throw std::runtime_error("security init: " + o.dir.string() + ": " + ec.message());
  const std::string days = std::to_string(o.valid_days);
  const std::filesystem::path& d = o.dir;
  const auto at = [&d](const std::string& file) { return (d / file).string(); };

  openssl(d, "the CA key",
          {"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", at("ca.key")});
  openssl(
      d, "the CA certificate",
      {"req", "-x509", "-new", "-key", at("ca.key"), "-sha256", "-days", days, "-subj",
       "/C=US/O=Vantage/CN=Vantage DDS CA", "-addext", "basicConstraints=critical,CA:TRUE",
       "-addext", "keyUsage=critical,keyCertSign,cRLSign,digitalSignature", "-out", at("ca.pem")});
  write_file_atomically(d / "leaf.ext",
                        "basicConstraints=critical,CA:FALSE\n"
                        "keyUsage=critical,digitalSignature,keyAgreement\n");
  long serial = static_cast<long>(std::time(nullptr));
  for (const SecurityRole& role : o.roles) {
    const std::string key = at(role.name + ".key"), csr = at(role.name + ".csr");
    openssl(d, role.name + "'s key",
            {"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key});
    openssl(d, role.name + "'s request",
            {"req", "-new", "-key", key, "-subj", "/C=US/O=Vantage/CN=" + role.name, "-out", csr});
    openssl(d, role.name + "'s certificate",
            {"x509", "-req", "-in", csr, "-CA", at("ca.pem"), "-CAkey", at("ca.key"), "-set_serial",
             std::to_string(++serial), "-sha256", "-days", days, "-extfile", at("leaf.ext"), "-out",
             at(role.name + ".pem")});
    std::filesystem::remove(csr, ec);
  }
  std::filesystem::remove(d / "leaf.ext", ec);

  // Signed as Cyclone reads them: S/MIME with the document as text/plain (-text).
  const auto sign = [&](const std::string& xml, const std::string& document,
                        const std::string& step) {
    write_file_atomically(d / (document + ".xml"), xml);
    openssl(d, step,
            {"smime", "-sign", "-text", "-in", at(document + ".xml"), "-out", at(document + ".p7s"),
             "-signer", at("ca.pem"), "-inkey", at("ca.key")});
  };
  sign(governance_xml(o), "governance", "signing the governance");
  for (const SecurityRole& role : o.roles)
    sign(permissions_xml(o, role), "permissions_" + role.name,
         "signing " + role.name + "'s permissions");
  // The private keys: the owner's only.
  const auto owner_only = std::filesystem::perms::owner_read | std::filesystem::perms::owner_write;
  std::filesystem::permissions(d / "ca.key", owner_only, ec);
  for (const SecurityRole& role : o.roles)
    std::filesystem::permissions(d / (role.name + ".key"), owner_only, ec);
}

int security_init_command(const std::filesystem::path& dir, const RobotIoConfig& io,
                          std::ostream& out, std::ostream& err) {
  SecurityProfileOptions options;
  options.dir = dir;
  options.roles = security_roles(io);
  try {
    write_security_profile(options);
  } catch (const std::exception& e) {
    err << "vantage " << e.what() << "\n";
    return 2;
  }
  const std::string abs = std::filesystem::absolute(dir).lexically_normal().string();
  out << "DDS security profile written to " << abs << " (CA, identities controller, sim_robot, "
      << "viewer; governance and permissions signed).\nUse it with config/dds/secure.xml, one "
      << "identity per process:\n  export CYCLONEDDS_URI=file://$PWD/config/dds/secure.xml "
      << "VANTAGE_DDS_SECURITY_DIR=" << abs << "\n  VANTAGE_DDS_IDENTITY=sim_robot vantage "
      << "sim_robot CONFIG &\n  VANTAGE_DDS_IDENTITY=controller vantage_controller CONFIG\n"
      << "  VANTAGE_DDS_IDENTITY=viewer vantage telemetry\n";
  return 0;
}

}  // namespace vantage::robot_io
