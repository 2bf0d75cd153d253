#pragma once
// A single-writer sequence lock: one thread publishes a small trivially copyable value (the RT
// loop, once per tick), any number of threads read consistent copies of it without ever making
// the writer wait.
//
// Contract:
// - One writing thread at a time (a change of writer needs a happens-before between the two,
//   e.g. a thread join or an acquire/release pair). Readers: any threads, concurrently.
// - publish() is wait-free, noexcept, allocation-free and lock-free: real-time safe. It costs
//   one atomic store per 8 bytes of T.
// - read() returns a copy that some publish() wrote whole (never a mix of two), retrying while
//   a publish is under way; it gives up (nullopt) only after `attempts` torn reads in a row.
//
// Every word of the payload is a std::atomic, so a reader that overlaps a publish reads stale or
// new words — never a data race — and the sequence tells it to retry. Ordering without fences
// (which ThreadSanitizer does not model): the writer marks the sequence odd, stores the words
// with release (so the odd mark is visible to whoever sees a new word), then stores the even
// sequence with release; the reader loads the sequence with acquire, the words with acquire
// (so a new word implies it will see a changed sequence), then the sequence again.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>

namespace jointd {

template <typename T>
requires std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>
class Seqlock {
 public:
  Seqlock() noexcept { publish(T{}); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  /// The writer only.
  void publish(const T& value) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t s = sequence_.load(std::memory_order_relaxed);
    sequence_.store(s + 1, std::memory_order_relaxed);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_release);
    sequence_.store(s + 2, std::memory_order_release);
  }

  /// Any thread: the last value published whole.
  std::optional<T> read(int attempts = 1000) const noexcept {
    std::array<std::uint64_t, kWords> words{};
    for (int a = 0; a < attempts; ++a) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if (before & 1u) continue;
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) != before) continue;
      T value;
      std::memcpy(static_cast<void*>(&value), words.data(), sizeof(T));
      return value;
    }
    return std::nullopt;
  }

  /// How many values have been published (the constructor's included).
  std::uint64_t published() const noexcept { return sequence_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace jointd
