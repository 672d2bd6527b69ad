#pragma once
// Status values returned by core libraries: they never exit, throw across the API or log-and-abort.
#include <optional>
#include <string>
#include <utility>

namespace roamer {

/// Success, or failure with a human-readable reason. [[nodiscard]]: every function returning one
/// must have its result looked at; where dropping it is right, the caller says why
/// (`static_cast<void>(...)` with a comment).
struct [[nodiscard]] Status {
  bool ok = true;
  std::string reason;
  static Status Ok() { return {}; }
  static Status Error(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

/// A value or the reason it could not be produced ([[nodiscard]] as Status).
template <typename T>
struct [[nodiscard]] Result {
  std::optional<T> value;
  std::string reason;
  static Result Ok(T v) { return {std::move(v), {}}; }
  static Result Error(std::string why) { return {std::nullopt, std::move(why)}; }
  explicit operator bool() const { return value.has_value(); }
  const T& operator*() const { return *value; }
  T& operator*() { return *value; }
  const T* operator->() const { return &*value; }
  T* operator->() { return &*value; }
};

}  // namespace roamer
