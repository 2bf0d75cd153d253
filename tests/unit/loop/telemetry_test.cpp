#include "loop/telemetry.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "control/adaptive_feedforward.hpp"
#include "safety/fault.hpp"

namespace jointd {
namespace {

// Checked at compile time too: the encoding is constexpr.
static_assert(encode_optional(std::optional<FaultKind>{}) == 0);
static_assert(decode_optional<FaultKind>(encode_optional(std::optional{FaultKind::drive_rebooted})) ==
              FaultKind::drive_rebooted);

template <typename Enum>
void expect_every_enumerator_round_trips() {
  EXPECT_EQ(encode_optional(std::optional<Enum>{}), 0u);
  EXPECT_EQ(decode_optional<Enum>(0), std::nullopt);
  for (std::size_t i = 0; i < kRecordedEnumCount<Enum>; ++i) {
    const auto e = static_cast<Enum>(i);
    const std::uint8_t code = encode_optional(std::optional{e});
    EXPECT_EQ(code, i + 1) << "enumerator " << i;
    EXPECT_EQ(decode_optional<Enum>(code), e) << "enumerator " << i;
  }
  // A byte beyond the enum (a newer writer, a damaged record) is no enumerator.
  EXPECT_EQ(decode_optional<Enum>(static_cast<std::uint8_t>(kRecordedEnumCount<Enum> + 1)), std::nullopt);
  EXPECT_EQ(decode_optional<Enum>(255), std::nullopt);
}

TEST(OptionalEnumEncoding, EveryFaultKindRoundTrips) {
  expect_every_enumerator_round_trips<FaultKind>();
  // The count is the enum's: its last enumerator has a name, the one after it none.
  EXPECT_EQ(to_string(static_cast<FaultKind>(kFaultKindCount - 1)), "drive_rebooted");
}

TEST(OptionalEnumEncoding, EveryAdaptationStateRoundTrips) {
  expect_every_enumerator_round_trips<AdaptationState>();
  EXPECT_EQ(static_cast<std::size_t>(AdaptationState::fallen_back) + 1, kAdaptationStateCount);
}

}  // namespace
}  // namespace jointd
