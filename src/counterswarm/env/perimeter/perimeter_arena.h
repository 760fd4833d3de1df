// The N-vs-N perimeter-defense arena: one 2D world with D defenders and A attackers.
//
// Env card (defaults in perimeter_config.h; docs/perimeter.md has the full card)
// -----------------------------------------------------------------------------
// World: 2D plane, metres, region centre at the origin. Defenders spawn uniformly in a disc
//   of radius c·sqrt(D) around the origin, attackers in a disc of radius c·sqrt(A) around a
//   centre at EffectiveSpawnDistance() along the attackers' bearing.
// Tick (in this order):
//   1. every defender moves by displacement = max_speed·dt · a / max(1, |a|), a = its action
//      (a non-finite action component makes the whole action zero and is counted);
//   2. every live attacker moves by its strategy, always at max speed (never overshooting
//      the origin);
//   3. interdiction: all (defender, live attacker) pairs within interdiction_radius_m are
//      taken closest first (ties: lower defender index, then lower attacker index); a pair
//      eliminates its attacker if neither the attacker nor the defender was used this tick
//      (one attacker per defender per tick; a contested attacker goes to its closest
//      defender). The responsible defender gets rewards.interdiction;
//   4. every defender gets rewards.tick;
//   5. loss: a live attacker with |p| <= region_radius_m → every defender gets rewards.loss,
//      terminated; else win: no live attacker → every defender gets rewards.win,
//      terminated; else truncated when tick == max_ticks.
// Observation of defender i (float32, buffers D × ..., row i for defender i):
//   self  [self_dim = 2]: own position relative to the region centre / scale_m.
//   mates [max_mates × 2]: teammate positions relative to i (or absolute, relative to the
//         centre, with observation.absolute) / scale_m; mate_mask [max_mates] 1 = present.
//         Without sensing limits slot s holds teammate j = s (s < i) or s + 1 (s >= i), i.e.
//         teammates in index order skipping i; with a sensing radius / max_mates, the
//         nearest first (ties by index). Padding slots are all zero.
//   foes  [max_foes × 3]: attacker position relative to i (or absolute) / scale_m, then an
//         alive flag (1 live, 0 dead); foe_mask [max_foes] 1 = live and sensed. Without
//         sensing limits slot j is attacker j; a dead attacker's slot is (0, 0, 0), mask 0.
//         With a sensing radius / max_foes only live attackers are listed, nearest first.
//   Concatenated at 10 v 10: 2 + 9·2 + 10·3 = 50 numbers.
//   Radio (observation.radio_mates): M holds only teammates heard this round (one radio
//   round per tick, comms::RadioChannel, seeded from the reset Rng), at the position their
//   message carried (latency L → the sender's position L ticks ago); same slot rules as
//   above, with distances measured to those positions. observation.mate_memory: M holds the
//   last received position of every teammate heard so far this episode, mate_dim = 3
//   (x, y, age_s / age_scale_s).
// Action of defender i: float32 × 2, desired displacement in units of max_speed·dt.
// Defenders never die; every defender acts every tick.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "counterswarm/comms/radio_model.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/common/uniform_grid.h"
#include "counterswarm/env/perimeter/perimeter_config.h"

namespace counterswarm::env::perimeter {

/// Shapes of one defender's observation and action (per-env buffers are D × these).
struct PerimeterSpec {
  int num_defenders = 0;
  int num_attackers = 0;
  int self_dim = 2;
  int max_mates = 0;  // teammate slots (D − 1 unless limited by observation.max_mates)
  int mate_dim = 2;
  int max_foes = 0;   // attacker slots (A unless limited by observation.max_foes)
  int foe_dim = 3;
  int action_dim = 2;

