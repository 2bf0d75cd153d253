#pragma once
// SHA-256 (FIPS 180-4), to name the exact bytes of a configuration file in a flight record: two
// records with the same digest ran the same config. Self-contained so that the daemon does not
// link a crypto library for one hash at start-up. Not real-time (files, strings); any thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace jointd {

using Sha256Digest = std::array<std::uint8_t, 32>;

/// Incremental hashing: update() any number of times, then digest() once.
class Sha256 {
 public:
  Sha256() noexcept;
  void update(std::string_view bytes) noexcept;
  /// Pads, finishes and returns the hash; the object must not be updated afterwards.
  Sha256Digest digest() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_bytes_ = 0;
  std::uint64_t total_bytes_ = 0;
};

/// Lower-case hexadecimal, 64 characters (what sha256sum prints).
std::string to_hex(const Sha256Digest& digest);

std::string sha256_hex(std::string_view bytes);

/// The SHA-256 of a file's bytes, in hex. Throws std::runtime_error naming the file when it
/// cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace jointd
