// SPDX-License-Identifier: Apache-2.0
// The codec's cost per frame: the encoders and decoders the bus thread calls every slot.
#include <benchmark/benchmark.h>

#include "robstride/protocol/codec.hpp"

namespace {

namespace rp = robstride::protocol;

const rp::ModelSpec kSpec = rp::model_spec(rp::Model::rs03);

void encode_mit(benchmark::State& state) {
  rp::MitCommand mit{1, 0.5F, 1.0F, 50.0F, 2.0F, 0.25F};
  for (auto _ : state) {
    mit.position += 1e-6F;
    benchmark::DoNotOptimize(rp::encode(mit, kSpec.ranges));
  }
}
BENCHMARK(encode_mit);

void decode_feedback(benchmark::State& state) {
  const rp::Feedback feedback{1, 0xFD, rp::MotorMode::run, 0, 0.5F, 1.0F, 2.0F, 30.0F, false};
  const rp::CanFrame frame = rp::encode(feedback, kSpec.ranges).value();
  for (auto _ : state) {
    benchmark::DoNotOptimize(rp::decode_reply(frame, kSpec));
  }
}
BENCHMARK(decode_feedback);

void encode_param_write(benchmark::State& state) {
  const auto bytes = rp::pack_param_value(rp::ParamType::f32, 1.5).value();
  const rp::ParamWrite write{0xFD, 1, 0x7016, bytes};
  for (auto _ : state) {
    benchmark::DoNotOptimize(rp::encode(write, kSpec.ranges));
  }
}
BENCHMARK(encode_param_write);

void decode_param_read_reply(benchmark::State& state) {
  const rp::ParamReadReply reply{1, 0xFD, 0x7019, 0, rp::pack_param_value(rp::ParamType::f32, 0.25).value()};
  const rp::CanFrame frame = rp::encode(reply, kSpec.ranges).value();
  for (auto _ : state) {
    benchmark::DoNotOptimize(rp::decode_reply(frame, kSpec));
  }
}
BENCHMARK(decode_param_read_reply);

}  // namespace

BENCHMARK_MAIN();