  /// Numbers in one defender's flattened observation (what concatenation consumes):
  /// self_dim + max_mates·mate_dim + max_foes·foe_dim (masks not counted).
  int flat_obs_dim() const { return self_dim + max_mates * mate_dim + max_foes * foe_dim; }
};

/// Validates `config` and derives the shapes.
PerimeterSpec MakeSpec(const PerimeterConfig& config);

/// Where one arena writes its observation: each span holds D rows (see the env card).
/// WriteObservation refuses a view whose sizes do not match the spec (Error naming it).
struct PerimeterObsView {
  std::span<float> self;       // (D × self_dim)
  std::span<float> mates;      // (D × max_mates × mate_dim)
  std::span<float> mate_mask;  // (D × max_mates)
  std::span<float> foes;       // (D × max_foes × foe_dim)
  std::span<float> foe_mask;   // (D × max_foes)
};

/// Throws Error naming the field when `view` does not fit `spec` (sizes differ).
void CheckObsView(const PerimeterSpec& spec, const PerimeterObsView& view);

/// Optional per-round teammate links (the plug-in point for external radio models): when
/// given, defender i's teammate set M holds only teammates j with heard[i·D + j] != 0 (its
/// message from j arrived this round). Sensing limits still apply on top. The arena's own
/// radio (observation.radio_mates + [radio]) is applied first; both filters combine.
struct TeammateLinks {
  const uint8_t* heard = nullptr;  // (D × D) row = receiver, column = sender; diagonal ignored
};

/// One interdiction of this tick.
struct Interdiction {
  int defender = 0;
  int attacker = 0;
};

/// What one tick did.
struct StepResult {
  bool terminated = false;  // win or loss
  bool truncated = false;   // time limit
  bool win = false;
  bool loss = false;
  int interdictions = 0;    // this tick
};

/// One arena, struct-of-arrays state. Not thread-safe (scratch buffers); use one per thread.
/// Allocates only in the constructor (and, rarely, when a tick has more interdiction
/// candidate pairs than ever before).
class PerimeterArena {
 public:
  /// Validates `config` (throws Error on bad values).
  explicit PerimeterArena(const PerimeterConfig& config);

  const PerimeterConfig& config() const { return config_; }
  const PerimeterSpec& spec() const { return spec_; }
  AttackerStrategy strategy() const { return strategy_; }
  int num_defenders() const { return spec_.num_defenders; }
  int num_attackers() const { return spec_.num_attackers; }

  /// Starts a new episode: spawns both sides, draws per-episode randomness from `rng`.
  void Reset(Rng& rng);
  /// Advances one tick with `actions` (D × 2; another size throws Error). Calling Step after
  /// the episode ended is an error (CS_DEMAND); call Reset.
  StepResult Step(std::span<const float> actions);
  /// Writes every defender's observation of the current state (scratch buffers only: the
  /// simulated state does not change). Throws Error when `out` does not fit the spec.
  void WriteObservation(const PerimeterObsView& out, const TeammateLinks* links = nullptr) const;

