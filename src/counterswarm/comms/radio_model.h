// Radio models: which directed links i -> j deliver a message this round.
//
// A radio model answers, once per control round, from the agents' positions and a seeded
// Rng, which messages get through. It is split in two stages:
//
//   1. The channel: an independent decision per directed pair from the distance alone
//      (full, disk, friis_*, pister_hack, log_distance, k_nearest's "everyone"). Random
//      channels take their randomness from a counter-based hash of (round key, i, j)
//      (link_draw.h), so draws are re-sampled every round, links may be asymmetric, and
//      the same pair gets the same draw however the pairs are enumerated. With
//      `symmetric`, i -> j and j -> i share one draw.
//   2. Per-receiver selection: k_nearest keeps the k closest senders; a bandwidth cap B
//      keeps at most B delivered messages per receiver (nearest first, or a random B).
//
// Models with a finite range (disk, friis_*, pister_hack, clipped log_distance, or any
// model with max_range_m) enumerate pairs through a spatial hash with cells of that range
// (the distance at which the PDR reaches 0) once the swarm has spatial_hash_min_agents
// agents, so a round over N = 2500 agents costs O(N * neighbours), not O(N^2) draws; the
// result is identical to the O(N^2) enumeration by construction (tested).
//
// RadioModel is const and shareable between threads; every per-round buffer lives in the
// caller's LinkSet (Model vs Data, DESIGN.md §3). Latency is state and lives in LinkDelay
// (link_delay.h); RadioChannel bundles a model, a delay line and the buffers for callers
// that just want "positions in, delivered links out".
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "counterswarm/comms/link_set.h"
#include "counterswarm/comms/radio_config.h"
#include "counterswarm/common/rng.h"

namespace counterswarm::comms {

/// How Links() enumerates candidate pairs.
enum class LinkPath {
  kAuto,        // spatial hash for finite range and N >= spatial_hash_min_agents
  kBruteForce,  // all N (N - 1) ordered pairs
  kSpatialHash  // spatial hash (finite-range models only; else falls back to brute force)
};

/// A radio model (see the essay above). Build one with MakeRadioModel().
class RadioModel {
 public:
  explicit RadioModel(const RadioConfig& config);
  virtual ~RadioModel() = default;

  const RadioConfig& config() const { return config_; }

  /// Analytic probability that the channel delivers one message over `d_m` metres (before
  /// k-nearest / bandwidth selection; including max_range_m).
  double DeliveryProbability(double d_m) const;

  /// Distance beyond which nothing is ever delivered, m (+inf when unbounded).
  double range_m() const { return range_m_; }

  /// The links of one round: draws one round key from `rng`, then decides every pair.
  void Links(std::span<const Vec2> p, Rng& rng, LinkSet* out,
             LinkPath path = LinkPath::kAuto) const {
    LinksWithKey(p, rng.NextU64(), out, path);
  }
  /// The same with an explicit round key (two calls with the same key give the same set).
  void LinksWithKey(std::span<const Vec2> p, uint64_t round_key, LinkSet* out,
                    LinkPath path = LinkPath::kAuto) const;

  /// The senders whose messages `receiver` gets under `round_key`, from the positions as
  /// they are now (for sequential updates, where agents act one after another). Ascending
  /// indices in `senders`; O(N) distance checks. Equals LinksWithKey(p, key).senders(j).
  void Incoming(std::span<const Vec2> p, int receiver, uint64_t round_key,
                LinkScratch* scratch, std::vector<int32_t>* senders) const;

 protected:
  /// Channel probability at distance d (no range cap); the analytic PDR.
  virtual double ChannelProbability(double d_m) const = 0;
  /// Channel decision for one link at squared distance `d2` (m^2) with 64 random bits.
  virtual bool ChannelDelivers(double d2, uint64_t bits) const = 0;
  /// Whether ChannelDelivers uses its bits (deterministic channels skip hashing).
  virtual bool random_channel() const { return true; }
  /// Range of the channel alone, m (+inf when unbounded).
  virtual double channel_range_m() const = 0;
  /// k of k-nearest selection (0 = none).
  virtual int select_nearest() const { return 0; }

  void Finish();  // called by subclass constructors once channel_range_m() is valid

 private:
  // Decides the candidates of one receiver (any order) into scratch->delivered, then
  // applies selection; appends ascending senders to `out_senders`.
  template <class ForEachCandidate>
  void DecideReceiver(std::span<const Vec2> p, int j, uint64_t key, LinkScratch* s,
                      ForEachCandidate&& each, std::vector<int32_t>* out_senders) const;

  RadioConfig config_;
  double range_m_ = std::numeric_limits<double>::infinity();
  double range2_ = std::numeric_limits<double>::infinity();
};

/// Builds the model named by config.model (validates the config first; throws Error on an
/// unknown name or bad parameters).
std::unique_ptr<RadioModel> MakeRadioModel(const RadioConfig& config);

/// Models + latency + buffers: call Step() once per control round.
class RadioChannel {
 public:
  explicit RadioChannel(const RadioConfig& config);
  /// Decides this round's links from the positions now and returns the links delivered this
  /// round: those decided `latency_rounds` rounds ago (none during the first L rounds).
  /// A delivered message carries what the sender sent `latency()` rounds ago.
  const class LinkSet& Step(std::span<const Vec2> p, Rng& rng);
  /// Forgets messages in flight (new episode).
  void Reset();
  int latency() const { return model_->config().latency_rounds; }
  const RadioModel& model() const { return *model_; }

 private:
  std::unique_ptr<RadioModel> model_;
  LinkSet decided_;
  std::vector<LinkSet> ring_;  // (latency + 1) sets decided in the last rounds
  int64_t round_ = 0;
  LinkSet empty_;
};

}  // namespace counterswarm::comms
