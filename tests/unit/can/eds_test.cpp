// The EDS reader (hal/can/eds.hpp) and the check of a drive's set-up against it
// (hal/can/eds_check.hpp), on small EDS texts: a drive that fits docs/design.md's default mapping,
// and each mutation that must be refused (object missing, not mappable, wrong size, wrong access,
// too few PDOs) with its message naming the file, the section and the object.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "hal/can/eds.hpp"
#include "hal/can/eds_check.hpp"

namespace jointd::can {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

std::string var(const std::string& section, const char* type, const char* access, bool pdo,
                const std::string& value = "") {
  return "[" + section + "]\nParameterName=" + section + "\nObjectType=0x7\nDataType=" + type +
         "\nAccessType=" + access + (value.empty() ? "" : "\nDefaultValue=" + value) +
         "\nPDOMapping=" + (pdo ? "1" : "0") + "\n";
}

std::string pdo(const std::string& comm, const std::string& map, const std::string& cob,
                const std::vector<std::string>& entries) {
  std::string s = "[" + comm + "]\nSubNumber=3\nObjectType=0x9\n" + var(comm + "sub0", "0x0005", "ro", false, "2") +
                  var(comm + "sub1", "0x0007", "rw", false, cob) + var(comm + "sub2", "0x0005", "rw", false, "1");
  s += "[" + map + "]\nSubNumber=9\nObjectType=0x9\n" +
       var(map + "sub0", "0x0005", "rw", false, std::to_string(entries.size()));
  for (std::size_t k = 1; k <= 8; ++k)
    s += var(map + "sub" + std::to_string(k), "0x0007", "rw", false, k <= entries.size() ? entries[k - 1] : "0");
  return s;
}

// A drive with every object jointd needs and writes, its factory mapping docs/design.md's default.
std::string good_eds() {
  return "; a small EDS\n[DeviceInfo]\nNrOfRXPDO=4\nNrOfTXPDO=4\n" + var("1000", "0x0007", "ro", false, "0x00020192") +
         var("1006", "0x0007", "rw", false) + var("1015", "0x0006", "rw", false) + "[1016]\nSubNumber=2\n" +
         var("1016sub0", "0x0005", "ro", false, "1") + var("1016sub1", "0x0007", "rw", false) +
         var("1017", "0x0006", "rw", false) + var("1019", "0x0005", "rw", false) +
         pdo("1400", "1600", "$NODEID+0x200", {"0x60400010", "0x60710010"}) +
         pdo("1800", "1A00", "$NODEID+0x180", {"0x60410010", "0x60640020", "0x60770010"}) +
         pdo("1801", "1A01", "$NODEID+0x280", {"0x606C0020", "0x60610008"}) + var("6007", "0x0003", "rw", false) +
         var("6040", "0x0006", "rw", true) + var("6041", "0x0006", "ro", true) + var("605A", "0x0003", "rw", false) +
         var("6060", "0x0002", "rw", true) + var("6061", "0x0002", "ro", true) + var("6064", "0x0004", "ro", true) +
         var("606C", "0x0004", "ro", true) + var("6071", "0x0003", "rw", true) + var("6072", "0x0006", "rw", true) +
         var("6076", "0x0007", "ro", false) + var("6077", "0x0003", "ro", true) + var("60A9", "0x0007", "rw", false) +
         "[60C2]\nSubNumber=3\n" + var("60C2sub0", "0x0005", "ro", false, "2") +
         var("60C2sub1", "0x0005", "rw", false) + var("60C2sub2", "0x0002", "rw", false) +
         var("6502", "0x0007", "ro", false);
}

DriveSetup setup() {
  DriveSetup s;
  s.quick_stop_option_code = 2;
  return s;
}

EdsReview review(const std::string& text) { return check_against_eds(parse_eds(text, "vendor.eds"), setup(), {}); }

// Replaces the section `section`'s line starting with `key=` by `key=value`.
std::string with(std::string text, const std::string& section, const std::string& key, const std::string& value) {
  const auto at = text.find("[" + section + "]\n");
  EXPECT_NE(at, std::string::npos) << section;
  const auto line = text.find("\n" + key + "=", at);
  const auto end = text.find('\n', line + 1);
  return text.replace(line + 1, end - line - 1, key + "=" + value);
}

std::string without(std::string text, const std::string& section) {
  const auto at = text.find("[" + section + "]\n");
  EXPECT_NE(at, std::string::npos) << section;
  const auto next = text.find("\n[", at + 1);
  return text.erase(at, next == std::string::npos ? std::string::npos : next + 1 - at);
}

TEST(Eds, ReadsVarAndRecordEntriesWithTheirTypeAccessAndMapping) {
  const Eds eds = parse_eds(good_eds(), "vendor.eds");
  EXPECT_EQ(eds.rx_pdos, 4);
  EXPECT_EQ(eds.tx_pdos, 4);
  const EdsEntry* statusword = eds.find(0x6041, 0);
  ASSERT_NE(statusword, nullptr);
  EXPECT_EQ(statusword->section, "6041");
  EXPECT_EQ(statusword->data_type, 0x0006);
  EXPECT_EQ(statusword->access, EdsAccess::ro);
  EXPECT_TRUE(statusword->pdo_mapping);
  const EdsEntry* entry = eds.find(0x1A00, 1);
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->section, "1A00sub1");
  EXPECT_EQ(entry->default_value, "0x60410010");
  EXPECT_EQ(eds.find(0x1A00, 0x09), nullptr);
  EXPECT_EQ(eds.find(0x1018, 0), nullptr);  // a RECORD's own section is no entry
}

