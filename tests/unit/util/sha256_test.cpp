#include "util/sha256.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "support/temp_file.hpp"

namespace jointd {
namespace {

// What sha256sum (coreutils) prints for the file: the independent implementation to agree with.
std::string sha256sum_of(const std::string& path) {
  const std::string command = "sha256sum '" + path + "'";
  std::FILE* p = ::popen(command.c_str(), "r");
  if (!p) return "popen failed";
  char hex[65] = {};
  const std::size_t n = std::fread(hex, 1, 64, p);
  ::pclose(p);
  return std::string(hex, n);
}

// FIPS 180-2, appendix B, and the NIST example values for SHA-256.
TEST(Sha256, MatchesTheFipsTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),  // 448 bits
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopq"
                 "rstnopqrstu"),  // 896 bits
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1'000'000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecewiseUpdatesGiveTheSameDigestAsOne) {
  const std::string million(1'000'000, 'a');
  Sha256 h;
  // 997 is prime: the pieces end at every offset within a 64-byte block.
  for (std::size_t at = 0; at < million.size(); at += 997) h.update(std::string_view(million).substr(at, 997));
  EXPECT_EQ(to_hex(h.digest()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Every length around the padding's edges (55/56 and 63/64 bytes mod 64), against sha256sum.
TEST(Sha256, AgreesWithSha256sumAcrossThePaddingBoundaries) {
  for (std::size_t length = 0; length <= 130; ++length) {
    std::string bytes;
    for (std::size_t i = 0; i < length; ++i) bytes.push_back(static_cast<char>((i * 37 + 11) & 0xff));
    test::TempFile f("sha-" + std::to_string(length), bytes);
    const std::string expected = sha256sum_of(f.path());
    EXPECT_EQ(sha256_hex(bytes), expected) << length << " bytes";
    EXPECT_EQ(sha256_file_hex(f.path()), expected) << length << " bytes";
  }
}

TEST(Sha256, HashesAConfigFileAsSha256sumDoes) {
  EXPECT_EQ(sha256_file_hex("config/sim.yaml"), sha256sum_of("config/sim.yaml"));
}

TEST(Sha256, AnUnreadableFileIsAnErrorNamingIt) {
  try {
    sha256_file_hex("/nonexistent/jointd.yaml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/jointd.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jointd
