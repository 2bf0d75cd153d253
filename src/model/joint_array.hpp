#pragma once
// Fixed-capacity per-joint storage: per-tick data never allocates, whatever the joint count.

#include <array>
#include <cassert>
#include <cstddef>

namespace jointd {

inline constexpr std::size_t kMaxJoints = 8;

/// Up to kMaxJoints values, one per configured joint. The size is set once, at start-up.
template <typename T>
class JointArray {
 public:
  JointArray() = default;
  explicit JointArray(std::size_t count) noexcept : count_(count) { assert(count <= kMaxJoints); }

  std::size_t size() const noexcept { return count_; }
  T& operator[](std::size_t j) noexcept {
    assert(j < count_);
    return items_[j];
  }
  const T& operator[](std::size_t j) const noexcept {
    assert(j < count_);
    return items_[j];
  }
  T* begin() noexcept { return items_.data(); }
  T* end() noexcept { return items_.data() + count_; }
  const T* begin() const noexcept { return items_.data(); }
  const T* end() const noexcept { return items_.data() + count_; }

 private:
  std::array<T, kMaxJoints> items_{};
  std::size_t count_ = 0;
};

}  // namespace jointd
