// SPDX-License-Identifier: Apache-2.0
// robstride-web: the dashboard and a WebSocket/JSON gateway to a running robstrided. A DDS
// client of the daemon like robstridectl, in its own process: whatever happens here, the
// daemon's bus threads, limits and watchdogs are not touched.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <boost/asio/signal_set.hpp>
#include <cctype>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "gateway.hpp"
#include "robstride/cli_docs/cli_docs.hpp"
#include "robstride/dds/default_config.hpp"
#include "robstride/dds/domain.hpp"
#include "robstride/security/identity.hpp"
#include "robstride/version.hpp"
#include "server.hpp"

namespace {

namespace asio = boost::asio;
using asio::ip::tcp;

constexpr int kExitUsage = 2;

tcp::endpoint parse_listen(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw CLI::ValidationError("--listen", fmt::format("'{}' is not ADDR:PORT (127.0.0.1:8080)", text));
  }
  std::string address = text.substr(0, colon);
  if (address.size() > 2 && address.front() == '[' && address.back() == ']') {
    address = address.substr(1, address.size() - 2);
  }
  boost::system::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  const std::string port_text = text.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (ec || *end != '\0' || port < 0 || port > 65535) {
    throw CLI::ValidationError("--listen", fmt::format("'{}' is not ADDR:PORT with a numeric address (127.0.0.1:8080, "
                                                       "[::1]:8080, 0.0.0.0:8080) and a port 0..65535",
                                                       text));
  }
  return {ip, static_cast<unsigned short>(port)};
}

std::filesystem::path installed_web_root() {
  std::array<char, 4096> exe{};
  const ssize_t n = ::readlink("/proc/self/exe", exe.data(), exe.size() - 1);
  const std::filesystem::path bin = n > 0 ? std::filesystem::path(std::string(exe.data(), static_cast<std::size_t>(n)))
                                          : std::filesystem::path("/usr/bin/robstride-web");
  return bin.parent_path().parent_path() / "share" / "robstrided" / "web";
}

constexpr std::array<robstride::cli_docs::ManPageEntry, 3> kManPageFiles{
    {{"/usr/share/robstrided/web/", "The dashboard's files (--web-root)."},
     {"/etc/robstrided/web-token",
      "The token that unlocks writes, made at install, readable by root and the robstrided group."},
     {"/usr/share/doc/robstrided/examples/web_client.py",
      "A Python client of the JSON API (needs python3-websockets)."}}};
constexpr std::array<robstride::cli_docs::ManPageEntry, 3> kManPageExamples{
    {{"systemctl enable --now robstride-web",
      "Serve the dashboard on http://127.0.0.1:8080/, writes unlocked by the token."},
     {"robstride-web --listen 127.0.0.1:8081", "A read-only gateway beside it: state, events, parameters; no writes."},
     {"ssh -L 8080:127.0.0.1:8080 robot",
      "Reach the robot's dashboard from a laptop without serving beyond loopback."}}};
const robstride::cli_docs::ManPageText kManPage{
    "live dashboard and WebSocket/JSON gateway for robstrided",
    "robstride-web serves a live dashboard of a running robstrided and a WebSocket/JSON API to it "
    "(/usr/share/doc/robstrided/web.md). It "
    "is a DDS client of the daemon, like robstridectl: state, events, diagnostics and parameters, and the same "
    "operations (param get/set, enable, disable, clear-fault, zero, save, e-stop and release), answered with the "
    "daemon's own replies. It listens on loopback unless told otherwise. Writes need the token in --token-file, a "
    "file only its owner and group may read; without one the gateway is read-only.",
    kManPageFiles, kManPageExamples, "robstridectl(1), robstrided(8)"};

