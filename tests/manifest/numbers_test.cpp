// Numbers at the manifest's edge: finite-only reals, integer bounds as integers, the
// settings schema as the one source of [run] and [algorithm], derived-quantity checks,
// refusals at the key a factory names, and the batch's memory estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "manifest/resolve.hpp"
#include "pois/algorithms/pois_settings.hpp"
#include "pois/params.hpp"
#include "pois/settings.hpp"
#include "run/batch_budget.hpp"

using namespace pois;

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
}

TEST(FiniteReals, AnOpenRangeRefusesInfUnlessTheSchemaAllowsIt) {
  ParamSchema s = ParamSchema()
                      .real("open", 1.0, "no bound")
                      .greater_than(0.0)
                      .real("limit", 1.0, "inf means no limit")
                      .greater_than(0.0)
                      .allow_infinite()
                      .real_list("list", {1.0}, "elements");
  EXPECT_EQ(s.find("open")->check(ParamValue(inf)), "must be finite, got inf");
  EXPECT_EQ(s.find("open")->check(ParamValue(-inf)), "must be finite, got -inf");
  EXPECT_EQ(s.find("open")->check(ParamValue(1e308)), "");
  EXPECT_EQ(s.find("limit")->check(ParamValue(inf)), "");
  EXPECT_NE(s.find("limit")->check(ParamValue(-inf)), "");  // still below the range
  EXPECT_EQ(s.find("list")->check(ParamValue(std::vector<double>{1.0, inf})),
            "element 1 must be finite, got inf");
  EXPECT_EQ(s.find("open")->check(ParamValue(std::nan(""))), "must be a number, got nan");
}

TEST(FiniteReals, IntegerBoundsAndValuesReadAsIntegers) {
  ParamSchema s = ParamSchema().integer("episodes", 100, "n").range(1, 1e7);
  EXPECT_EQ(s.find("episodes")->range_text(), "in [1, 10000000]");
  EXPECT_EQ(s.find("episodes")->check(ParamValue(std::int64_t{9223372036854775807})),
            "must be in [1, 10000000], got 9223372036854775807");
}

TEST(ParamErrors, NameTheirParameterThroughText) {
  const ParamError e("alpha", "must not be 1");
  EXPECT_STREQ(e.what(), "parameter 'alpha': must not be 1");
  const auto parsed = ParamError::parse(e.what());
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->first, "alpha");
  EXPECT_EQ(parsed->second, "must not be 1");
  EXPECT_FALSE(ParamError::parse("renyi: alpha must be > 0"));
  EXPECT_FALSE(ParamError::parse("parameter '': x"));
}

namespace {
struct Sample {
  std::int64_t count = 3;
  int small = 2;
  std::uint64_t seed = 7;
  double rate = 0.5;
  bool on = true;
  std::string name = "x";
  enum class Mode { a, b } mode = Mode::b;
};

SettingsSchema<Sample> sample_schema() {
  SettingsSchema<Sample> s;
  s.integer("count", &Sample::count, "count")
      .range(1, 10)
      .integer("small", &Sample::small, "an int field")
      .at_least(0)
      .integer("seed", &Sample::seed, "unsigned")
      .real("rate", &Sample::rate, "rate")
      .greater_than(0)
      .check([](const Sample& v) { return v.rate > 0.9 ? std::string("too fast") : std::string(); })
      .boolean("on", &Sample::on, "flag")
      .results_neutral()
      .string("name", &Sample::name, "name")
      .choice("mode", &Sample::mode, {{"a", Sample::Mode::a}, {"b", Sample::Mode::b}}, "mode");
  return s;
}
}  // namespace

