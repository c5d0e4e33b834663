// SPDX-License-Identifier: Apache-2.0
// A claim to be this host's robstrided is checked against /proc: the pid must be running, be
// robstrided, and have started when the announcement says. Claims from elsewhere cannot be.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "robstride/dds/daemon_identity.hpp"
#include "robstride/dds/process_stamp.hpp"

namespace dds = robstride::dds;
namespace fs = std::filesystem;

namespace {

// A /proc of one process, PID, named `name`, started at `ticks`.
struct FakeProc {
  FakeProc(long pid, const std::string& name, std::uint64_t ticks)
      : root(fs::temp_directory_path() / ("robstride-proc-" + std::to_string(getpid()) + "-" + std::to_string(pid))) {
    fs::create_directories(root / std::to_string(pid));
    std::ofstream(root / std::to_string(pid) / "comm") << name << '\n';
    // Fields 3 to 21, then 22, the start time; a name with spaces and parentheses, as Linux allows.
    std::ofstream(root / std::to_string(pid) / "stat")
        << pid << " (" << name << " (x) y) S 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 " << ticks << " 99 100\n";
  }
  ~FakeProc() { fs::remove_all(root); }
  FakeProc(const FakeProc&) = delete;
  FakeProc& operator=(const FakeProc&) = delete;
  FakeProc(FakeProc&&) = delete;
  FakeProc& operator=(FakeProc&&) = delete;
  fs::path root;
};

// The client's own stamp: where claims are checked from.
dds::ProcessStamp here() { return {100, 1, "boot-a", "pid:[1]"}; }

dds::ProcessStamp claim(long pid, std::uint64_t ticks) { return {pid, ticks, here().boot_id, here().pid_namespace}; }

}  // namespace

TEST_CASE("a running robstrided that started when announced is this host's daemon") {
  const FakeProc proc(4242, "robstrided", 777);
  CHECK_FALSE(dds::claim_problem(claim(4242, 777), here(), proc.root));
}

TEST_CASE("a claim whose pid started at another time is an old or copied announcement") {
  const FakeProc proc(4242, "robstrided", 777);
  const auto problem = dds::claim_problem(claim(4242, 778), here(), proc.root);
  REQUIRE(problem);
  CHECK_THAT(*problem, Catch::Contains("started at tick 777, not at tick 778"));
}

TEST_CASE("a claim whose pid is another program, or no process, is not the daemon") {
  const FakeProc proc(4242, "bash", 777);
  const auto other = dds::claim_problem(claim(4242, 777), here(), proc.root);
  REQUIRE(other);
  CHECK_THAT(*other, Catch::Contains("is 'bash', not robstrided"));
  const auto gone = dds::claim_problem(claim(4243, 777), here(), proc.root);
  REQUIRE(gone);
  CHECK_THAT(*gone, Catch::Contains("pid 4243 is not running"));
}

TEST_CASE("a claim from another boot or pid namespace cannot be checked here, and is not refused for it") {
  const FakeProc proc(4242, "bash", 777);
  CHECK_FALSE(dds::claim_problem({4242, 777, "boot-b", here().pid_namespace}, here(), proc.root));
  CHECK_FALSE(dds::claim_problem({4242, 777, here().boot_id, "pid:[2]"}, here(), proc.root));
}

TEST_CASE("this process's stamp is what /proc says of its pid") {
  const auto self = dds::ProcessStamp::of_self();
  CHECK(self.pid == getpid());
  CHECK(dds::start_ticks_of(self.pid) == self.start_ticks);
  CHECK_FALSE(self.boot_id.empty());
  CHECK_THAT(self.pid_namespace, Catch::StartsWith("pid:["));
}

TEST_CASE("the daemon's announcement carries its stamp and prefix, and nothing else parses as one") {
  const dds::ProcessStamp stamp{4242, 777, "0f1e2d3c-aaaa-bbbb-cccc-0123456789ab", "pid:[4026531836]"};
  const auto parsed = dds::parse_announcement(dds::daemon_announcement("rt/robstride/", stamp));
  REQUIRE(parsed);
  CHECK(parsed->process.pid == 4242);
  CHECK(parsed->process.start_ticks == 777);
  CHECK(parsed->process.boot_id == stamp.boot_id);
  CHECK(parsed->process.pid_namespace == stamp.pid_namespace);
  CHECK(parsed->prefix == "rt/robstride/");
  CHECK_FALSE(dds::parse_announcement("robstrided pid=4242 prefix=rt/"));  // before start times: never trusted
  CHECK_FALSE(dds::parse_announcement("robstrided pid=x start=1 boot=b pidns=p prefix=rt/"));
  CHECK_FALSE(dds::parse_announcement("robstrided pid=0 start=1 boot=b pidns=p prefix=rt/"));
  CHECK_FALSE(dds::parse_announcement("robstrided pid=1 start=1 boot= pidns=p prefix=rt/"));
  CHECK_FALSE(dds::parse_announcement("someone else"));
}
