#include "counterswarm/env/formation/formation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace counterswarm::env::formation {

void FormationConfig::Validate() const {
  ThrowUnless(agents >= 2, "formation.agents must be >= 2 (a line needs two agents), got {}",
              agents);
  ThrowUnless(agents <= 1000000, "formation.agents must be <= 1000000, got {}", agents);
  ThrowUnless(std::isfinite(density) && density > 0,
              "formation.density must be > 0 agents per unit^2, got {}", density);
  ThrowUnless(update_order == "sequential" || update_order == "synchronous",
              "formation.update_order must be \"sequential\" or \"synchronous\", got \"{}\"",
              update_order);
  ThrowUnless(fit == "ols" || fit == "tls", "formation.fit must be \"ols\" or \"tls\", got \"{}\"",
              fit);
  ThrowUnless(std::isfinite(max_step) && max_step > 0, "formation.max_step must be > 0, got {}",
              max_step);
  ThrowUnless(std::isfinite(deadband_min) && deadband_min >= 0,
              "formation.deadband_min must be >= 0, got {}", deadband_min);
  ThrowUnless(std::isfinite(deadband_max) && deadband_max >= deadband_min,
              "formation.deadband_max must be >= deadband_min ({}), got {}", deadband_min,
              deadband_max);
  ThrowUnless(std::isfinite(moved_threshold) && moved_threshold >= 0,
              "formation.moved_threshold must be >= 0, got {}", moved_threshold);
  ThrowUnless(max_rounds >= 1, "formation.max_rounds must be >= 1, got {}", max_rounds);
  radio.Validate();
}

FormationSim::FormationSim(const FormationConfig& config, uint64_t seed)
    : config_(config), radio_rng_(seed, 1) {
  config_.Validate();
  fit_ = config_.fit == "tls" ? FitKind::kTls : FitKind::kOls;
  sequential_ = config_.update_order == "sequential";
  model_ = comms::MakeRadioModel(config_.radio);
  const int L = config_.radio.latency_rounds;
  if (!sequential_ || L > 0) channel_ = std::make_unique<comms::RadioChannel>(config_.radio);
  const int n = config_.agents;
  spawn_radius_ = std::sqrt(n / (config_.density * std::numbers::pi));
  Rng spawn(seed, 0);
  p_.resize(n);
  for (auto& q : p_) {
    const double r = spawn_radius_ * std::sqrt(spawn.Uniform());
    const double a = 2.0 * std::numbers::pi * spawn.Uniform();
    q = Vec2(r * std::cos(a), r * std::sin(a));
  }
  next_.resize(n);
  history_.assign(L + 1, std::vector<Vec2>(n));
  senders_.reserve(n);
}

void FormationSim::SetPositions(std::span<const Vec2> p) {
  ThrowUnless(static_cast<int>(p.size()) == config_.agents,
              "SetPositions: expected {} positions, got {}", config_.agents, p.size());
  std::copy(p.begin(), p.end(), p_.begin());
}

double FormationSim::Act(int i, std::span<const int32_t> senders, std::span<const Vec2> payload,
                         Vec2* out) {
  const Vec2 self = p_[i];
  *out = self;
  if (senders.empty()) return 0.0;
  // Sums relative to the agent's own position (small numbers, accurate fits).
  LineSums s;
  s.Add(0.0, 0.0);
  for (int32_t j : senders) s.Add(payload[j].x() - self.x(), payload[j].y() - self.y());
  Vec2 foot;
  if (!FootFromOrigin(s, fit_, &foot)) return 0.0;
  const double e = foot.norm();
  if (!(e > config_.deadband_max)) return 0.0;
  const double step = std::min(config_.max_step, e - config_.deadband_min);
  *out = self + foot * (step / e);
  return step;
}

RoundInfo FormationSim::Round() {
  RoundInfo info;
  info.round = ++round_;
  const int n = config_.agents;
  const int L = config_.radio.latency_rounds;
  const double moved_eps = config_.moved_threshold;
  auto count = [&](double step) {
    info.max_step = std::max(info.max_step, step);
    if (step > moved_eps) ++info.moved;
  };
  heard_.clear();
  heard_offsets_.clear();
  if (record_links_) heard_offsets_.push_back(0);
  auto record = [&](std::span<const int32_t> senders) {  // receivers in index order
    if (!record_links_) return;
    heard_.insert(heard_.end(), senders.begin(), senders.end());
    heard_offsets_.push_back(static_cast<int64_t>(heard_.size()));
  };
  if (sequential_ && L == 0) {
    // Agents act in index order on live positions; links drawn as each acts.
    const uint64_t key = radio_rng_.NextU64();
    for (int i = 0; i < n; ++i) {
      model_->Incoming(p_, i, key, &scratch_, &senders_);
      info.links += static_cast<int64_t>(senders_.size());
      record(senders_);
      Vec2 out;
      count(Act(i, senders_, p_, &out));
      p_[i] = out;
    }
  } else {
    // Links decided from start-of-round positions (L rounds ago with latency).
    auto& now = history_[(round_ - 1) % (L + 1)];
    std::copy(p_.begin(), p_.end(), now.begin());
    const comms::LinkSet& links = channel_->Step(now, radio_rng_);
    info.links = links.num_links();
    for (int i = 0; i < n; ++i) record(links.senders(i));
    const auto& payload = history_[(round_ - 1 + (L + 1) - L) % (L + 1)];  // round - L
    if (sequential_) {
      for (int i = 0; i < n; ++i) {
        Vec2 out;
        count(Act(i, links.senders(i), payload, &out));
        p_[i] = out;
      }
    } else {
      for (int i = 0; i < n; ++i) count(Act(i, links.senders(i), payload, &next_[i]));
      p_.swap(next_);
    }
  }
  links_total_ += info.links;
  return info;
}

FormationResult FormationSim::Run(
    const std::function<void(const FormationSim&, const RoundInfo&)>& on_round) {
  FormationResult r;
  while (round_ < config_.max_rounds) {
    const RoundInfo info = Round();
    if (on_round) on_round(*this, info);
    // With latency L nothing is heard during rounds 1..L; stillness then is no convergence.
    if (info.moved == 0 && round_ > config_.radio.latency_rounds) {
      r.converged = true;
      break;
    }
  }
  r.rounds = round_;
  const GlobalResiduals g = ComputeResiduals(p_);
  r.ols_residual = g.ols_vertical;
  r.orth_residual = g.orthogonal;
  r.links = links_total_;
  r.mean_in_degree = round_ > 0 ? static_cast<double>(links_total_) / round_ / config_.agents : 0;
  return r;
}

}  // namespace counterswarm::env::formation
