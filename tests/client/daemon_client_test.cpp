// SPDX-License-Identifier: Apache-2.0
// The client trusts replies only from the daemon's own writers: a process that
// answers requests without announcing itself as robstrided is named (in the
// client's warnings, never on stderr) and ignored, and two processes claiming to
// be robstrided are never believed.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include "robstride/client/daemon_client.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/wire.hpp"

namespace dds = robstride::dds;

namespace {

std::string unique_prefix(const char* what) { return fmt::format("rt/ctltest{}_{}/", getpid(), what); }

// A daemon on another host: its pid cannot be checked from here, so only the contest rule applies.
dds::ProcessStamp elsewhere(long pid) { return {pid, 1, "another-host-boot-id", "pid:[1]"}; }

// Answers every request at once with "ok", as robstrided would, from a writer with `user_data`.
class Impostor {
 public:
  Impostor(const std::string& prefix, const std::string& user_data, std::uint8_t status = 0)
      : status_(status),
        names_(prefix),
        participant_(0),
        request_topic_(participant_, robstride_msgs_msg_dds__Request__desc, names_.request, dds::Qos()),
        reply_topic_(participant_, robstride_msgs_msg_dds__Reply__desc, names_.reply, dds::Qos()),
        requests_(participant_, request_topic_, dds::Qos::with(dds::qos::request)),
        replies_(participant_, reply_topic_, qos(user_data)),
        thread_([this] { run(); }) {}
  ~Impostor() {
    stop_ = true;
    thread_.join();
  }
  Impostor(const Impostor&) = delete;
  Impostor& operator=(const Impostor&) = delete;
  Impostor(Impostor&&) = delete;
  Impostor& operator=(Impostor&&) = delete;

  std::atomic<int> answered{0};

 private:
  static dds::Qos qos(const std::string& user_data) {
    dds::Qos q = dds::Qos::with(dds::qos::reply);
    if (!user_data.empty()) {
      q.user_data(user_data);
    }
    return q;
  }
  void run() {
    const std::string ok = "estop: ok";
    while (!stop_) {
      requests_.take([&](const dds::msg::Request& r) {
        dds::msg::Reply reply{};
        dds::set_text(reply.client_id, dds::text_of(r.client_id));
        reply.request_id = r.request_id;
        reply.status = status_;
        dds::set_text(reply.message, ok);
        replies_.write(reply);
        ++answered;
      });
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  std::uint8_t status_;
  dds::TopicNames names_;
  dds::Participant participant_;
  dds::Topic request_topic_, reply_topic_;
  dds::Reader<dds::msg::Request> requests_;
  dds::Writer<dds::msg::Reply> replies_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

dds::msg::Request estop() {
  dds::msg::Request r{};
  r.op = dds::wire::kOpEstop;
  return r;
}

}  // namespace

TEST_CASE("with no daemon, a process answering requests is named and never reported as success") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("stranger");
  Impostor impostor(prefix, "");
  robstride::client::DaemonClient client(0, prefix, 1.0);
  const auto reply = client.ask(estop());
  CHECK(impostor.answered > 0);
  CHECK_FALSE(reply);
  const auto warnings = client.take_warnings();
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains("another process answers on " + prefix + "reply") &&
                              Catch::Contains("its samples are ignored"));
  CHECK(client.take_warnings().empty());  // named once
}

TEST_CASE("two processes claiming to be robstrided for one prefix are both distrusted") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("contest");
  Impostor first(prefix, dds::daemon_announcement(prefix, elsewhere(1111)));
  Impostor second(prefix, dds::daemon_announcement(prefix, elsewhere(2222)));
  robstride::client::DaemonClient client(0, prefix, 2.0);
  std::optional<robstride::client::ReplyView> reply;
  // Discovery may show one claimant before the other: ask until both answered.
  for (int attempt = 0; attempt < 20 && (first.answered == 0 || second.answered == 0 || !reply || reply->ok());
       ++attempt) {
    reply = client.ask(estop());
  }
  REQUIRE(reply);
  CHECK(reply->status == robstride::core::AdminStatus::rejected);
  CHECK_THAT(reply->message, Catch::Contains("more than one process claims to be robstrided") &&
                                 Catch::Contains("1111") && Catch::Contains("2222"));
}

TEST_CASE("a reply status this client does not know is a refusal that says so, never success") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("newer");
  Impostor newer_daemon(prefix, dds::daemon_announcement(prefix, elsewhere(3333)), 77);
  robstride::client::DaemonClient client(0, prefix, 2.0);
  const auto reply = client.ask(estop());
  REQUIRE(reply);
  CHECK_FALSE(reply->ok());
  CHECK(reply->status == robstride::core::AdminStatus::rejected);
  CHECK_THAT(reply->message, Catch::Contains("status 77") && Catch::Contains("estop: ok"));
}

TEST_CASE("a copy of a daemon's announcement on this host is refused when its pid is not a robstrided") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("copied");
  // This test's own pid, start time and host: a live process, but not robstrided.
  Impostor copy(prefix, dds::daemon_announcement(prefix, dds::ProcessStamp::of_self()));
  robstride::client::DaemonClient client(0, prefix, 1.0);
  CHECK_FALSE(client.ask(estop()));
  CHECK(copy.answered > 0);
  const auto warnings = client.take_warnings();
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains("claims to be robstrided") && Catch::Contains(", not robstrided") &&
                              Catch::Contains("its samples are ignored"));
}

TEST_CASE("an announcement of a daemon that has exited on this host is refused") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("exited");
  dds::ProcessStamp gone = dds::ProcessStamp::of_self();
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    _exit(0);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  gone.pid = child;
  Impostor stale(prefix, dds::daemon_announcement(prefix, gone));
  robstride::client::DaemonClient client(0, prefix, 1.0);
  CHECK_FALSE(client.ask(estop()));
  const auto warnings = client.take_warnings();
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains(fmt::format("pid {} is not running on this host", child)));
}

TEST_CASE("when one of two claimants leaves, the one left is trusted again") {
  setenv("CYCLONEDDS_URI", ROBSTRIDE_CYCLONEDDS_XML, 0);  // NOLINT(concurrency-mt-unsafe)
  const std::string prefix = unique_prefix("restart");
  auto old_daemon = std::make_unique<Impostor>(prefix, dds::daemon_announcement(prefix, elsewhere(1111)));
  Impostor new_daemon(prefix, dds::daemon_announcement(prefix, elsewhere(2222)));
  robstride::client::DaemonClient client(0, prefix, 2.0);
  std::optional<robstride::client::ReplyView> reply;
  for (int attempt = 0; attempt < 20 && (!reply || reply->ok()); ++attempt) {
    reply = client.ask(estop());
  }
  REQUIRE(reply);
  REQUIRE_FALSE(reply->ok());  // contested
  old_daemon.reset();          // as a daemon stopped by systemd: its participant is deleted
  // A contested answer comes at once: ask again until the client has looked again (it refreshes
  // every DaemonWriters::kRefreshNs), within a bound that only ends a failing run.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!reply->ok() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    reply = client.ask(estop());
    REQUIRE(reply);
  }
  CHECK(reply->ok());
  CHECK(new_daemon.answered > 0);
  bool said = false;
  for (const auto& warning : client.take_warnings()) {
    said = said || warning.find("only one process claims to be robstrided") != std::string::npos;
  }
  CHECK(said);
}
