#include "config/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace stride::config {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("stride_config_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

TEST(Config, TypedGettersCheckRanges) {
  auto c = Config::from_string("a: {x: 1.5, n: 3, flag: true, mode: p1, v: [1, 2]}", "t.yaml");
  const auto a = c.section("a");
  EXPECT_DOUBLE_EQ(a.number("x", 0, 2), 1.5);
  EXPECT_EQ(a.integer("n", 0, 5), 3);
  EXPECT_TRUE(a.boolean("flag"));
  EXPECT_EQ(a.choice("mode", {"p1", "p2"}), "p1");
  EXPECT_EQ(a.numbers("v", 2, 0, 5), (std::vector<double>{1, 2}));
  EXPECT_NO_THROW(c.check_all_used());
}

TEST(Config, OutOfRangeNamesFileKeyAndRange) {
  auto c = Config::from_string("a: {x: 7}", "t.yaml");
  const auto msg = error_of([&] { c.section("a").number("x", 0, 2); });
  EXPECT_THAT(msg, HasSubstr("t.yaml"));
  EXPECT_THAT(msg, HasSubstr("a.x"));
  EXPECT_THAT(msg, HasSubstr("[0, 2]"));
}

TEST(Config, MissingAndWrongType) {
  auto c = Config::from_string("a: {x: hello}", "t.yaml");
  EXPECT_THAT(error_of([&] { c.section("a").number("y", 0, 1); }), HasSubstr("a.y: missing"));
  EXPECT_THAT(error_of([&] { c.section("a").number("x", 0, 1); }), HasSubstr("got 'hello'"));
  EXPECT_THAT(error_of([&] {
                c.section("a").choice("x", {"p1", "p2"});
              }),
              HasSubstr("one of: p1, p2"));
  EXPECT_THAT(error_of([&] { c.section("b"); }), HasSubstr("b: missing section"));
}

TEST(Config, UnusedKeyIsRejectedWithSuggestion) {
  auto c = Config::from_string("a: {speed_mps: 1, sped_mps: 2}", "t.yaml");
  c.section("a").number("speed_mps", 0, 5);
  const auto msg = error_of([&] { c.check_all_used(); });
  EXPECT_THAT(msg, HasSubstr("t.yaml: a.sped_mps: unknown key"));
  EXPECT_THAT(msg, HasSubstr("did you mean a.speed_mps"));
}

TEST(Config, SetReplacesValueAndRejectsUnknownPaths) {
  auto c = Config::from_string("a: {b: {c: 1.0}}", "t.yaml");
  c.set("a.b.c", "2.5");
  EXPECT_DOUBLE_EQ(c.section("a.b").number("c", 0, 5), 2.5);
  EXPECT_EQ(c.source_of("a.b.c"), "--set");
  EXPECT_THAT(error_of([&] { c.set("a.b.d", "1"); }), HasSubstr("a.b.d: unknown key"));
  EXPECT_THAT(error_of([&] { c.set("a.b.cc", "1"); }), HasSubstr("did you mean a.b.c"));
  EXPECT_THAT(error_of([&] { c.set("a.b", "1"); }), HasSubstr("is a section"));
  // A bad value set on the command line is reported against --set.
  c.set("a.b.c", "fast");
  EXPECT_THAT(error_of([&] { c.section("a.b").number("c", 0, 5); }), HasSubstr("--set: a.b.c"));
}

TEST(Config, IncludesResolveRelativeAndOverridesMerge) {
  TempDir dir;
  dir.write("robot/r.yaml", "mass: 3.0\nleg: {len: 0.2, width: 0.01}\n");
  const auto scenario =
      dir.write("scenarios/s.yaml", "robot: {include: ../robot/r.yaml, leg: {len: 0.3}}\n");
  auto c = Config::load_file(scenario);
  const auto r = c.section("robot");
  EXPECT_DOUBLE_EQ(r.number("mass", 0, 10), 3.0);
  EXPECT_DOUBLE_EQ(r.child("leg").number("len", 0, 1), 0.3);
  EXPECT_DOUBLE_EQ(r.child("leg").number("width", 0, 1), 0.01);
  EXPECT_THAT(c.source_of("robot.mass"), HasSubstr("r.yaml"));
  EXPECT_THAT(c.source_of("robot.leg.len"), HasSubstr("s.yaml"));
  // The dump is standalone: it reloads to the same values without the include.
  auto again = Config::from_string(c.to_yaml(), "config.yaml");
  EXPECT_DOUBLE_EQ(again.section("robot.leg").number("len", 0, 1), 0.3);
  EXPECT_FALSE(again.has("robot.include"));
}

TEST(Config, MissingFileAndBadYaml) {
  EXPECT_THAT(error_of([] { Config::load_file("/nonexistent/x.yaml"); }),
              HasSubstr("/nonexistent/x.yaml: cannot open file"));
  TempDir dir;
  const auto bad = dir.write("bad.yaml", "a: [1, 2\n");
  EXPECT_THAT(error_of([&] { Config::load_file(bad); }), HasSubstr("invalid YAML"));
  const auto inc = dir.write("inc.yaml", "robot: {include: nothere.yaml}\n");
  EXPECT_THAT(error_of([&] { Config::load_file(inc); }), HasSubstr("robot.include"));
  EXPECT_THAT(error_of([&] { Config::load_file(inc); }), HasSubstr("nothere.yaml: no such file"));
}

}  // namespace
}  // namespace stride::config

