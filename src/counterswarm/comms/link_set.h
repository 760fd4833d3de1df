// LinkSet: the directed links delivered in one round, stored by receiver (CSR).
//
// Link i -> j means "j received i's message this round". senders(j) lists every i whose
// message j received, in increasing index order. Buffers are reused from round to round:
// after the first few rounds of a run no call allocates.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "counterswarm/common/uniform_grid.h"

namespace counterswarm::comms {

/// A 2-D position in the plane of the radio, m (x east, y north).
using Vec2 = Eigen::Vector2d;

/// Per-receiver candidate buffer and neighbour-grid storage reused across rounds.
struct LinkScratch {
  std::vector<std::pair<double, int32_t>> delivered;  // (squared distance m^2, sender)
  UniformGrid2<double> grid;                           // finite-range neighbour search
  std::vector<int32_t> receiver_senders;               // one receiver's senders
};

/// Directed links of one round, grouped by receiver.
class LinkSet {
 public:
  /// Empties the set for `num_agents` receivers (keeps capacity).
  void Clear(int num_agents) {
    num_agents_ = num_agents;
    offsets_.assign(1, 0);
    offsets_.reserve(num_agents + 1);
    senders_.clear();
  }
  /// Appends the senders of the next receiver (receivers are added in order 0, 1, ...).
  void AddReceiver(std::span<const int32_t> senders) {
    senders_.insert(senders_.end(), senders.begin(), senders.end());
    offsets_.push_back(static_cast<int64_t>(senders_.size()));
  }
  /// Fills every receiver that has not been added yet with no senders.
  void FinishEmpty() {
    while (static_cast<int>(offsets_.size()) < num_agents_ + 1) offsets_.push_back(offsets_.back());
  }

  /// Number of agents (receivers) the set covers.
  int num_agents() const { return num_agents_; }
  /// Senders whose messages `receiver` got this round, ascending.
  std::span<const int32_t> senders(int receiver) const {
    return {senders_.data() + offsets_[receiver], senders_.data() + offsets_[receiver + 1]};
  }
  /// Number of messages `receiver` got.
  int in_degree(int receiver) const {
    return static_cast<int>(offsets_[receiver + 1] - offsets_[receiver]);
  }
  /// Total delivered directed links.
  int64_t num_links() const { return static_cast<int64_t>(senders_.size()); }
  /// True iff i -> j is in the set (binary search).
  bool Has(int sender, int receiver) const;
  /// Copies another set into this one, reusing capacity.
  void CopyFrom(const LinkSet& other) {
    num_agents_ = other.num_agents_;
    offsets_.assign(other.offsets_.begin(), other.offsets_.end());
    senders_.assign(other.senders_.begin(), other.senders_.end());
  }
  bool operator==(const LinkSet& o) const {
    return num_agents_ == o.num_agents_ && offsets_ == o.offsets_ && senders_ == o.senders_;
  }

  /// Buffers the radio models reuse while building this set.
  LinkScratch scratch;

 private:
  int num_agents_ = 0;
  std::vector<int64_t> offsets_{0};  // (num_agents + 1)
  std::vector<int32_t> senders_;     // (num_links)
};

inline bool LinkSet::Has(int sender, int receiver) const {
  const auto s = senders(receiver);
  auto it = std::lower_bound(s.begin(), s.end(), sender);
  return it != s.end() && *it == sender;
}

}  // namespace counterswarm::comms