  // --- state (SoA; positions relative to the region centre, m) ---
  std::span<const float> defender_x() const { return def_x_; }
  std::span<const float> defender_y() const { return def_y_; }
  std::span<const float> attacker_x() const { return att_x_; }
  std::span<const float> attacker_y() const { return att_y_; }
  /// Attacker velocity it will fly (straight/spread) or flew last tick (swerve), m/s.
  std::span<const float> attacker_vx() const { return att_vx_; }
  std::span<const float> attacker_vy() const { return att_vy_; }
  std::span<const uint8_t> attacker_alive() const { return att_alive_; }
  int num_alive_attackers() const { return num_alive_; }
  /// Ticks taken in this episode.
  int tick() const { return tick_; }
  double time_s() const { return tick_ * config_.dt_s; }
  /// Whether the episode has ended (Step would be an error).
  bool done() const { return done_; }
  /// Outcome of the last tick (all false before the first).
  const StepResult& last_result() const { return last_; }
  /// Per-defender reward of the last tick (D).
  std::span<const float> rewards() const { return reward_; }
  /// Interdictions of the last tick.
  std::span<const Interdiction> interdictions() const {
    return {interdictions_.data(), static_cast<size_t>(last_.interdictions)};
  }
  /// Sum of all defenders' rewards in this episode, and interdictions so far.
  double episode_team_reward() const { return episode_team_reward_; }
  int episode_interdictions() const { return episode_interdictions_; }
  /// Attackers' spawn centre of this episode (x, y), m.
  float attacker_spawn_x() const { return att_spawn_x_; }
  float attacker_spawn_y() const { return att_spawn_y_; }
  /// Actions with a NaN/Inf component since construction (each treated as zero).
  int64_t sanitized_actions() const { return sanitized_actions_; }
  /// Hash of the full state (bit patterns of positions, alive flags, tick).
  uint64_t StateHash() const;
  /// With observation.radio_mates: whether defender `receiver` got `sender`'s message this
  /// round (false without a radio).
  bool Heard(int receiver, int sender) const {
    return radio_ && heard_[static_cast<size_t>(receiver) * spec_.num_defenders + sender] != 0;
  }
  /// Messages delivered between defenders over the episode so far (radio only).
  int64_t episode_messages() const { return episode_messages_; }

  // --- scripted set-up for tests and tools (keeps the episode running) ---
  void SetDefender(int i, float x, float y);
  void SetAttacker(int j, float x, float y, bool alive = true);

 private:
  void MoveAttackers();
  void UpdateAttackerVelocities();
  void ResolveInterdictions(StepResult* result);
  void RadioRound();
  void WriteRadioMates(int i, const PerimeterObsView& out, const uint8_t* row) const;

  PerimeterConfig config_;
  PerimeterSpec spec_;
  AttackerStrategy strategy_ = AttackerStrategy::kStraight;
  bool limited_sensing_ = false;

  std::vector<float> def_x_, def_y_;
  std::vector<float> att_x_, att_y_, att_vx_, att_vy_;
  std::vector<float> att_wp_x_, att_wp_y_;  // spread: waypoint per attacker
  std::vector<uint8_t> att_wp_reached_;     // spread: waypoint passed
  std::vector<uint8_t> att_alive_;
  std::vector<float> reward_;
  int num_alive_ = 0;
  int tick_ = 0;
  bool done_ = true;
  StepResult last_;
  double episode_team_reward_ = 0.0;
  int episode_interdictions_ = 0;
  float att_spawn_x_ = 0.f, att_spawn_y_ = 0.f;
  int64_t sanitized_actions_ = 0;

  // scratch
  struct Candidate {
    float d2;
    int defender;
    int attacker;
  };
  std::vector<Candidate> candidates_;
  std::vector<Interdiction> interdictions_;
  std::vector<uint8_t> def_used_;
  UniformGrid2<float> def_grid_;  // defenders, cell = interaction radius (interdiction / swerve)
  // Observation scratch (mutable: WriteObservation is const and changes only these).
  mutable UniformGrid2<float> sense_def_;  // defenders, cell = sensing radius
  mutable UniformGrid2<float> sense_att_;  // live attackers, cell = sensing radius
  // radio (observation.radio_mates)
  std::unique_ptr<comms::RadioChannel> radio_;
  Rng radio_rng_;
  std::vector<comms::Vec2> radio_pos_;        // (D) positions handed to the radio
  std::vector<float> hist_x_, hist_y_;        // ((L + 1) × D) positions of the last ticks
  std::vector<uint8_t> heard_;                // (D × D) receiver-major, this round
  std::vector<float> known_x_, known_y_;      // (D × D) last received position, m
  std::vector<int> known_tick_;               // (D × D) tick it was sent (−1 = never)
  int64_t episode_messages_ = 0;
  mutable std::vector<uint64_t> near_key_;  // (max(D, A)) sort keys: distance² bits << 32 | index
};

}  // namespace counterswarm::env::perimeter
