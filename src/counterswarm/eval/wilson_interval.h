// The Wilson score interval of a binomial proportion (Wilson 1927): what a win rate from a
// finite number of episodes supports. Unlike the normal approximation it stays inside
// [0, 1] and is honest at 0 % and 100 % (20 wins of 20 episodes: [0.84, 1.00]).
#pragma once

#include <utility>

namespace counterswarm::eval {

/// (low, high) of the interval for `successes` of `trials` at z (1.96 = 95 %).
/// trials = 0 gives (0, 1): nothing is known.
std::pair<double, double> WilsonInterval(double successes, double trials, double z = 1.96);

}  // namespace counterswarm::eval