int run(int argc, char** argv) {
  robstride::dds::default_to_installed_config();
  CLI::App app{"robstride-web: live dashboard and WebSocket/JSON gateway for robstrided"};
  app.set_version_flag("--version", std::string(robstride::kVersion));
  app.footer(
      "Exit codes: 0 stopped by SIGINT or SIGTERM; 1 it could not start (the message says why); 2 the command line is "
      "wrong.");
  std::string listen = "127.0.0.1:8080";
  std::string token_file;
  std::string web_root = installed_web_root().string();
  std::string keystore;
  std::string identity;
  robstride_web::GatewayOptions gateway_options;
  std::size_t max_clients = 16;
  app.add_option("--listen", listen, "ADDR:PORT to serve on; beyond loopback only when you say so (port 0: any free)")
      ->capture_default_str();
  bool estop_needs_token = false;
  app.add_flag("--estop-needs-token", estop_needs_token,
               "The e-stop needs the token too (by default any page may send it, as any DDS client may at the "
               "daemon)");
  std::vector<std::string> allowed_origins;
  app.add_option("--allow-origin", allowed_origins,
                 "Listening beyond loopback: a name (NAME[:PORT], http://NAME[:PORT], [IPv6]) a browser may reach the "
                 "gateway by, beside this host's name, NAME.local and its addresses; anything else gets 403 (DNS "
                 "rebinding)")
      ->delimiter(',');
  std::vector<std::string> foxglove_origins;
  app.add_option("--foxglove-origin", foxglove_origins,
                 "A web page (https://HOST[:PORT]) beside the gateway's own that may open the Foxglove protocol, "
                 "which only reads: https://app.foxglove.dev for Foxglove in a browser (the desktop app needs none)")
      ->delimiter(',')
      ->transform(CLI::Validator(
          [](std::string& origin) {
            while (origin.ends_with('/')) {
              origin.pop_back();
            }
            std::transform(origin.begin(), origin.end(), origin.begin(),
                           [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            const auto rest = origin.find("://");
            const bool web = origin.starts_with("http://") || origin.starts_with("https://");
            return web && origin.find('/', rest + 3) == std::string::npos && origin.size() > rest + 3
                       ? std::string()
                       : "'" + origin + "' is not an origin: scheme and host, as https://app.foxglove.dev";
          },
          "ORIGIN"));
  std::string make_token;
  app.add_option("--make-token", make_token,
                 "Write a new token (32 random bytes, mode 640) to this file and exit; then chgrp it to the "
                 "operators' group and give it to --token-file");
  app.add_option("--token-file", token_file,
                 "File with the token that unlocks writes (mode 640 or stricter); without it the gateway is read-only")
      ->check(CLI::ExistingFile);
  // The default depends on where the program runs from: said, not printed, so the man page the
  // build generates names the installed path.
  app.add_option("--web-root", web_root,
                 "Directory of the dashboard's files (default: share/robstrided/web beside the program's bin/, "
                 "/usr/share/robstrided/web when installed)");
  app.add_option("--domain", gateway_options.domain, robstride::dds::kDomainHelp)
      ->envname(robstride::dds::kDomainVariable)
      ->check(CLI::Range(0, robstride::dds::kMaxDomain));
  app.add_option("--prefix", gateway_options.prefix, "The daemon's topic prefix")->capture_default_str();
  double recordings_max_mib = 1024;
  app.add_option("--recordings", gateway_options.recordings.directory,
                 "Directory the dashboard's Record button writes MCAP recordings into (default: no recorder)");
  app.add_option("--recordings-max-mib", recordings_max_mib,
                 "The recordings directory's limit: a recording ends before the files together pass it")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1.0e7));
  app.add_option("--recording-max-seconds", gateway_options.recordings.max_seconds, "The longest one recording may run")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  app.add_option("--timeout", gateway_options.request_timeout_s, "Seconds to wait for the daemon's reply")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--max-clients", max_clients,
                 "WebSocket clients served at once; a quarter of them only to clients that send the token when they "
                 "connect")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  std::size_t max_clients_per_address = 0;
  app.add_option("--max-clients-per-address", max_clients_per_address,
                 "WebSocket clients without the token from one address (default: a quarter of --max-clients, at "
                 "least 2); behind a reverse proxy every client has the proxy's address")
      ->check(CLI::Range(1, 256));
  app.add_option("--keystore", keystore,
                 "DDS Security keystore (default: $ROS_SECURITY_KEYSTORE, else /etc/robstrided/keystore)");
  app.add_option("--identity", identity,
                 "Join a secured domain as this identity of the keystore: the gateway writes with its role");
  robstride::cli_docs::add_man_page_flag(app, "robstride-web", 1, robstride::kVersion, kManPage);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }

  if (!make_token.empty()) {
    try {
      robstride_web::WriteToken::make_file(make_token);
    } catch (const std::exception& e) {
      std::cerr << "robstride-web: " << e.what() << '\n';
      return 1;
    }
    std::cout << fmt::format(
        "robstride-web: wrote a new token to {} (mode 640); chgrp it to the operators' group "
        "and start robstride-web --token-file {}\n",
        make_token, make_token);
    return 0;
  }

  robstride_web::ServerOptions server_options;
  try {
    server_options.listen = parse_listen(listen);
  } catch (const CLI::ValidationError& e) {
    std::cerr << "robstride-web: " << e.what() << '\n';
    return kExitUsage;
  }
  server_options.web_root = web_root;
  server_options.max_sessions = max_clients;
  server_options.max_sessions_per_address = max_clients_per_address;
  server_options.estop_needs_token = estop_needs_token;
  server_options.foxglove_origins = foxglove_origins;
  for (std::string name : allowed_origins) {
    if (name.starts_with("http://")) {
      name.erase(0, 7);
    }
    while (name.ends_with('/')) {
      name.pop_back();
    }
    server_options.allowed_hosts.push_back(name);
  }
  if (!std::filesystem::is_regular_file(server_options.web_root / "index.html")) {
    std::cerr << fmt::format(
        "robstride-web: no dashboard in {} (index.html is missing): build it (cmake --build build) or pass "
        "--web-root\n",
        web_root);
    return 1;
  }
  if (!token_file.empty()) {
    server_options.token = robstride_web::WriteToken::from_file(token_file);
  }
  gateway_options.recordings.max_directory_bytes = static_cast<std::uint64_t>(recordings_max_mib * 1024.0 * 1024.0);
  if (const auto& dir = gateway_options.recordings.directory; !dir.empty() && !std::filesystem::is_directory(dir)) {
    std::cerr << fmt::format(
        "robstride-web: --recordings {}: not a directory; create it, writable by robstride-web's user\n", dir.string());
    return kExitUsage;
  }
  if (!identity.empty()) {
    gateway_options.identity = robstride::security::load_identity(
        keystore.empty() ? robstride::security::default_keystore() : std::filesystem::path(keystore), identity);
  }

  asio::io_context io;
  robstride_web::Server server(io, server_options);
  robstride_web::Gateway gateway(gateway_options, server);
  server.start(gateway);
  asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&io](const boost::system::error_code&, int) { io.stop(); });

  const auto where = server.local_endpoint();
  const std::string host =
      where.address().is_v6() ? "[" + where.address().to_string() + "]" : where.address().to_string();
  std::cout << fmt::format(
                   "robstride-web: serving http://{}:{}/ ({}); writes {}; daemon topics {} on DDS domain {}{}\n", host,
                   where.port(), server.loopback_only() ? "loopback only" : "reachable from the network",
                   server_options.token ? fmt::format("need the token in {}", token_file)
                                        : std::string("off (read-only: no --token-file)"),
                   gateway_options.prefix, gateway_options.domain,
                   gateway_options.identity ? fmt::format(", as identity {}", identity) : std::string())
            << std::flush;
  if (!server.loopback_only() && !server_options.token) {
    std::cerr << "robstride-web: listening beyond loopback: anyone who reaches this port sees the motors' state\n";
  }
  io.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstride-web: " << e.what() << '\n';
    return 1;
  }
}
