#include "counterswarm/comms/radio_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace counterswarm::comms {

namespace {

std::string KnownModels() {
  std::string s;
  for (auto n : kRadioModelNames) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

bool Finite(double x) { return std::isfinite(x); }

std::string Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

std::string FormatNumber(double x) { return fmt::format("{}", x); }

}  // namespace

void RadioConfig::Validate() const {
  const bool known = std::find(std::begin(kRadioModelNames), std::end(kRadioModelNames),
                               model) != std::end(kRadioModelNames);
  ThrowUnless(known, "radio.model: unknown radio model '{}'; expected one of: {}", model,
              KnownModels());
  ThrowUnless(Finite(range_m) && range_m > 0, "radio.range_m must be a finite number > 0 m, got {}",
              range_m);
  ThrowUnless(Finite(tx_power_dbm), "radio.tx_power_dbm must be finite, got {}", tx_power_dbm);
  ThrowUnless(Finite(pister_max_loss_db) && pister_max_loss_db >= 0,
              "radio.pister_max_loss_db must be >= 0 dB, got {}", pister_max_loss_db);
  ThrowUnless(k >= 1, "radio.k must be >= 1 (neighbours heard by k_nearest), got {}", k);
  ThrowUnless(Finite(pl_d0_db), "radio.pl_d0_db must be finite, got {}", pl_d0_db);
  ThrowUnless(Finite(d0_m) && d0_m > 0, "radio.d0_m must be > 0 m, got {}", d0_m);
  ThrowUnless(Finite(path_loss_exponent) && path_loss_exponent > 0,
              "radio.path_loss_exponent must be > 0, got {}", path_loss_exponent);
  ThrowUnless(Finite(shadowing_sigma_db) && shadowing_sigma_db >= 0,
              "radio.shadowing_sigma_db must be >= 0 dB, got {}", shadowing_sigma_db);
  ThrowUnless(Finite(shadowing_clip_sigma) && shadowing_clip_sigma > 0,
              "radio.shadowing_clip_sigma must be > 0, got {}", shadowing_clip_sigma);
  ThrowUnless(Finite(threshold_dbm), "radio.threshold_dbm must be finite, got {}", threshold_dbm);
  ThrowUnless(Finite(max_range_m) && max_range_m >= 0,
              "radio.max_range_m must be >= 0 m (0 = no limit), got {}", max_range_m);
  ThrowUnless(latency_rounds >= 0 && latency_rounds <= 1000,
              "radio.latency_rounds must be in [0, 1000] rounds, got {}", latency_rounds);
  ThrowUnless(bandwidth >= 0, "radio.bandwidth must be >= 0 messages/round (0 = unlimited), got {}",
              bandwidth);
  ThrowUnless(bandwidth_order == "nearest" || bandwidth_order == "random",
              "radio.bandwidth_order must be \"nearest\" or \"random\", got \"{}\"",
              bandwidth_order);
  ThrowUnless(spatial_hash_min_agents >= 2, "radio.spatial_hash_min_agents must be >= 2, got {}",
              spatial_hash_min_agents);
}

RadioConfig ParseRadioSpec(std::string_view spec_in, const RadioConfig& base) {
  const std::string spec = Trim(spec_in);
  ThrowUnless(!spec.empty(), "empty radio model spec; expected one of: {}", KnownModels());
  RadioConfig c = base;
  const auto colon = spec.find(':');
  c.model = spec.substr(0, colon);
  const bool known = std::find(std::begin(kRadioModelNames), std::end(kRadioModelNames),
                               c.model) != std::end(kRadioModelNames);
  ThrowUnless(known, "unknown radio model '{}' in spec '{}'; expected one of: {}", c.model, spec,
              KnownModels());
  if (colon != std::string::npos) {
    const std::string arg = spec.substr(colon + 1);
    double value = 0;
    const auto* first = arg.data();
    const auto* last = arg.data() + arg.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    ThrowUnless(ec == std::errc() && ptr == last && !arg.empty(),
                "radio spec '{}': '{}' is not a number", spec, arg);
    if (c.model == "disk") {
      ThrowUnless(value > 0, "radio spec '{}': disk range must be > 0 m, got {}", spec, value);
      c.range_m = value;
    } else if (c.model == "k_nearest") {
      ThrowUnless(value >= 1 && value == std::floor(value) && value < 1e9,
                  "radio spec '{}': k must be a whole number >= 1, got {}", spec, arg);
      c.k = static_cast<int>(value);
    } else if (c.model == "log_distance") {
      c.path_loss_exponent = value;
    } else {
      throw Error(fmt::format("radio spec '{}': model '{}' takes no ':' parameter (only disk:R, "
                              "k_nearest:K, log_distance:N do)",
                              spec, c.model));
    }
  }
  c.Validate();
  return c;
}

std::vector<RadioConfig> ParseRadioSpecList(std::string_view specs, const RadioConfig& base) {
  std::vector<RadioConfig> out;
  size_t start = 0;
  while (start <= specs.size()) {
    const size_t comma = specs.find(',', start);
    const size_t end = comma == std::string_view::npos ? specs.size() : comma;
    out.push_back(ParseRadioSpec(specs.substr(start, end - start), base));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string RadioLabel(const RadioConfig& c) {
  if (c.model == "disk") return "disk:" + FormatNumber(c.range_m);
  if (c.model == "k_nearest") return "k_nearest:" + std::to_string(c.k);
  if (c.model == "log_distance") return "log_distance:" + FormatNumber(c.path_loss_exponent);
  return c.model;
}

}  // namespace counterswarm::comms
