#pragma once
// Names a user gives in a config file or a request: a CAN bus's, a named trajectory's. One rule
// for all of them, so that a name that passes one reader passes the other. Real-time safe.

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace jointd {

/// 1 to max_bytes of the characters a-z A-Z 0-9 _ -.
constexpr bool is_identifier(std::string_view name, std::size_t max_bytes) noexcept {
  auto allowed = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
  return !name.empty() && name.size() <= max_bytes && std::all_of(name.begin(), name.end(), allowed);
}

/// A named trajectory's name (service.trajectories, and what a `move` request may name).
inline constexpr std::size_t kMaxTrajectoryNameBytes = 64;
constexpr bool is_valid_trajectory_name(std::string_view name) noexcept {
  return is_identifier(name, kMaxTrajectoryNameBytes);
}

}  // namespace jointd
