#include "config/drive_eds.hpp"

#include "hal/can/eds.hpp"
#include "hal/can/eds_check.hpp"

namespace jointd {

void check_drive_eds(const YamlMap& drive_map, const DriveSettings& drive, const CanBackendSettings& can,
                     const std::string& joint_name, std::vector<std::string>& notes) {
  can::Eds eds;
  try {
    eds = can::load_eds(drive.eds_path);
  } catch (const can::EdsError& e) {
    drive_map.fail("eds", e.what());
  }
  const can::EdsWrites writes{.sync_counter = can.buses.at(drive.bus).sync_counter_overflow.has_value(),
                              .heartbeat_consumer = can.drive_consumer_time_ms > 0,
                              .heartbeat_producer = can.heartbeat_producer_ms > 0};
  const can::EdsReview review = can::check_against_eds(eds, drive.setup, writes);
  if (!review.errors.empty()) {
    std::string all;
    for (const std::string& e : review.errors) all += (all.empty() ? "" : "; ") + e;
    drive_map.fail("eds", all + " (docs/drives.md, \"Checking the config against the EDS\")");
  }
  const std::string who = "joint " + joint_name + " (node " + std::to_string(drive.node_id) + "): ";
  for (const std::string& n : review.notes) notes.push_back(who + n);
  std::string mapping = who + "mapping, the EDS's default | jointd's:";
  const std::vector<std::string> theirs = can::describe_eds_default_mapping(eds, drive.setup.node);
  const std::vector<std::string> ours = can::describe_mapping(drive.setup.mapping);
  for (const std::string& l : theirs) mapping += "\n  EDS:    " + l;
  for (const std::string& l : ours) mapping += "\n  jointd: " + l;
  notes.push_back(mapping);
}

}  // namespace jointd
