#include "config/yaml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string error_of(const std::string& yaml, const std::function<void(YamlMap&)>& read) {
  test::TempFile f("reader.yaml", yaml);
  return test::config_error_of([&] {
    YamlMap m = load_yaml_file(f.path());
    read(m);
    m.finish();
  });
}

TEST(Range, DescribesItself) {
  EXPECT_EQ(Range::positive().describe(), "a finite number > 0");
  EXPECT_EQ(Range::non_negative().describe(), "a finite number >= 0");
  EXPECT_EQ((Range{0.0, 1.0, false, true}).describe(), "a finite number in [0, 1)");
  EXPECT_FALSE(Range::any().contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(Range::any().contains(std::numeric_limits<double>::infinity()));
}

TEST(YamlMap, AnUnknownKeyCloseToAKnownOneGetsDidYouMean) {
  auto read = [](YamlMap& m) {
    m.number_or("max_consecutive", 1, Range::any());
    m.number_or("window_ticks", 1, Range::any());
  };
  EXPECT_THAT(error_of("max_consecutiv: 3\n", read),
              HasSubstr("max_consecutiv: unknown key 'max_consecutiv'; allowed: max_consecutive, window_ticks; "
                        "did you mean 'max_consecutive'?"));
  EXPECT_THAT(error_of("windwo_ticks: 3\n", read), HasSubstr("did you mean 'window_ticks'?"));  // 2 edits
  // Far from every key, or a short key that any other short key is "close" to: no guess.
  EXPECT_THAT(error_of("colour: red\n", read), Not(HasSubstr("did you mean")));
  EXPECT_THAT(error_of("w: 2\n", [](YamlMap& m) { m.number_or("v", 1, Range::any()); }),
              Not(HasSubstr("did you mean")));
}

TEST(YamlMap, AMisspelledRequiredKeyIsNamedAtItsOwnLineWithDidYouMean) {
  auto read = [](YamlMap& m) {
    m.number_or("hold_s", 0, Range::any());
    m.number("control_period_s", Range::positive());
  };
  // Not "missing required key" at the map's start: the typo, at its line, with the guess.
  EXPECT_THAT(error_of("hold_s: 1\ncontrol_perod_s: 0.001\n", read),
              HasSubstr(":2:1: control_perod_s: unknown key 'control_perod_s'; did you mean 'control_period_s'? (a "
                        "required key, not given)"));
  // A key without its unit suffix is a typo of the key with it.
  EXPECT_THAT(error_of("target: 1\n", [](YamlMap& m) { m.number("target_rad", Range::any()); }),
              HasSubstr(":1:1: target: unknown key 'target'; did you mean 'target_rad'?"));
  // Nothing close: still the missing key; a key the map reads itself is no typo of another.
  EXPECT_THAT(error_of("colour: red\n", read), HasSubstr(":1:1: (top level): missing required key 'control_period_s'"));
  EXPECT_THAT(error_of("joint: a\n",
                       [](YamlMap& m) {
                         m.string_or("joint", "");
                         m.list("joints");
                       }),
              HasSubstr("missing required key 'joints'"));
}

TEST(YamlMap, AnUnknownKeyWithoutItsUnitSuffixGetsDidYouMean) {
  auto read = [](YamlMap& m) { m.number_or("duration_s", 1, Range::any()); };
  EXPECT_THAT(error_of("duration: 3\n", read), HasSubstr("unknown key 'duration'; allowed: duration_s; did you mean "
                                                         "'duration_s'?"));
  // Not any longer name: one '_' word more only.
  EXPECT_THAT(error_of("dur: 3\n", read), Not(HasSubstr("did you mean")));
}

TEST(YamlMap, ATabIsNamedAtItsLineNotAsTheStructureErrorItCauses) {
  // yaml-cpp says "illegal block entry" at the dash, after the tab.
  const std::string e = error_of("a:\n  b: 1\n  c:\n\t- 1\n", [](YamlMap&) {});
  EXPECT_THAT(e, HasSubstr("reader.yaml:4:1: (top level): not valid YAML: a tab; allowed: spaces"));
  // A tab in a comment is no mistake: a syntax error after it is reported as it is.
  EXPECT_THAT(error_of("# a\tcomment\na: [1, 2\n", [](YamlMap&) {}), Not(HasSubstr("a tab")));
}

TEST(EditDistance, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(edit_distance("overrun", "overrun"), 0u);
  EXPECT_EQ(edit_distance("overun", "overrun"), 1u);
  EXPECT_EQ(edit_distance("controler", "controller"), 1u);
  EXPECT_EQ(edit_distance("hold_z", "hold_s"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
}

TEST(YamlMap, ReadsTypedValues) {
  test::TempFile f("ok.yaml", "a: 1.5\nb: 7\nc: hello\nd: {e: true}\n");
  YamlMap m = load_yaml_file(f.path());
  EXPECT_DOUBLE_EQ(m.number("a", Range::positive()), 1.5);
  EXPECT_EQ(m.integer("b", 0, 10), 7);
  EXPECT_EQ(m.string("c"), "hello");
  YamlMap d = m.map("d");
  EXPECT_TRUE(d.boolean_or("e", false));
  EXPECT_DOUBLE_EQ(m.number_or("absent", 2.0, Range::any()), 2.0);
  EXPECT_NO_THROW(m.finish());
}

TEST(YamlMap, ErrorsNameFileLineColumnKeyValueAndWhatIsAllowed) {
  const std::string e = error_of("x: 1\nperiod_s: -3\n", [](YamlMap& m) {
    m.number("x", Range::any());
    m.number("period_s", Range::positive());
  });
  EXPECT_THAT(e, HasSubstr("reader.yaml:2:11: period_s: value '-3' is out of range; allowed: a finite number > 0"));
}

TEST(YamlMap, RejectsEachClassOfBadValue) {
  auto number = [](YamlMap& m) { m.number("v", Range::positive()); };
  EXPECT_THAT(error_of("v: .nan\n", number), HasSubstr(":1:4: v: value '.nan' is out of range"));
  EXPECT_THAT(error_of("v: .inf\n", number), HasSubstr("v: value '.inf' is out of range"));
  EXPECT_THAT(error_of("v: fast\n", number), HasSubstr(":1:4: v: expected a number, got 'fast'"));
  EXPECT_THAT(error_of("v: [1, 2]\n", number), HasSubstr("v: expected a number, got a list"));
  EXPECT_THAT(error_of("w: 1\n", number), HasSubstr(":1:1: (top level): missing required key 'v'"));
  EXPECT_THAT(error_of("v: 1\nw: 2\n", number), HasSubstr(":2:1: w: unknown key 'w'"));
  EXPECT_THAT(error_of("v: 1\nv: 2\n", number), HasSubstr(":2:1: v: duplicate key"));
  EXPECT_THAT(error_of("v: 2.5\n", [](YamlMap& m) { m.integer("v", 0, 5); }),
              HasSubstr("v: expected an integer, got '2.5'; allowed: an integer in [0, 5]"));
  EXPECT_THAT(error_of("v: pid\n",
                       [](YamlMap& m) {
                         m.choice("v", {"feedback", "combined"});
                       }),
              HasSubstr("v: value 'pid' is not allowed; allowed: one of feedback, combined"));
}

TEST(YamlMap, AChoiceCloseToAnAllowedOneGetsDidYouMean) {
  auto read = [](YamlMap& m) { m.choice("v", {"left", "right"}); };
  EXPECT_THAT(error_of("v: lef\n", read), HasSubstr("v: value 'lef' is not allowed; allowed: one of left, right; did "
                                                    "you mean 'left'?"));
  EXPECT_THAT(error_of("v: up\n", read), Not(HasSubstr("did you mean")));
}

enum class Colour { red, green };
constexpr std::array<NamedValue<Colour>, 2> kColours{{{"red", Colour::red}, {"green", Colour::green}}};

TEST(EnumChoice, ReadsTheTablesValueOrTheFallback) {
  Colour got = Colour::red;
  EXPECT_EQ(error_of("v: green\n", [&](YamlMap& m) { got = enum_choice(m, "v", kColours); }), "(no error)");
  EXPECT_EQ(got, Colour::green);
  EXPECT_EQ(error_of("w: 1\n",
                     [&](YamlMap& m) {
                       got = enum_choice_or(m, "v", Colour::red, kColours);
                       m.integer("w", 0, 1);
                     }),
            "(no error)");
  EXPECT_EQ(got, Colour::red);
  EXPECT_THAT(error_of("v: blue\n", [&](YamlMap& m) { enum_choice(m, "v", kColours); }),
              HasSubstr(":1:4: v: value 'blue' is not allowed; allowed: one of red, green"));
  EXPECT_THAT(error_of("w: 1\n", [&](YamlMap& m) { enum_choice(m, "v", kColours); }),
              HasSubstr("missing required key 'v'"));
}

TEST(YamlMap, SyntaxErrorsAndMissingFilesAreConfigErrors) {
  EXPECT_THAT(error_of("a: [1, 2\n", [](YamlMap&) {}), HasSubstr("not valid YAML"));
  EXPECT_THAT(error_of("- 1\n- 2\n", [](YamlMap&) {}), HasSubstr("expected a mapping of keys, got a list"));
  EXPECT_THROW(load_yaml_file("/nonexistent/jointd.yaml"), ConfigError);
}

TEST(YamlMap, NestedPathsAreSpelledOut) {
  const std::string e = error_of("joints:\n  - model: {inertia_kgm2: 0}\n", [](YamlMap& m) {
    YamlMap j = m.list("joints").map(0);
    j.map("model").number("inertia_kgm2", Range::positive());
  });
  EXPECT_THAT(e, HasSubstr(":2:27: joints[0].model.inertia_kgm2: value '0' is out of range"));
}

}  // namespace
}  // namespace jointd
