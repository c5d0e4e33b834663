// SPDX-License-Identifier: Apache-2.0
#include "recordings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <regex>

namespace robstride_web {

namespace recording = robstride::recording;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  return fmt::format("{:04}{:02}{:02}T{:02}{:02}{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour,
                     utc.tm_min, utc.tm_sec);
}

constexpr double kMiB = 1024.0 * 1024.0;

// The recordings in `directory`, never throwing: a directory that cannot be read lists nothing.
std::vector<std::filesystem::directory_entry> recordings_in(const std::filesystem::path& directory) {
  std::vector<std::filesystem::directory_entry> found;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(directory, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec) && is_recording_name(it->path().filename().string())) {
      found.push_back(*it);
    }
  }
  return found;
}

}  // namespace

bool is_recording_name(const std::string& name) {
  static const std::regex pattern(R"(robstride-\d{8}T\d{6}Z(-\d{1,3})?\.mcap)");
  return std::regex_match(name, pattern);
}

Recordings::Recordings(RecordingsOptions options, MakeClient make_client)
    : options_(std::move(options)), make_client_(std::move(make_client)) {
  if (enabled()) {
    thread_ = std::thread([this] { work(); });
  }
}

Recordings::~Recordings() {
  {
    const std::lock_guard lock(mutex_);
    ending_ = true;
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) {
    thread_.join();
  }
}

std::uint64_t Recordings::directory_bytes() const {
  std::uint64_t total = 0;
  std::error_code ec;
  for (const auto& entry : recordings_in(options_.directory)) {
    const auto size = entry.file_size(ec);
    total += ec ? 0 : size;
  }
  return total;
}

Recordings::Started Recordings::start(double seconds, const std::vector<recording::Recorded>& topics) {
  if (!enabled()) {
    return {false, "record_start: this gateway has no recordings directory (robstride-web --recordings DIR)"};
  }
  if (!(seconds > 0) || seconds > options_.max_seconds) {
    return {false, fmt::format("record_start: 'seconds' must be above 0 and at most {:g} (--recording-max-seconds)",
                               options_.max_seconds)};
  }
  const std::uint64_t used = directory_bytes();
  // A recording needs room for its header and index at least.
  constexpr std::uint64_t kLeastRoom = std::uint64_t{1} << 20;
  if (used + kLeastRoom > options_.max_directory_bytes) {
    return {false, fmt::format("record_start: {} holds {:.1f} MiB of recordings, its limit is {:.1f} MiB "
                               "(--recordings-max-mib): delete some first",
                               options_.directory.string(), static_cast<double>(used) / kMiB,
                               static_cast<double>(options_.max_directory_bytes) / kMiB)};
  }
  const std::lock_guard lock(mutex_);
  if (job_) {
    return {false, fmt::format("record_start: {} is being recorded; stop it first", running_)};
  }
  std::string name = fmt::format("robstride-{}.mcap", utc_stamp());
  std::error_code ec;
  for (int n = 1; std::filesystem::exists(options_.directory / name, ec) && n < 1000; ++n) {
    name = fmt::format("robstride-{}-{}.mcap", utc_stamp(), n);
  }
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  job_ = Job{options_.directory / name, until, topics, options_.max_directory_bytes - used};
  running_ = name;
  running_bytes_ = 0;
  stop_ = false;
  wake_.notify_all();
  return {true, fmt::format("recording {:g} s to {}", seconds, name)};
}

std::string Recordings::stop() {
  const std::lock_guard lock(mutex_);
  if (!job_) {
    return "record_stop: nothing is being recorded";
  }
  stop_ = true;
  wake_.notify_all();
  return fmt::format("record_stop: ending {}", running_);
}

void Recordings::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return ending_ || job_.has_value(); });
    if (ending_) {
      return;
    }
    const Job job = *job_;
    lock.unlock();
    try {
      run(job);
    } catch (const std::exception& e) {  // no DDS client could be made: the gateway goes on
      const std::lock_guard failed(mutex_);
      last_result_ = fmt::format("{}: not recorded: {}", job.path.filename().string(), e.what());
    }
    lock.lock();
    job_.reset();
    running_.clear();
  }
}

void Recordings::run(const Job& job) {
  const auto finish = [this](std::string result) {
    const std::lock_guard lock(mutex_);
    last_result_ = std::move(result);
  };
  const std::string name = job.path.filename().string();
  // A client of its own for each recording, gone with it: between recordings the gateway keeps no
  // reader of the daemon's busy topics for the recorder.
  const auto client = make_client_();
  std::ofstream file(job.path, std::ios::binary | std::ios::trunc);
  if (!file) {
    finish(fmt::format("{}: cannot write it in {}; check the directory and its permissions", name,
                       options_.directory.string()));
    return;
  }
  std::vector<recording::Recorded> topics = job.topics;
  if (topics.empty()) {
    topics = recording::all_topics();
  }
  recording::McapRecorder recorder(file, client->prefix(), topics, job.max_bytes);
  std::string why = "its time was up";
  while (true) {
    {
      std::unique_lock lock(mutex_);
      running_bytes_ = recorder.bytes();
      if (wake_.wait_for(lock, std::chrono::milliseconds(2), [this] { return stop_; })) {
        why = ending_ ? "robstride-web stopped" : "stopped from the page";
        break;
      }
    }
    if (Clock::now() >= job.until) {
      break;
    }
    if (!recorder.record(*client)) {
      why = "the recordings directory's size limit was reached";
      break;
    }
    if (!recorder.good()) {
      why = "writing failed (disk full?)";
      break;
    }
  }
  recorder.close();
  file.close();
  std::uint64_t messages = 0;
  for (const auto& entry : recorder.counts()) {
    messages += entry.second;
  }
  finish(fmt::format("{}: {} messages, {:.1f} KiB; ended because {}", name, messages,
                     static_cast<double>(recorder.bytes()) / 1024.0, why));
}

json Recordings::status() const {
  json files = json::array();
  std::error_code ec;
  auto entries = enabled() ? recordings_in(options_.directory) : std::vector<std::filesystem::directory_entry>{};
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path().filename() > b.path().filename(); });
  const std::lock_guard lock(mutex_);
  std::uint64_t used = 0;
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    const std::uint64_t size = entry.file_size(ec);
    used += ec ? 0 : size;
    if (files.size() < kListed) {
      files.push_back(json{{"name", name}, {"bytes", size}, {"recording", name == running_}});
    }
  }
  return json{{"type", "recordings"},
              {"enabled", enabled()},
              {"recording", running_.empty() ? json(nullptr) : json{{"name", running_}, {"bytes", running_bytes_}}},
              {"last", last_result_},
              {"files", std::move(files)},
              {"unlisted", entries.size() - std::min(entries.size(), kListed)},
              {"used_bytes", used},
              {"max_bytes", options_.max_directory_bytes},
              {"max_seconds", options_.max_seconds}};
}

std::optional<std::filesystem::path> Recordings::finished(const std::string& name) const {
  if (!enabled() || !is_recording_name(name)) {
    return std::nullopt;
  }
  {
    const std::lock_guard lock(mutex_);
    if (name == running_) {
      return std::nullopt;
    }
  }
  const auto path = options_.directory / name;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) ? std::optional(path) : std::nullopt;
}

}  // namespace robstride_web
