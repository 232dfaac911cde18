// wadc security init SCENARIO --out DIR [--workers N]: the DDS Security folder of a scenario
// (docs/security.md): a project CA, an identity per process of its roles and the signed
// governance and permissions documents, made with the openssl command-line tool.
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cli/commands.hpp"
#include "comm/security.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "process/permissions.hpp"
#include "process/run_app.hpp"

extern char** environ;

namespace wadc::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOpenssl = "/usr/bin/openssl";
constexpr int kValidDays = 3650;
constexpr const char* kOrganization = "wadc-dds";

// One openssl command, its output appended to `log`; throws naming the command and the log.
void Openssl(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {kOpenssl};
  argv.insert(argv.end(), args.begin(), args.end());
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, kOpenssl, &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    throw std::runtime_error(std::string("could not start ") + kOpenssl + ": " +
                             std::strerror(error));
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(fmt::format("security init: `openssl {}` failed (its output: {})",
                                         args.front(), log.string()));
  }
}

void NewKey(const fs::path& key, const fs::path& log) {
  // ECDSA P-256: a signature algorithm PKI-DH accepts, and quick to make and to use.
  Openssl(
      {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key.string()},
      log);
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
}

void MakeCa(const comm::SecurityFiles& f, const fs::path& ca_key, const fs::path& log) {
  NewKey(ca_key, log);
  Openssl({"req", "-x509", "-new", "-key", ca_key.string(), "-subj",
           fmt::format("/O={}/CN={} CA", kOrganization, kOrganization), "-days",
           std::to_string(kValidDays), "-sha256", "-addext", "basicConstraints=critical,CA:TRUE",
           "-out", f.ca_certificate},
          log);
}

void MakeIdentity(const comm::SecurityFiles& f, const std::string& identity, int serial,
                  const fs::path& ca_key, const fs::path& log) {
  fs::create_directories(fs::path(f.certificate).parent_path());
  NewKey(f.private_key, log);
  Openssl({"req",
           "-new",
           "-x509",
           "-key",
           f.private_key,
           "-subj",
           fmt::format("/O={}/CN={}", kOrganization, identity),
           "-CA",
           f.ca_certificate,
           "-CAkey",
           ca_key.string(),
           "-set_serial",
           std::to_string(serial),
           "-days",
           std::to_string(kValidDays),
           "-sha256",
           "-addext",
           "basicConstraints=critical,CA:FALSE",
           "-out",
           f.certificate},
          log);
}

// S/MIME as Fast DDS reads it: the document as signed text, the CA's certificate enclosed.
void Sign(const fs::path& xml, const std::string& signed_file, const comm::SecurityFiles& f,
          const fs::path& ca_key, const fs::path& log) {
  Openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", signed_file, "-signer",
           f.ca_certificate, "-inkey", ca_key.string()},
          log);
}

constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

// Every topic's samples encrypted: PMU states and commands tell an eavesdropper the grid's
// operating point and its controller, and AES-GCM authenticates what it encrypts. Every
// submessage signed: nobody forges the heartbeats, acknowledgements and gaps that pace a
// lockstep run, and the samples are not encrypted twice. Discovery and liveliness encrypted:
// who runs, and on which topics, stays among the authenticated.
std::string GovernanceXml() {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by wadc security init (docs/security.md). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      {}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     kDomains);
}

std::string TopicList(const std::vector<std::string>& topics) {
  std::string out;
  for (const std::string& t : topics) out += fmt::format("\n            <topic>{}</topic>", t);
  return out;
}

std::string UtcTime(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

// One grant, this identity's: what its role may publish and subscribe, nothing else.
std::string PermissionsXml(const process::IdentityGrant& g, const std::string& subject) {
  const std::time_t now = std::time(nullptr);
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by wadc security init (docs/security.md): the role table of process/permissions.cpp. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{}">
      <subject_name>{}</subject_name>
      <validity>
        <not_before>{}</not_before>
        <not_after>{}</not_after>
      </validity>
      <allow_rule>
        {}
        <publish>
          <topics>{}
          </topics>
        </publish>
        <subscribe>
          <topics>{}
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                     g.identity, subject, UtcTime(now - 86400), UtcTime(now + 86400L * kValidDays),
                     kDomains, TopicList(g.topics.publish), TopicList(g.topics.subscribe));
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": could not write");
}

void RunSecurityInit(const std::string& scenario, const fs::path& dir, int workers) {
  const Scenario s = comm::LoadRunScenario(scenario);
  const int count = std::max(workers, s.has_train ? s.train.workers : 0);
  const std::vector<process::IdentityGrant> grants = process::SecureIdentities(s, count);
  const comm::SecurityFiles folder = comm::SecurityFilesOf(dir.string(), "");
  if (fs::exists(folder.ca_certificate)) {
    throw InputError(dir.string() +
                     ": already holds a CA (ca.cert.pem): a new one would void "
                     "its identities; remove the folder or choose another");
  }
  fs::create_directories(dir / "identities");
  const fs::path ca_key = dir / "ca.key.pem", log = dir / "openssl.log";
  MakeCa(folder, ca_key, log);
  WriteText(dir / "governance.xml", GovernanceXml());
  Sign(dir / "governance.xml", folder.governance, folder, ca_key, log);
  int serial = 1;
  for (const process::IdentityGrant& g : grants) {
    const comm::SecurityFiles f = comm::SecurityFilesOf(dir.string(), g.identity);
    MakeIdentity(f, g.identity, ++serial, ca_key, log);
    const fs::path xml = fs::path(f.permissions).replace_extension(".xml");
    WriteText(xml, PermissionsXml(g, comm::SubjectName(f.certificate)));
    Sign(xml, f.permissions, f, ca_key, log);
    comm::CheckSecurityFiles(f);
  }
  fmt::print(
      "security init: a CA, {} identities (grid_sim, {} agents, the trainer, the sweep, {} "
      "workers of each) with their permissions, and the governance in {}\n"
      "        the CA's key {} signs nothing at run time: keep it off the hosts\n",
      grants.size(), grants.size() - 3 - 2 * count, count, dir.string(), ca_key.string());
}

}  // namespace

void AddSecurityCommand(CLI::App& app) {
  auto* security = app.add_subcommand("security", "DDS Security for the processes of a run");
  security->require_subcommand(1);
  auto* init = security->add_subcommand("init",
                                        "a CA, an identity per process of the scenario's roles, "
                                        "the signed governance and permissions");
  static std::string scenario, out;
  static int workers = 4;
  init->add_option("scenario", scenario, "scenario file (YAML): its case decides the agents")
      ->required()
      ->check(CLI::ExistingFile);
  init->add_option("--out", out, "the security folder to make")->required();
  init->add_option("--workers", workers,
                   "identities for trainer workers and scenario workers, of each (worker-1 ... "
                   "worker-N; at least the scenario's train.workers)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  init->callback([] { RunSecurityInit(scenario, out, workers); });
}

}  // namespace wadc::cli
