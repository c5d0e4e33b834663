// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/core/bus_budget.hpp"

using namespace robstride::core;

TEST_CASE("eight motors at 1 kHz do not fit one 1 Mbit/s bus, and the refusal shows the sum") {
  BudgetInput input;
  input.bus = "can0";
  for (int i = 0; i < 8; ++i) {
    input.motors.push_back({"joint" + std::to_string(i), 1000.0});
  }
  const BusBudget b = compute_budget(input);
  CHECK(b.bits_per_second == 8 * 1000.0 * 2 * 160);
  CHECK(b.load == Approx(2.56));
  CHECK_FALSE(b.fits);
  CHECK_THAT(b.arithmetic, Catch::Contains("1000 Hz x 2 x 160 bits =    320000 bit/s") &&
                               Catch::Contains("total 2560000 bit/s = 256.0 % of 1000000 bit/s; limit 80 %") &&
                               Catch::Contains("over by 1760000 bit/s"));
}

TEST_CASE("an MIT-protocol motor's 11-bit frames cost less of the bus") {
  BudgetInput input;
  input.bus = "can0";
  input.motors.push_back({"hip", 1000.0, false});
  input.motors.push_back({"knee", 1000.0, true});
  const BusBudget b = compute_budget(input);
  CHECK(b.bits_per_second == 1000.0 * 2 * 160 + 1000.0 * 2 * 135);
  CHECK_THAT(b.arithmetic, Catch::Contains("1000 Hz x 2 x 135 bits =    270000 bit/s") &&
                               Catch::Contains("(135 for an MIT-protocol motor's 11-bit frames)"));
}

TEST_CASE("four motors at 500 Hz fit, with the room left for admin frames") {
  BudgetInput input;
  input.bus = "sim0";
  for (int i = 0; i < 4; ++i) {
    input.motors.push_back({"m" + std::to_string(i), 500.0});
  }
  const BusBudget b = compute_budget(input);
  CHECK(b.load == Approx(0.64));
  CHECK(b.fits);
  CHECK_THAT(b.arithmetic, Catch::Contains("fits, 160000 bit/s left"));
}

TEST_CASE("the load limit and the bitrate are the input's") {
  BudgetInput input;
  input.bitrate = 500'000;
  input.max_load = 0.5;
  input.motors.push_back({"m", 500.0});
  const BusBudget b = compute_budget(input);
  CHECK(b.load == Approx(0.32));
  CHECK(b.fits);
  input.motors.push_back({"n", 500.0});
  CHECK_FALSE(compute_budget(input).fits);
}

TEST_CASE("through the serial adapter the link must fit too: 17 bytes of 10 bits each way per period") {
  BudgetInput input;
  input.bus = "arm";
  input.serial_baud = 921'600;
  for (int i = 0; i < 4; ++i) {
    input.motors.push_back({"m" + std::to_string(i), 500.0});
  }
  const BusBudget fits = compute_budget(input);
  CHECK(fits.serial_load == Approx(2000.0 * 170 / 921'600));
  CHECK(fits.fits);
  CHECK_THAT(fits.arithmetic, Catch::Contains("serial link at 921600 baud: 2000 frames/s each way") &&
                                  Catch::Contains("36.9 % each way; limit 80 %"));
  input.serial_baud = 115'200;  // the bus fits (64 %), the link does not
  const BusBudget slow = compute_budget(input);
  CHECK(slow.load == Approx(0.64));
  CHECK_FALSE(slow.fits);
  CHECK_THAT(slow.arithmetic, Catch::Contains("over; lower rate_hz or use a SocketCAN adapter"));
  input.serial_baud = 0;
  CHECK(compute_budget(input).serial_load == 0);
}

TEST_CASE("through the serial adapter the budget states the USB latency and names a motor faster than it") {
  BudgetInput input;
  input.bus = "arm";
  input.serial_baud = 921'600;
  input.motors.push_back({"hip", 250.0});
  input.motors.push_back({"knee", 1000.0});
  const BusBudget b = compute_budget(input);
  CHECK(b.fits);  // a delay, not a load
  CHECK_THAT(b.arithmetic, Catch::Contains("up to 1.0 ms of USB each way, so a reply comes 2.4 ms after") &&
                               Catch::Contains("knee: its period (1.00 ms) is shorter") &&
                               Catch::Contains("rate_hz 422 or less") && !Catch::Contains("hip: its period"));
}
