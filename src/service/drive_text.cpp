#include "service/drive_text.hpp"

#include <cstdio>

namespace jointd::service {

namespace {

std::string number(const nlohmann::json& v, const char* format) {
  if (!v.is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v.get<double>());
  return text;
}

}  // namespace

std::string drive_emcy_text(const nlohmann::json& drive) {
  const nlohmann::json e = drive.value("last_emcy", nlohmann::json());
  if (!e.is_object()) return "none";
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", e.value("code", 0U));
  return std::string(code) + " " + e.value("text", std::string()) + ", " +
         number(e.value("age_s", nlohmann::json()), "%.1f") + " s ago";
}

std::string drive_counters_text(const nlohmann::json& drive) {
  const nlohmann::json c = drive.value("counters", nlohmann::json::object());
  const nlohmann::json l = drive.value("latency_ms", nlohmann::json::object());
  auto count = [&c](const char* key) { return std::to_string(c.value(key, 0ULL)); };
  return "answers missed " + count("missed_answers") + ", late " + count("late_answers") + ", duplicate " +
         count("duplicate_tpdos") + ", long " + count("long_tpdos") + ", short " + count("short_tpdos") +
         ", malformed " + count("malformed_frames") + "; EMCYs " + count("emcys") + ", warnings " + count("warnings") +
         "; kernel drops " + count("rx_dropped") + "; latency ms enabling " +
         number(l.value("enabling_max", nlohmann::json()), "%.3f") + ", last " +
         number(l.value("last", nlohmann::json()), "%.3f") + ", max " +
         number(l.value("max", nlohmann::json()), "%.3f");
}

}  // namespace jointd::service
