// The round-robin tournament of `counterswarm dogfight eval` (docs/dogfight.md,
// "Evaluation"): every ordered pair (A, B) of players plays `episodes_per_pair` seeded
// episodes with A as the trainee (agent 0) and B as the trainer (agent 1), half of them with
// the spawn cubes swapped, in one fixed arena (the env config with `generation`'s table
// row). From A's seat an episode is
//   a win   cases 1 (B crashed) and 5 (A interdicted B),
//   a loss  cases 2 (A crashed) and 6 (B interdicted A),
//   a draw  cases 3 (time-out), 4 (separation) and 7 (both on one tick)
// — the training rules give draws to the trainer; the tournament does not, and it plays
// both seats. The thesis's number, "generation n's win rate against an equal mix of all
// past generations", is measured with the TRAINING rules (draws = losses, n in the
// trainee's seat) and reported separately (vs_past_win_rate).
//
// Elo: a Bradley–Terry fit of every game (win 1, draw ½, loss 0) on the 400-point
// logistic scale, anchored so that the random actor (or, without one, the mean) is 0;
// 95 % intervals from 200 bootstrap resamples of each pair's episodes.
//
// Behaviour metrics per player (over its games in either seat): share of its interdictions
// made from behind (the victim's heading points away from the attacker: cos < 0), mean
// separation at interdictions, mean episode length, and the evasive range: the mean
// separation at the onsets of evasion. The player evades while it is inside the opponent's
// aim (its horizontal bearing from the opponent within the cone's half-angle, at any range)
// and moves away from the opponent (its own velocity along the line of sight above 1 m/s);
// an onset is an env step that starts such a spell. The thesis saw evasion start at
// ≈ 15 m, the cone's reach.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "counterswarm/env/dogfight/dogfight_config.h"
#include "counterswarm/rl/league/player.h"

namespace counterswarm::rl::league {

struct TournamentOptions {
  int episodes_per_pair = 20;  // per ordered pair; even (half with swapped spawn cubes)
  uint64_t seed = 1;
  int generation = 1;          // the arena's table row (dogfight eval: the last trained)
  int bootstrap = 200;         // Elo resamples
};

struct TournamentResult {
  std::vector<std::string> players;
  // [a][b]: a in the trainee seat against b (episodes_per_pair each; a == b not played).
  std::vector<std::vector<int64_t>> wins, losses, draws;
  std::vector<std::vector<std::array<int64_t, 7>>> cases;  // termination cases 1..7
  std::vector<double> elo, elo_low, elo_high;
  // Per player: the mean game score against the field over both seats (win 1, draw ½).
  std::vector<double> score;
  // Per player: the training-rule win rate in the trainee seat against an equal mix of the
  // players listed in `past[i]` (NaN when empty).
  std::vector<double> vs_past_win_rate;
  std::vector<std::vector<int>> past;
  std::vector<double> kills_from_behind, kill_separation_m, episode_length;
  std::vector<double> evasive_range_m;  // NaN when the player never evaded
  std::vector<int64_t> kills, evasions;
  nlohmann::json ToJson() const;
  /// One row per ordered pair: a,b,episodes,wins,losses,draws,case_1..case_7.
  std::string PairsCsv() const;
  /// One row per player: name,elo,elo_low,elo_high,score,vs_past_win_rate,kills,...,
  /// evasions,evasive_range_m.
  std::string PlayersCsv() const;
};

/// Plays the tournament. `past[i]` lists the players whose equal mix player i's
/// vs_past_win_rate is measured against (for generation n: random and generations < n).
/// Throws Error for an odd or non-positive episodes_per_pair or fewer than 2 players.
TournamentResult RunTournament(std::vector<Player*> players, std::vector<std::vector<int>> past,
                               const env::dogfight::DogfightConfig& env,
                               const TournamentOptions& options);

/// The league's succession, each generation in its OWN arena (its table row), which the
/// one-arena tournament cannot show: a generation trained with 3 health points is judged
/// there in the last generation's arena (7). Per trainee of generation n ≥ 2:
///  - head to head against each trainee of generation n−1, both seats, tournament rules;
///  - the thesis's number measured where the thesis measured it (its training curves):
///    the training-rule win rate in the trainee seat against an equal mix of `past[i]`.
struct SuccessionRow {
  std::string player, predecessor;
  int generation = 0;                       // the arena's table row (= the player's)
  int64_t episodes = 0;                     // per seat against the predecessor
  int64_t wins = 0, losses = 0, draws = 0;  // over both seats, tournament rules
  int64_t interdictions = 0;                // episodes of cases 5-7, both seats
  double score = 0;                         // (wins + draws / 2) / (2 · episodes)
  double vs_predecessor_win_rate = 0;       // trainee seat, training rules
  double vs_past_win_rate = 0;              // trainee seat, training rules, mix of past[i]
};
struct SuccessionResult {
  std::vector<SuccessionRow> rows;
  /// One row per (player, predecessor): player,predecessor,generation,episodes,wins,losses,
  /// draws,interdictions,score,vs_predecessor_win_rate,vs_past_win_rate.
  std::string Csv() const;
  nlohmann::json ToJson() const;
};

/// Plays the succession matches. `generation[i]` is player i's generation (0 for the random
/// actor and the scripted pilot, which are never a row), `past[i]` as for RunTournament;
/// options.generation is ignored (each row plays in its player's arena).
SuccessionResult RunSuccession(std::vector<Player*> players, const std::vector<int>& generation,
                               const std::vector<std::vector<int>>& past,
                               const env::dogfight::DogfightConfig& env,
                               const TournamentOptions& options);

/// The outcome of one seeded match of `episodes` episodes (trainee a vs trainer b) and the
/// interdiction geometry, for RunTournament and `dogfight play`.
struct MatchStats {
  int64_t wins = 0, losses = 0, draws = 0;  // from the trainee's seat (tournament rules)
  std::array<int64_t, 7> cases{};
  int64_t trainee_kills = 0, trainee_kills_behind = 0, trainer_kills = 0, trainer_kills_behind = 0;
  double trainee_kill_separation = 0, trainer_kill_separation = 0;  // sums, m
  int64_t ticks = 0;                                                // summed episode lengths
  int64_t trainee_evasions = 0, trainer_evasions = 0;               // onsets of evasion
  double trainee_evasion_range = 0, trainer_evasion_range = 0;      // sums of separation, m
};
MatchStats PlayMatch(Player& a, Player& b, const env::dogfight::DogfightConfig& env,
                     int episodes, uint64_t seed);

}  // namespace counterswarm::rl::league