namespace stride::config {
namespace {

TEST(Config, ListsOfSectionsAreAddressableAndChecked) {
  auto c = Config::from_string(
      "d: {items: [{type: step, f: 3.0}, {type: pulse, f: 1.0}], none: []}", "t.yaml");
  const auto items = c.section("d").list("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].path(), "d.items.0");
  EXPECT_EQ(items[1].choice("type", {"step", "pulse"}), "pulse");
  c.set("d.items.0.f", "5");
  EXPECT_DOUBLE_EQ(c.section("d").list("items")[0].number("f", 0, 10), 5.0);
  EXPECT_TRUE(c.section("d").list("none").empty());
  // items.0.type was not read: a typo'd or forgotten key in a list entry is still caught.
  try {
    c.section("d").list("items")[1].number("f", 0, 10);
    c.check_all_used();
    FAIL() << "expected an unknown-key error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("d.items.0.type: unknown key"));
  }
  EXPECT_THROW(c.set("d.items.5.f", "1"), ConfigError);
  EXPECT_THAT(error_of([&] { c.section("d").list("items")[0].number("f", 0, 1); }),
              HasSubstr("--set: d.items.0.f"));
}

// `--set key=[...]` replaces a list of sections whole, and its entries are then read like a
// file's: range-checked, checked for unknown keys, their errors naming the option.
TEST(Config, SetReplacesAListOfSectionsWhole) {
  auto c =
      Config::from_string("d: {items: [{type: step, f: 3.0}, {type: pulse, f: 1.0}]}", "t.yaml");
  c.set("d.items", "[{type: ramp, f: 4.0}]", "--set");
  auto items = c.section("d").list("items");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].choice("type", {"step", "ramp"}), "ramp");
  EXPECT_DOUBLE_EQ(items[0].number("f", 0, 10), 4.0);
  EXPECT_NO_THROW(c.check_all_used());
  EXPECT_EQ(c.source_of("d.items.0.f"), "--set");
  // Its entries stay addressable one key at a time, and the dump holds the new list.
  c.set("d.items.0.f", "5");
  EXPECT_DOUBLE_EQ(c.section("d").list("items")[0].number("f", 0, 10), 5.0);
  auto again = Config::from_string(c.to_yaml(), "config.yaml");
  EXPECT_DOUBLE_EQ(again.section("d").list("items")[0].number("f", 0, 10), 5.0);
  EXPECT_EQ(again.section("d").list("items").size(), 1u);

  // An empty list becomes a list of sections the same way (the shipped `disturbances: []`).
  auto e = Config::from_string("d: {items: []}", "t.yaml");
  e.set("d.items", "[{type: step, f: 1.0}, {type: pulse, f: 2.0}]", "--push x");
  for (const auto& item : e.section("d").list("items")) {
    item.choice("type", {"step", "pulse"});
    item.number("f", 0, 10);
  }
  EXPECT_NO_THROW(e.check_all_used());
}

TEST(Config, SetListEntriesAreCheckedAsIfInTheFile) {
  auto c = Config::from_string("d: {items: []}", "t.yaml");
  c.set("d.items", "[{type: step, f: 3.0, ff: 1}]");
  EXPECT_EQ(error_of([&] {
              for (const auto& item : c.section("d").list("items")) {
                item.string("type");
                item.number("f", 0, 10);
              }
              c.check_all_used();
            }),
            "--set: d.items.0.ff: unknown key (did you mean d.items.0.f?)");
  c.set("d.items", "[{type: step, f: 30}]");
  EXPECT_EQ(error_of([&] { c.section("d").list("items")[0].number("f", 0, 10); }),
            "--set: d.items.0.f: 30 out of range, must be a number in [0, 10]");
  // An empty entry is named against the option too, not against the file the list was in.
  c.set("d.items", "[{}]");
  EXPECT_EQ(error_of([&] { c.section("d").list("items")[0].number("f", 0, 10); }),
            "--set: d.items.0.f: missing (expected a number in [0, 10])");
  c.set("d.items", "[3]");
  EXPECT_EQ(error_of([&] { c.section("d").list("items"); }),
            "--set: d.items.0: must be a section (a map)");
}

// An entry past the end of a list cannot be set key by key: the message says how many there are
// and that the whole list is what can be given.
TEST(Config, SetPastTheEndOfAListSaysHowLongItIs) {
  auto c = Config::from_string("d: {items: [], two: [{f: 1}, {f: 2}]}", "t.yaml");
  EXPECT_EQ(error_of([&] { c.set("d.items.0.f", "4"); }),
            "--set: d.items.0.f: unknown key (d.items has 0 items: give the whole list, "
            "d.items=[{...}, ...])");
  EXPECT_THAT(error_of([&] { c.set("d.two.2.f", "4"); }), HasSubstr("(d.two has 2 items"));
  EXPECT_NO_THROW(c.set("d.two.1.f", "4"));
}

// A whole list of sections from the command line (`--set sim.faults=[{...}]`) is read and checked
// key by key, as one from a file.
TEST(Config, ListOfSectionsSetAsAWholeIsCheckedKeyByKey) {
  auto c = Config::from_string("d: {none: []}", "t.yaml");
  c.set("d.none", "[{type: step, f: 3.0}, {type: pulse, g: 1.0}]");
  const auto items = c.section("d").list("none");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].choice("type", {"step", "pulse"}), "step");
  EXPECT_DOUBLE_EQ(items[0].number("f", 0, 10), 3.0);
  EXPECT_EQ(items[1].choice("type", {"step", "pulse"}), "pulse");
  EXPECT_EQ(c.source_of("d.none.1.g"), "--set");
  EXPECT_THAT(error_of([&] { c.check_all_used(); }), HasSubstr("--set: d.none.1.g: unknown key"));
  items[1].number("g", 0, 10);
  EXPECT_NO_THROW(c.check_all_used());
}

}  // namespace
}  // namespace stride::config
