// `drive.eds` with jointd --check-config, against the EDS the simulated drive writes of itself
// (jointd-simdrive --write-eds): its own EDS is accepted, with the EDS's default mapping printed
// beside jointd's; a mutated one (an object missing, not mappable, read-only) is refused with a
// message naming the EDS file, the section and the object; --write-eds refuses drives whose EDS
// would differ.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run_process.hpp"
#include "support/temp_dir.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

constexpr const char* kConfig = R"(controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: vcan0}
joints:
  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    limits: {max_torque_nm: 10.0}
    drive: {node_id: 1, increments_per_revolution: 1048576, eds: drive.eds}
)";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class DriveEds : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir.path() / "run.yaml") << kConfig;
    test::ChildProcess write(JOINTD_SIMDRIVE_EXE, {"--config", "config/simdrive.yaml", "--write-eds", eds().string()});
    ASSERT_EQ(write.wait(), 0) << write.err();
    text = read(eds());
  }
  std::filesystem::path eds() const { return dir.path() / "drive.eds"; }
  // The arguments of jointd --check-config on the config, `edited` written as its EDS.
  std::vector<std::string> check(const std::string& edited) const {
    std::ofstream(eds()) << edited;
    return {"--check-config", (dir.path() / "run.yaml").string()};
  }
  // The text with the first `from` after section `section` replaced by `to`.
  std::string edit(const std::string& section, const std::string& from, const std::string& to) const {
    std::string t = text;
    const auto at = t.find("[" + section + "]\n");
    const auto key = t.find(from, at);
    EXPECT_NE(at, std::string::npos);
    return t.replace(key, from.size(), to);
  }

  test::TempDir dir{"drive-eds"};
  std::string text;
};

TEST_F(DriveEds, TheSimulatedDrivesOwnEdsIsAcceptedAndItsDefaultMappingPrinted) {
  test::ChildProcess c(JOINTD_EXE, check(text));
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_THAT(c.out(), HasSubstr("run.yaml: joint joint0 (node 1): mapping, the EDS's default | jointd's:\n"
                                 "  EDS:    RPDO1 0x201 type 1: 0x6040:00/16 0x6071:00/16\n"));
  EXPECT_THAT(c.out(), HasSubstr("  jointd: TPDO2 0x281 type 1: 0x606C:00/32 0x6061:00/8\n"));
  EXPECT_THAT(c.out(), HasSubstr("drive.eds: no [60A9] (0x60A9:00): 0x606C is taken in drive.velocity_unit"));
  EXPECT_THAT(c.out(), HasSubstr("run.yaml: valid"));
}

TEST_F(DriveEds, AMappedObjectMissingIsRefused) {
  std::string t = text;
  const auto at = t.find("[6077]\n");
  t.erase(at, t.find("\n[", at) + 1 - at);
  test::ChildProcess c(JOINTD_EXE, check(t));
  EXPECT_EQ(c.wait(), 2);
  EXPECT_THAT(c.err(), HasSubstr("joints[0].drive.eds: " + eds().string() +
                                 ": TPDO1 entry 3 [1A00sub3] maps 0x6077:00 (16 bits): the EDS has no [6077]"));
}

TEST_F(DriveEds, AnObjectNotMappableIsRefused) {
  test::ChildProcess c(JOINTD_EXE, check(edit("6041", "PDOMapping=1", "PDOMapping=0")));
  EXPECT_EQ(c.wait(), 2);
  EXPECT_THAT(c.err(),
              HasSubstr(eds().string() + ": TPDO1 entry 1 [1A00sub1] maps 0x6041:00 (16 bits): [6041] 'Statusword' "
                                         "is not PDO-mappable (PDOMapping=0)"));
}

TEST_F(DriveEds, AnRpdoObjectReadOnlyIsRefused) {
  test::ChildProcess c(JOINTD_EXE, check(edit("6071", "AccessType=rw", "AccessType=ro")));
  EXPECT_EQ(c.wait(), 2);
  EXPECT_THAT(c.err(),
              HasSubstr(eds().string() + ": RPDO1 entry 2 [1600sub2] maps 0x6071:00 (16 bits): [6071] 'Target torque' "
                                         "is AccessType=ro; an RPDO's object must be writable"));
}

TEST_F(DriveEds, AnEdsThatCannotBeReadIsNamed) {
  std::filesystem::remove(eds());
  test::ChildProcess c(JOINTD_EXE, {"--check-config", (dir.path() / "run.yaml").string()});
  EXPECT_EQ(c.wait(), 2);
  EXPECT_THAT(c.err(), HasSubstr("joints[0].drive.eds: " + eds().string() + ": cannot be read"));
}

TEST_F(DriveEds, WriteEdsRefusesDrivesThatDoNotShareTheRatedTorqueItWrites) {
  const std::filesystem::path config = dir.path() / "two-motors.yaml";
  std::ofstream(config) << "nodes:\n"
                           "  - {node_id: 1, rated_torque_mnm: 10000,\n"
                           "     plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}}\n"
                           "  - {node_id: 2, rated_torque_mnm: 5000,\n"
                           "     plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}}\n";
  test::ChildProcess c(JOINTD_SIMDRIVE_EXE, {"--config", config.string(), "--write-eds", eds().string()});
  EXPECT_EQ(c.wait(), 2);
  EXPECT_THAT(c.err() + c.out(), HasSubstr("node 2 has another rated_torque_mnm (0x6076's DefaultValue) than node 1"));
}

}  // namespace
}  // namespace jointd
