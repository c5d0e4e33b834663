#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>

#include "bus_check_command.hpp"
#include "decode_command.hpp"

namespace {

void add_decode(CLI::App& app, robstridectl::DecodeOptions& options, std::vector<std::string>& frames,
                std::vector<std::string>& models, std::vector<std::string>& host_ids) {
  CLI::App* decode =
      app.add_subcommand("decode",
                         "Decode RobStride CAN frames from stdin or arguments (candump, candump -L or cansend text), "
                         "e.g. candump -L can0 | robstridectl decode --model rs-03");
  decode->add_option("frames", frames, "Frames to decode instead of reading stdin, e.g. 02000AFD#A6D4808C7FFF0140");
  decode->add_option("--model", models,
                     "Motor model for scaling: MODEL for every motor, or ID=MODEL for one (repeatable; default rs-00)");
  decode
      ->add_option("--host-id", host_ids,
                   "Host ids on this bus, to tell requests from replies (repeatable; default 0xFD,0xFF,0xFE,0x00,0xAA)")
      ->delimiter(',');
  decode->add_flag("--json", options.json, "Print one JSON object per frame");
}

int run(int argc, char** argv) {
  CLI::App app{"robstridectl: admin and diagnostic tool for RobStride actuators"};
  app.require_subcommand(1);

  robstridectl::DecodeOptions decode_options;
  std::vector<std::string> frames;
  std::vector<std::string> models;
  std::vector<std::string> host_ids;
  add_decode(app, decode_options, frames, models, host_ids);

  std::vector<std::string> interfaces;
  CLI::App* bus_check = app.add_subcommand(
      "bus-check", "Open CAN interfaces as the daemon would and say what is wrong (no interface lists them)");
  bus_check->add_option("interfaces", interfaces, "CAN interfaces, e.g. can0");

  CLI11_PARSE(app, argc, argv);

  if (bus_check->parsed()) {
    return robstridectl::run_bus_check(interfaces, std::cout, std::cerr);
  }

  try {
    for (const auto& model : models) {
      robstridectl::apply_model_option(decode_options, model);
    }
    for (const auto& host : host_ids) {
      decode_options.host_ids.push_back(robstridectl::parse_byte_value(host, "--host-id"));
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "robstridectl decode: " << e.what() << '\n';
    return 2;
  }

  if (frames.empty()) {
    return robstridectl::run_decode(decode_options, std::cin, std::cout, std::cerr);
  }
  return robstridectl::run_decode(decode_options, frames, std::cout, std::cerr);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "robstridectl: " << e.what() << '\n';
    return 1;
  }
}
