// SPDX-License-Identifier: Apache-2.0
#include "robstride/dds/default_config.hpp"

#include <cstdlib>
#include <filesystem>

namespace robstride::dds {

std::string installed_config_path() { return ROBSTRIDE_INSTALLED_CYCLONEDDS_XML; }

std::string default_to_installed_config() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): called before any thread exists
  if (std::getenv("CYCLONEDDS_URI") != nullptr) {
    return {};
  }
  const std::string path = installed_config_path();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return {};
  }
  const std::string uri = "file://" + path;
  setenv("CYCLONEDDS_URI", uri.c_str(), 0);  // NOLINT(concurrency-mt-unsafe): before any thread
  return "CYCLONEDDS_URI was not set: using " + path;
}

std::string_view sample_limits_fragment() noexcept {
  return "<Internal><MaxSampleSize>512KiB</MaxSampleSize><DefragReliableMaxSamples>4</DefragReliableMaxSamples>"
         "<DefragUnreliableMaxSamples>2</DefragUnreliableMaxSamples></Internal>";
}

void apply_sample_limits() {
  // NOLINTNEXTLINE(concurrency-mt-unsafe): called before any thread exists
  const char* given = std::getenv("CYCLONEDDS_URI");
  std::string uri(sample_limits_fragment());
  if (given != nullptr && *given != '\0') {
    uri = std::string(given) + "," + uri;
  }
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);  // NOLINT(concurrency-mt-unsafe): before any thread
}

}  // namespace robstride::dds
