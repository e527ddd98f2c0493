// The typed value tree plugin and planner options are given as: scalars keep
// their text and type, maps their order; YAML converts both ways.
#include <gtest/gtest.h>

#include "taws/core/Value.h"
#include "taws/core/Yaml.h"

namespace taws {
namespace {

TEST(Value, ScalarsMadeInCodeKeepTheirTypeAndAShortestText) {
  EXPECT_EQ(Value(0.1).text(), "0.1");
  EXPECT_EQ(Value(0.1).type(), Value::Type::real);
  EXPECT_EQ(Value(42).text(), "42");
  EXPECT_EQ(Value(std::uint64_t(18446744073709551615ULL)).text(), "18446744073709551615");
  EXPECT_EQ(Value(true).text(), "true");
  EXPECT_EQ(Value("12").type(), Value::Type::text);  // text stays text even when it reads as a number
  EXPECT_TRUE(Value().is_null());
}

TEST(Value, PlainScalarsAreTypedByTheirText) {
  EXPECT_EQ(Value::plain("12").type(), Value::Type::integer);
  EXPECT_EQ(Value::plain("-3").type(), Value::Type::integer);
  EXPECT_EQ(Value::plain("1.5").type(), Value::Type::real);
  EXPECT_EQ(Value::plain("1e3").type(), Value::Type::real);
  EXPECT_EQ(Value::plain("true").type(), Value::Type::boolean);
  EXPECT_EQ(Value::plain("inf").type(), Value::Type::text);
  EXPECT_EQ(Value::plain("door_1").type(), Value::Type::text);
}

TEST(Value, MapsKeepTheirOrderAndSetReplaces) {
  Value m;
  m.set("b", 1);
  m.set("a", 2);
  m.set("b", 3);
  ASSERT_TRUE(m.is_map());
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.entries()[0].first, "b");
  EXPECT_EQ(m.find("b")->text(), "3");
  EXPECT_EQ(m.find("c"), nullptr);
  Value l;
  l.push_back(1.5);
  l.push_back("x");
  EXPECT_TRUE(l.is_list());
  EXPECT_EQ(l[1].text(), "x");
  EXPECT_EQ(describe(l), "a list");
  EXPECT_EQ(describe(m), "a mapping");
  EXPECT_EQ(describe(Value("q")), "'q'");
  EXPECT_EQ(describe(Value()), "nothing");
}

TEST(Value, YamlConvertsBothWaysAndQuotedScalarsAreText) {
  const Value v = value_from_yaml(YAML::Load("{a: 1, b: '1', c: [1.5, x], d: ~, e: {f: true}}"));
  ASSERT_TRUE(v.is_map());
  EXPECT_EQ(v.find("a")->type(), Value::Type::integer);
  EXPECT_EQ(v.find("b")->type(), Value::Type::text);
  EXPECT_EQ(v.find("b")->text(), "1");
  EXPECT_EQ((*v.find("c"))[0].type(), Value::Type::real);
  EXPECT_TRUE(v.find("d")->is_null());
  EXPECT_EQ(v.find("e")->find("f")->type(), Value::Type::boolean);
  const Value back = value_from_yaml(YAML::Load(YAML::Dump(value_to_yaml(v))));
  EXPECT_EQ(back.find("c")->size(), 2u);
  EXPECT_EQ(back.find("e")->find("f")->text(), "true");
}

TEST(Value, ARepeatedYamlKeyKeepsItsFirstValue) {
  const Value v = value_from_yaml(YAML::Load("{a: 1, a: 2}"));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v.find("a")->text(), "1");
}

}  // namespace
}  // namespace taws