TEST(SettingsSchema, OneDeclarationGivesDefaultsReadingWritingAndTheNeutralList) {
  const auto s = sample_schema();
  const ParamSchema& p = s.params();
  ASSERT_EQ(p.specs().size(), 7u);
  EXPECT_EQ(std::get<std::int64_t>(*p.find("count")->default_value), 3);
  EXPECT_EQ(std::get<std::string>(*p.find("mode")->default_value), "b");
  // A field narrower than the manifest's integers is bounded by its type.
  EXPECT_EQ(*p.find("small")->max, static_cast<double>(std::numeric_limits<int>::max()));
  EXPECT_NE(p.find("small")->check(ParamValue(std::int64_t{1} << 31)), "");
  EXPECT_EQ(*p.find("seed")->min, 0.0);

  Params values = Params::defaults(p);
  values.set("count", std::int64_t{9});
  values.set("mode", std::string("a"));
  values.set("name", std::string("y"));
  const Sample read = s.read(values);
  EXPECT_EQ(read.count, 9);
  EXPECT_EQ(read.mode, Sample::Mode::a);
  EXPECT_EQ(read.name, "y");
  EXPECT_EQ(read.small, 2);
  const auto written = s.values(read);
  ASSERT_EQ(written.size(), 7u);
  EXPECT_EQ(written[0].first, "count");
  EXPECT_EQ(std::get<std::int64_t>(written[0].second), 9);
  EXPECT_EQ(std::get<std::string>(written[6].second), "a");
  EXPECT_EQ(s.neutral_fields(), std::vector<std::string>{"on"});

  values.set("rate", 0.95);
  try {
    s.read(values);
    FAIL() << "check did not refuse";
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "parameter 'rate': too fast");
  }
}

TEST(SettingsSchema, RunSettingsComeFromTheirSchema) {
  const auto& s = run_settings_schema();
  EXPECT_EQ(&s.params(), &run_schema());
  EXPECT_EQ(s.neutral_fields(),
            (std::vector<std::string>{"iterations", "threads", "lanes", "checkpoint_every", "output",
                                      "save_batches", "collapse_warning"}));
  const RunSettings d = s.read(Params::defaults(run_schema()));
  const RunSettings plain;
  EXPECT_EQ(d.seed, plain.seed);
  EXPECT_EQ(d.episodes, plain.episodes);
  EXPECT_EQ(d.lanes, plain.lanes);
  EXPECT_EQ(*run_schema().find("threads")->max, 1024.0);
}

TEST(SettingsSchema, PoisSettingsRefuseADeltaWhosePenaltyWeightOverflows) {
  const ParamSchema schema = pois_schema(p_pois_defaults(), false);
  Params p = Params::defaults(schema);
  p.set("delta", 1e-320);
  EXPECT_EQ(schema.find("delta")->check(p.values().at("delta")), "");  // in (0, 1)
  EXPECT_THROW(read_pois_settings(p, p_pois_defaults()), ParamError);
  p.set("delta", 1e-300);
  EXPECT_EQ(read_pois_settings(p, p_pois_defaults()).delta, 1e-300);
  p.set("bound", std::string("std-ess"));
  p.set("max_offline_iterations", std::int64_t{7});
  const PoisSettings s = read_pois_settings(p, p_pois_defaults());
  EXPECT_EQ(s.bound, BoundKind::std_ess);
  EXPECT_EQ(s.max_offline_iterations, 7);
  EXPECT_EQ(s.estimator, estimators::Estimator::self_normalized);  // P-POIS default kept
  EXPECT_NE(schema.find("max_offline_iterations")->check(ParamValue(std::int64_t{4294967296})), "");
}

TEST(BatchBudget, EstimatesWithoutOverflowAndScalesWithTheBatch) {
  BatchShape s;
  s.episodes = 100;
  s.horizon = 500;
  s.observation_dim = 4;
  s.action_dim = 1;
  s.parameters = 6;
  s.record_steps = true;
  const double small = estimate_batch_bytes(s);
  EXPECT_GT(small, 8.0 * 100 * 500 * 5);  // at least observations and actions
  EXPECT_LT(small, 1e9);
  s.episodes = 10'000'000;
  s.horizon = 100'000'000;
  const double huge = estimate_batch_bytes(s);
  EXPECT_TRUE(std::isfinite(huge));
  EXPECT_GT(huge, 1e16);
  s.record_steps = false;  // parameter-based: the horizon costs nothing
  EXPECT_LT(estimate_batch_bytes(s), huge / 1000);
  EXPECT_GT(memory_limit_bytes(), 0.0);
}
