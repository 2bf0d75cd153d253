#pragma once
// A bounded, lock-free single-producer single-consumer ring of fixed-size records: the RT loop
// pushes one telemetry record per tick, a non-RT writer thread drains them.
//
// Contract:
// - Exactly one thread calls try_push (the producer) and exactly one thread calls try_pop / drain
//   (the consumer) at any time; one thread may be both. capacity() may be called by anyone.
// - The storage is allocated and value-initialised (so its pages are touched) once, in the
//   constructor (start-up). After that no call allocates, locks or makes a system call:
//   try_push, try_pop and drain (given a real-time safe sink) are real-time safe.
// - try_push never blocks: a full ring returns false and the producer counts the drop.
// - Records arrive exactly once, in push order.
//
// Memory ordering: the producer publishes a slot with a release store of the write index after
// copying the record in; the consumer's acquire load of that index makes the record visible.
// Symmetrically, the consumer frees a slot with a release store of the read index. Each side
// keeps a private copy of the other side's index and reloads it only when the ring looks full
// (or empty), so in steady state the indices' cache lines do not bounce between the cores.

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace jointd {

/// Separation of data written by different cores. 128 rather than 64 bytes: x86's adjacent-line
/// prefetcher pulls cache lines in pairs, and some Arm cores have 128-byte lines.
inline constexpr std::size_t kFalseSharingRangeBytes = 128;

template <typename Record>
requires std::is_trivially_copyable_v<Record> && std::is_default_constructible_v<Record>
class SpscRing {
 public:
  /// Room for `capacity` records. Throws std::invalid_argument if capacity is 0; std::bad_alloc.
  explicit SpscRing(std::size_t capacity)
      : slot_count_(checked_slot_count(capacity)), slots_(std::make_unique<Record[]>(slot_count_)) {}

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return slot_count_ - 1; }

  /// Producer only. Copies `record` in; false (and no effect) if the ring is full.
  [[nodiscard]] bool try_push(const Record& record) noexcept {
    const std::size_t write = write_index_.load(std::memory_order_relaxed);
    const std::size_t next = advance(write);
    if (next == read_index_seen_) {
      read_index_seen_ = read_index_.load(std::memory_order_acquire);
      if (next == read_index_seen_) return false;
    }
    slots_[write] = record;
    write_index_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer only. The oldest record, or nullopt if the ring is empty.
  [[nodiscard]] std::optional<Record> try_pop() noexcept {
    const std::size_t read = read_index_.load(std::memory_order_relaxed);
    if (read == write_index_seen_) {
      write_index_seen_ = write_index_.load(std::memory_order_acquire);
      if (read == write_index_seen_) return std::nullopt;
    }
    std::optional<Record> record{slots_[read]};
    read_index_.store(advance(read), std::memory_order_release);
    return record;
  }

  /// Consumer only. Hands each record present at the call, oldest first, to sink(const Record&),
  /// freeing its slot once sink returns; returns how many were handed over. Records pushed while
  /// draining are left for the next call. If sink throws, the record it was given stays in the
  /// ring and the exception propagates.
  template <typename Sink>
  std::size_t drain(Sink&& sink) noexcept(noexcept(sink(std::declval<const Record&>()))) {
    std::size_t read = read_index_.load(std::memory_order_relaxed);
    write_index_seen_ = write_index_.load(std::memory_order_acquire);
    std::size_t count = 0;
    while (read != write_index_seen_) {
      sink(std::as_const(slots_[read]));
      read = advance(read);
      read_index_.store(read, std::memory_order_release);
      ++count;
    }
    return count;
  }

 private:
  // One slot stays empty so that "full" (write + 1 == read) and "empty" (write == read) differ.
  static std::size_t checked_slot_count(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("SpscRing capacity must be at least 1");
    return capacity + 1;
  }
  std::size_t advance(std::size_t index) const noexcept { return index + 1 == slot_count_ ? 0 : index + 1; }

  // Read-only after construction, shared by both sides.
  const std::size_t slot_count_;
  const std::unique_ptr<Record[]> slots_;
  // Written by the producer.
  alignas(kFalseSharingRangeBytes) std::atomic<std::size_t> write_index_{0};
  std::size_t read_index_seen_ = 0;
  // Written by the consumer.
  alignas(kFalseSharingRangeBytes) std::atomic<std::size_t> read_index_{0};
  std::size_t write_index_seen_ = 0;
};

}  // namespace jointd