TEST(Eds, KeysAndSectionsAreCaseInsensitiveHex) {
  const Eds eds = parse_eds("[1a00sub2]\nparametername=x\ndatatype=0x0007\naccesstype=RW\n", "x.eds");
  ASSERT_NE(eds.find(0x1A00, 2), nullptr);
  EXPECT_EQ(eds.find(0x1A00, 2)->access, EdsAccess::rw);
}

TEST(Eds, BadInputIsNamedWithTheFileAndSection) {
  EXPECT_THROW(
      {
        try {
          parse_eds("[6041]\nParameterName=Statusword\nDataType=0x0006\n", "v.eds");
        } catch (const EdsError& e) {
          EXPECT_THAT(e.what(), HasSubstr("v.eds: [6041]: no accesstype"));
          throw;
        }
      },
      EdsError);
  EXPECT_THROW(
      {
        try {
          parse_eds("[6041]\nDataType=0x0006\nAccessType=readonly\n", "v.eds");
        } catch (const EdsError& e) {
          EXPECT_THAT(e.what(),
                      HasSubstr("v.eds: [6041]: AccessType 'readonly'; allowed: ro, wo, rw, rwr, rww, const"));
          throw;
        }
      },
      EdsError);
  EXPECT_THROW(parse_eds("[6041]\nthis is no key\n", "v.eds"), EdsError);
  EXPECT_THROW(load_eds("/nonexistent/vendor.eds"), EdsError);
}

TEST(Eds, DefaultValuesWithNodeId) {
  const NodeId n = *NodeId::from(3);
  EXPECT_EQ(default_number("$NODEID+0x180", n), 0x183u);
  EXPECT_EQ(default_number("0x180+$NODEID", n), 0x183u);
  EXPECT_EQ(default_number("$nodeid+0x80000180", n), 0x80000183u);
  EXPECT_EQ(default_number("255", n), 255u);
  EXPECT_EQ(default_number("010", n), 8u);
  EXPECT_EQ(default_number("jointd-simdrive", n), std::nullopt);
  EXPECT_EQ(default_number("", n), std::nullopt);
}

TEST(EdsCheck, TheDefaultMappingFitsADriveThatHasEverything) {
  const EdsReview r = review(good_eds());
  EXPECT_THAT(r.errors, IsEmpty());
  EXPECT_THAT(r.notes, IsEmpty());
}

TEST(EdsCheck, AMappedObjectTheDriveDoesNotHaveIsRefused) {
  EXPECT_THAT(review(without(good_eds(), "6077")).errors,
              ElementsAre("vendor.eds: TPDO1 entry 3 [1A00sub3] maps 0x6077:00 (16 bits): the EDS has no [6077]; "
                          "expected the object the drive maps"));
}

TEST(EdsCheck, AnObjectThatIsNotMappableIsRefused) {
  EXPECT_THAT(review(with(good_eds(), "6041", "PDOMapping", "0")).errors,
              ElementsAre("vendor.eds: TPDO1 entry 1 [1A00sub1] maps 0x6041:00 (16 bits): [6041] '6041' is not "
                          "PDO-mappable (PDOMapping=0)"));
}

TEST(EdsCheck, AnObjectOfAnotherSizeIsRefused) {
  EXPECT_THAT(review(with(good_eds(), "6064", "DataType", "0x0003")).errors,
              ElementsAre("vendor.eds: TPDO1 entry 2 [1A00sub2] maps 0x6064:00 (32 bits): [6064] '6064' is 16 bits "
                          "(DataType 0x0003)"));
}

