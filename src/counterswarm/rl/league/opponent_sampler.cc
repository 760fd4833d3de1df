#include "counterswarm/rl/league/opponent_sampler.h"

#include <cmath>

#include "counterswarm/common/check.h"

namespace counterswarm::rl::league {

Sampling ParseSampling(const std::string& name) {
  if (name == "uniform") return Sampling::kUniform;
  if (name == "pfsp") return Sampling::kPfsp;
  throw Error("league.opponent_sampling must be \"uniform\" or \"pfsp\", got \"" + name + "\"");
}

OpponentSampler::OpponentSampler(int generation, double delta, Sampling sampling,
                                 double latest_share)
    : sampling_(sampling), latest_share_(latest_share) {
  ThrowUnless(generation >= 1, "the trainee's generation must be >= 1, got {}", generation);
  ThrowUnless(delta >= 0 && delta <= 1, "league.delta must be in [0, 1], got {}", delta);
  ThrowUnless(latest_share >= 0 && latest_share <= 1,
              "league.latest_share must be in [0, 1], got {}", latest_share);
  last_ = generation - 1;
  first_ = static_cast<int>(std::floor(delta * static_cast<double>(generation - 1)));
  games_.assign(last_ - first_ + 1, 0);
  wins_.assign(last_ - first_ + 1, 0);
}

double OpponentSampler::Probability(int g) const {
  return latest_share_ * (g == last_ ? 1.0 : 0.0) + (1 - latest_share_) * WindowProbability(g);
}

double OpponentSampler::WindowProbability(int g) const {
  if (g < first_ || g > last_) return 0.0;
  if (sampling_ == Sampling::kUniform) return 1.0 / static_cast<double>(last_ - first_ + 1);
  double total = 0, mine = 0;
  for (int k = first_; k <= last_; ++k) {
    const double w = (wins_[k - first_] + 1.0) / (games_[k - first_] + 2.0);
    total += w;
    if (k == g) mine = w;
  }
  return mine / total;
}

int OpponentSampler::Draw(Rng& rng) const {
  // No draw for s = 0, nor when the window is generation n−1 alone (generation 1, δ = 1),
  // where the share changes nothing: such generations keep the random stream of s = 0.
  if (latest_share_ > 0 && first_ < last_ && rng.Uniform() < latest_share_) return last_;
  const int span = last_ - first_ + 1;
  if (sampling_ == Sampling::kUniform || span == 1) {
    return first_ + static_cast<int>(rng.UniformInt(static_cast<uint64_t>(span)));
  }
  double u = rng.Uniform();
  for (int g = first_; g < last_; ++g) {
    u -= WindowProbability(g);
    if (u < 0) return g;
  }
  return last_;
}

void OpponentSampler::Record(int g, bool trainer_won) {
  if (g < first_ || g > last_) return;
  ++games_[g - first_];
  if (trainer_won) ++wins_[g - first_];
}

}  // namespace counterswarm::rl::league
