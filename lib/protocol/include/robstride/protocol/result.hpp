// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <utility>
#include <variant>

namespace robstride {

// A value or the reason there is none. std::expected is C++23; this is the
// small subset the project needs, with no allocation of its own.
template <typename T, typename E>
class Result {
 public:
  Result(T value) : state_(std::in_place_index<0>, std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(E error) : state_(std::in_place_index<1>, std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const noexcept { return state_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  [[nodiscard]] const T& value() const& { return std::get<0>(state_); }
  [[nodiscard]] T& value() & { return std::get<0>(state_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(state_)); }
  [[nodiscard]] const E& error() const& { return std::get<1>(state_); }
  // For noexcept code (the bus thread), where a throwing accessor cannot be used.
  [[nodiscard]] T value_or(const T& fallback) const noexcept {
    const T* v = std::get_if<0>(&state_);
    return v != nullptr ? *v : fallback;
  }
  [[nodiscard]] E error_or(const E& fallback) const noexcept {
    const E* e = std::get_if<1>(&state_);
    return e != nullptr ? *e : fallback;
  }

  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, E> state_;
};

}  // namespace robstride
