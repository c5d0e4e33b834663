// SPDX-License-Identifier: Apache-2.0
// The client trusts replies only from the daemon's own writers: a process that
// answers requests without announcing itself as robstrided is named (in the
// client's warnings, never on stderr) and ignored, and two processes claiming to
// be robstrided are never believed.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>
#include <unistd.h>

#include "robstride/client/daemon_client.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/wire.hpp"

namespace dds = robstride::dds;

namespace {

std::string unique_prefix(const char* what) { return fmt::format("rt/ctltest{}_{}/", getpid(), what); }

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
  Impostor first(prefix, dds::daemon_announcement(prefix, 1111));
  Impostor second(prefix, dds::daemon_announcement(prefix, 2222));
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
  Impostor newer_daemon(prefix, dds::daemon_announcement(prefix, 3333), 77);
  robstride::client::DaemonClient client(0, prefix, 2.0);
  const auto reply = client.ask(estop());
  REQUIRE(reply);
  CHECK_FALSE(reply->ok());
  CHECK(reply->status == robstride::core::AdminStatus::rejected);
  CHECK_THAT(reply->message, Catch::Contains("status 77") && Catch::Contains("estop: ok"));
}

TEST_CASE("the daemon's announcement names its pid and prefix, and nothing else parses as one") {
  const auto parsed = dds::parse_announcement(dds::daemon_announcement("rt/robstride/", 4242));
  REQUIRE(parsed);
  CHECK(parsed->pid == 4242);
  CHECK(parsed->prefix == "rt/robstride/");
  CHECK_FALSE(dds::parse_announcement("robstrided pid=x prefix=rt/"));
  CHECK_FALSE(dds::parse_announcement("robstrided pid=0 prefix=rt/"));
  CHECK_FALSE(dds::parse_announcement("someone else"));
}
