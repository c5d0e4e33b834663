// SPDX-License-Identifier: Apache-2.0
// The gateway's places, by address: idle connections and token-less sessions from one address
// cannot take every place, and the share kept for clients with the token stays theirs.
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "admission.hpp"

using robstride_web::Admission;
using Refusal = Admission::Refusal;

TEST_CASE("the session count splits into a share kept for the token and a per-address cap") {
  const auto with_token = Admission::for_sessions(16, true);
  CHECK(with_token.reserved_for_authenticated == 4);
  CHECK(with_token.unauthenticated_per_address == 4);
  CHECK(Admission::for_sessions(16, false).reserved_for_authenticated == 0);  // read-only: nobody has a token
  CHECK(Admission::for_sessions(3, true).unauthenticated_per_address == 2);
  CHECK(Admission::for_sessions(16, true, 10).unauthenticated_per_address == 10);
}

TEST_CASE("one address's idle connections take at most its share, other addresses still connect") {
  Admission a(Admission::Limits{});
  for (int i = 0; i < 8; ++i) {
    REQUIRE(a.open_connection("10.0.0.66") == Refusal::none);
  }
  CHECK(a.open_connection("10.0.0.66") == Refusal::pending_address_full);
  CHECK(a.open_connection("10.0.0.7") == Refusal::none);
  CHECK(a.pending() == 9);
  a.end_connection("10.0.0.66");
  CHECK(a.open_connection("10.0.0.66") == Refusal::none);
}

TEST_CASE("connections from many addresses stop at the total") {
  Admission a(Admission::Limits{});
  int admitted = 0;
  for (int i = 0; i < 100; ++i) {
    admitted += a.open_connection("10.0.1." + std::to_string(i)) == Refusal::none ? 1 : 0;
  }
  CHECK(admitted == 64);
  CHECK(a.open_connection("10.0.9.9") == Refusal::pending_full);
  CHECK(a.addresses() == 64);  // the refused ones left nothing behind
}

TEST_CASE("sessions without the token never take the share kept for the token") {
  Admission a(Admission::for_sessions(16, true));
  int admitted = 0;
  for (int i = 0; i < 20; ++i) {
    admitted += a.open_session("10.0.2." + std::to_string(i), false) == Refusal::none ? 1 : 0;
  }
  CHECK(admitted == 12);
  CHECK(a.open_session("10.0.3.1", false) == Refusal::unauthenticated_full);
  for (int i = 0; i < 4; ++i) {
    CHECK(a.open_session("10.0.3.1", true) == Refusal::none);  // the operator, with the token
  }
  CHECK(a.open_session("10.0.3.1", true) == Refusal::sessions_full);
  CHECK_THAT(a.describe(Refusal::unauthenticated_full, "10.0.3.1"), Catch::Contains("4 more are kept"));
}

TEST_CASE("one address's sessions without the token stop at its cap, with the token they do not") {
  Admission a(Admission::for_sessions(16, true));
  for (int i = 0; i < 4; ++i) {
    REQUIRE(a.open_session("10.0.0.66", false) == Refusal::none);
  }
  CHECK(a.open_session("10.0.0.66", false) == Refusal::address_full);
  CHECK_THAT(a.describe(Refusal::address_full, "10.0.0.66"), Catch::Contains("from 10.0.0.66"));
  CHECK(a.open_session("10.0.0.66", true) == Refusal::none);
  a.authenticate_session("10.0.0.66");  // one of the four sent the token: its place is free
  CHECK(a.unauthenticated() == 3);
  CHECK(a.open_session("10.0.0.66", false) == Refusal::none);
}

TEST_CASE("ended sessions and connections free their places and leave no address behind") {
  Admission a(Admission::for_sessions(16, true));
  REQUIRE(a.open_connection("10.0.0.5") == Refusal::none);
  REQUIRE(a.open_session("10.0.0.5", false) == Refusal::none);
  REQUIRE(a.open_session("10.0.0.5", true) == Refusal::none);
  a.end_connection("10.0.0.5");
  a.end_session("10.0.0.5", false);
  a.end_session("10.0.0.5", true);
  CHECK(a.pending() == 0);
  CHECK(a.sessions() == 0);
  CHECK(a.unauthenticated() == 0);
  CHECK(a.addresses() == 0);
}

TEST_CASE("a ticket frees its place when it goes, and moves a session to the token's share") {
  const auto admission = std::make_shared<Admission>(Admission::for_sessions(16, true));
  {
    REQUIRE(admission->open_connection("10.0.0.8") == Refusal::none);
    const robstride_web::AdmissionTicket connection(admission, "10.0.0.8",
                                                    robstride_web::AdmissionTicket::Kind::connection, false);
    REQUIRE(admission->open_session("10.0.0.8", false) == Refusal::none);
    robstride_web::AdmissionTicket session(admission, "10.0.0.8", robstride_web::AdmissionTicket::Kind::session, false);
    session.authenticate();
    session.authenticate();  // once is what counts
    CHECK(admission->unauthenticated() == 0);
    CHECK(admission->sessions() == 1);
    CHECK(admission->pending() == 1);
  }
  CHECK(admission->sessions() == 0);
  CHECK(admission->pending() == 0);
  CHECK(admission->addresses() == 0);
}
