// Which past generation plays the trainer (the frozen opponent) in each episode of a
// generation's training (thesis §2.3): at generation n the trainer is generation g drawn
// from the window [⌊δ·(n−1)⌋, n−1] (generation 0 = the uniform random actor, δ ∈ [0, 1]):
//   uniform  every generation of the window equally often (the thesis);
//   pfsp     prioritised fictitious self-play (AlphaStar's f_hard with p = 1): generation g
//            with weight (its wins against the trainee + 1) / (its games + 2), so the
//            opponents that still beat the trainee are met more often.
// Beyond the thesis, `latest_share` s: with probability s the trainer is generation n−1,
// otherwise it is drawn by the rule above (s = 0: the thesis; s = 1: δ = 1). Meeting only
// the predecessor gives a generation that beats it but cycles; the uniform past is stable
// but gives no step (bench/results/dogfight-league-ego/README.md); s mixes the two.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "counterswarm/common/rng.h"

namespace counterswarm::rl::league {

enum class Sampling { kUniform, kPfsp };
/// "uniform" | "pfsp"; throws Error naming the choices.
Sampling ParseSampling(const std::string& name);

class OpponentSampler {
 public:
  /// For the trainee of generation `generation` (>= 1). Throws Error for δ or
  /// latest_share outside [0, 1].
  OpponentSampler(int generation, double delta, Sampling sampling, double latest_share = 0);

  int first() const { return first_; }  // ⌊δ·(n−1)⌋
  int last() const { return last_; }    // n − 1
  /// A generation of the window.
  int Draw(Rng& rng) const;
  /// Records an episode against generation g (trainer_won: the opponent won it).
  void Record(int g, bool trainer_won);
  /// The probability Draw gives generation g.
  double Probability(int g) const;

 private:
  // The window rule alone, without the latest share.
  double WindowProbability(int g) const;

  int first_, last_;
  Sampling sampling_;
  double latest_share_;
  std::vector<int64_t> games_, wins_;  // per generation of the window
};

}  // namespace counterswarm::rl::league
