#include "counterswarm/comms/radio_config.h"

#include <gtest/gtest.h>

#include "counterswarm/common/config.h"
#include "support/error_of.h"

namespace counterswarm::comms {
namespace {

using testing::ErrorOf;

TEST(RadioConfig, DefaultsValidate) { EXPECT_NO_THROW(RadioConfig{}.Validate()); }

TEST(RadioConfig, LoadsFromToml) {
  const auto c = config::FromString<RadioConfig>(
      "model = \"disk\"\nrange_m = 3.5\nsymmetric = true\nbandwidth = 4\n"
      "bandwidth_order = \"random\"\nlatency_rounds = 2\n");
  EXPECT_EQ(c.model, "disk");
  EXPECT_DOUBLE_EQ(c.range_m, 3.5);
  EXPECT_TRUE(c.symmetric);
  EXPECT_EQ(c.bandwidth, 4);
  EXPECT_EQ(c.bandwidth_order, "random");
  EXPECT_EQ(c.latency_rounds, 2);
  // Round trip through the resolved TOML.
  const auto again = config::FromString<RadioConfig>(config::ToTomlString(c));
  EXPECT_EQ(again.range_m, c.range_m);
  EXPECT_EQ(again.bandwidth_order, c.bandwidth_order);
}

TEST(RadioConfig, BadInputGivesClearErrors) {
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("model = \"carrier_pigeon\""); })
                .find("unknown radio model 'carrier_pigeon'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("model = \"disk\"\nrange_m = -3"); })
                .find("radio.range_m must be a finite number > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("max_range_m = -1"); }).find("max_range_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("k = 0"); }).find("radio.k"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("bandwidth = -2"); }).find("bandwidth"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("bandwidth_order = \"loudest\""); })
                .find("nearest"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("latency_rounds = -1"); }).find("latency"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("shadowing_sigma_db = -1"); })
                .find("shadowing_sigma_db"),
            std::string::npos);
  // Unknown keys are rejected by the strict loader.
  EXPECT_NE(ErrorOf([] { config::FromString<RadioConfig>("rnage_m = 3"); }).find("rnage_m"),
            std::string::npos);
}

TEST(RadioSpec, ParsesShortForms) {
  EXPECT_EQ(ParseRadioSpec("full").model, "full");
  const auto d = ParseRadioSpec("disk:3");
  EXPECT_EQ(d.model, "disk");
  EXPECT_DOUBLE_EQ(d.range_m, 3.0);
  EXPECT_EQ(ParseRadioSpec(" k_nearest:5 ").k, 5);
  EXPECT_DOUBLE_EQ(ParseRadioSpec("log_distance:2.5").path_loss_exponent, 2.5);
  EXPECT_EQ(RadioLabel(ParseRadioSpec("disk:2.5")), "disk:2.5");
  EXPECT_EQ(RadioLabel(ParseRadioSpec("pister_hack")), "pister_hack");
  const auto list = ParseRadioSpecList("full,disk:3,disk:10,disk:20,friis_lower,pister_hack");
  ASSERT_EQ(list.size(), 6u);
  EXPECT_EQ(RadioLabel(list[3]), "disk:20");
  EXPECT_EQ(list[5].model, "pister_hack");
}

TEST(RadioSpec, BadSpecsGiveClearErrors) {
  EXPECT_NE(ErrorOf([] { ParseRadioSpec("wifi"); }).find("unknown radio model 'wifi'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseRadioSpec("disk:-3"); }).find("must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseRadioSpec("disk:abc"); }).find("not a number"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseRadioSpec("k_nearest:2.5"); }).find("whole number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseRadioSpec("full:3"); }).find("takes no ':' parameter"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseRadioSpecList("full,,disk:3"); }).find("empty radio model spec"),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::comms