TEST(EdsCheck, AnRpdoObjectTheMasterCannotWriteIsRefused) {
  EXPECT_THAT(review(with(good_eds(), "6071", "AccessType", "ro")).errors,
              ElementsAre("vendor.eds: RPDO1 entry 2 [1600sub2] maps 0x6071:00 (16 bits): [6071] '6071' is "
                          "AccessType=ro; an RPDO's object must be writable (rw, rww, rwr or wo)"));
}

TEST(EdsCheck, ATpdoObjectTheDriveCannotSendIsRefused) {
  EXPECT_THAT(review(with(good_eds(), "6041", "AccessType", "wo")).errors,
              ElementsAre("vendor.eds: TPDO1 entry 1 [1A00sub1] maps 0x6041:00 (16 bits): [6041] '6041' is "
                          "AccessType=wo; a TPDO's object must be readable (ro, const, rw, rwr or rww)"));
}

TEST(EdsCheck, MorePdosThanTheDriveHasAreRefused) {
  const EdsReview r = review(with(good_eds(), "DeviceInfo", "NrOfTXPDO", "1"));
  EXPECT_THAT(r.errors, ElementsAre("vendor.eds: the mapping uses 2 TPDOs; [DeviceInfo] NrOfTXPDO=1"));
}

TEST(EdsCheck, AMissingMappingEntryIsRefused) {
  EXPECT_THAT(review(without(good_eds(), "1A01sub2")).errors,
              ElementsAre("vendor.eds: TPDO2 needs [1A01sub2] (mapping entry), which the EDS does not have"));
}

TEST(EdsCheck, AFixedMappingIsRefused) {
  EXPECT_THAT(review(with(good_eds(), "1A00sub0", "AccessType", "ro")).errors,
              ElementsAre("vendor.eds: TPDO1: [1A00sub0] '1A00sub0' (number of mapped objects) is AccessType=ro; "
                          "jointd writes it (expected rw)"));
}

TEST(EdsCheck, ARequiredCia402ObjectMissingIsRefused) {
  EXPECT_THAT(review(without(good_eds(), "6060")).errors,
              ElementsAre("vendor.eds: no [6060] (0x6060:00, modes of operation: CST is written); expected in every "
                          "CiA 402 drive jointd commissions"));
}

TEST(EdsCheck, OptionalObjectsAbsentOrReadOnlyAreNoted) {
  std::string text = without(without(good_eds(), "60A9"), "6502");
  text = with(text, "6072", "AccessType", "ro");
  const EdsReview r = review(text);
  EXPECT_THAT(r.errors, IsEmpty());
  EXPECT_THAT(r.notes, ElementsAre("vendor.eds: [6072] '6072' (0x6072:00) is AccessType=ro: the drive keeps its max "
                                   "torque (only jointd's saturation limits the torque)",
                                   "vendor.eds: no [60A9] (0x60A9:00): 0x606C is taken in drive.velocity_unit",
                                   "vendor.eds: no [6502] (supported drive modes): CST support is not confirmed before "
                                   "0x6060 = 10"));
}

TEST(EdsCheck, ARatedTorqueOfZeroByDefaultIsNotedUnlessTheConfigGivesOne) {
  std::string text = good_eds();
  const auto at = text.find("\nAccessType=", text.find("[6076]\n"));
  text.insert(at, "\nDefaultValue=0x00000000");
  EXPECT_THAT(
      review(text).notes,
      ElementsAre("vendor.eds: [6076] '6076' has DefaultValue=0x00000000: a drive that still holds it is refused "
                  "at start (motor rated torque 0); give drive.rated_torque_mnm, the motor's rated torque in "
                  "mN·m"));
  EXPECT_THAT(review(good_eds()).notes, IsEmpty());  // no default: the drive's own value
  DriveSetup given = setup();
  given.rated_torque_mnm = 2000;
  for (const std::string& note : check_against_eds(parse_eds(text, "vendor.eds"), given, {}).notes)
    EXPECT_THAT(note, Not(HasSubstr("DefaultValue=0x00000000")));
}

TEST(EdsCheck, TheDefaultMappingIsPrintedBesideJointds) {
  const Eds eds = parse_eds(good_eds(), "vendor.eds");
  const NodeId n = *NodeId::from(1);
  EXPECT_THAT(describe_eds_default_mapping(eds, n),
              ElementsAre("RPDO1 0x201 type 1: 0x6040:00/16 0x6071:00/16",
                          "TPDO1 0x181 type 1: 0x6041:00/16 0x6064:00/32 0x6077:00/16",
                          "TPDO2 0x281 type 1: 0x606C:00/32 0x6061:00/8"));
  EXPECT_EQ(describe_eds_default_mapping(eds, n), describe_mapping(default_mapping(n)));
}

}  // namespace
}  // namespace jointd::can
