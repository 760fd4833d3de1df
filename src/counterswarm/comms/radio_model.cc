#include "counterswarm/comms/radio_model.h"

#include <algorithm>
#include <cmath>

#include "counterswarm/comms/link_draw.h"
#include "counterswarm/comms/pdr.h"
#include "counterswarm/common/nearest_k.h"

namespace counterswarm::comms {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kSaltBandwidth = 1;
// 10 log10(x) = kTenLog10Of2 * log2(x): log2 is cheaper than log10 in glibc.
constexpr double kTenLog10Of2 = 3.0102999566398120;

/// Received Friis power from a squared distance: tx - 40.046 - 10 log10(d^2) - extra.
inline double FriisFromD2(double d2, double tx, double extra) {
  return tx - kFriisLoss1m_dB - kTenLog10Of2 * std::log2(std::max(d2, 1e-4)) - extra;
}

// ---------------------------------------------------------------------------------------
class FullRadio final : public RadioModel {
 public:
  explicit FullRadio(const RadioConfig& c) : RadioModel(c) { Finish(); }

 protected:
  double ChannelProbability(double) const override { return 1.0; }
  bool ChannelDelivers(double, uint64_t) const override { return true; }
  bool random_channel() const override { return false; }
  double channel_range_m() const override { return kInf; }
};

class DiskRadio final : public RadioModel {
 public:
  explicit DiskRadio(const RadioConfig& c) : RadioModel(c), r2_(c.range_m * c.range_m) {
    Finish();
  }

 protected:
  double ChannelProbability(double d) const override { return d <= config().range_m ? 1 : 0; }
  bool ChannelDelivers(double d2, uint64_t) const override { return d2 <= r2_; }
  bool random_channel() const override { return false; }
  double channel_range_m() const override { return config().range_m; }

 private:
  double r2_;
};

/// friis_upper / friis_average / friis_lower: Bernoulli(PDR(Friis(d) - extra)).
class FriisRadio final : public RadioModel {
 public:
  FriisRadio(const RadioConfig& c, double extra_db) : RadioModel(c), extra_db_(extra_db) {
    Finish();
  }

 protected:
  double ChannelProbability(double d) const override {
    return PdrFromRssi(FriisRssi_dBm(d, config().tx_power_dbm, extra_db_));
  }
  bool ChannelDelivers(double d2, uint64_t bits) const override {
    return UniformHi(bits) < PdrFromRssi(FriisFromD2(d2, config().tx_power_dbm, extra_db_));
  }
  double channel_range_m() const override {
    return FriisDistanceForRssi_m(kPdrZeroRssi_dBm, config().tx_power_dbm, extra_db_);
  }

 private:
  double extra_db_;
};

/// pister_hack: Friis minus a per-link uniform loss in [0, max], then PDR and Bernoulli.
class PisterHackRadio final : public RadioModel {
 public:
  explicit PisterHackRadio(const RadioConfig& c) : RadioModel(c) { Finish(); }

 protected:
  double ChannelProbability(double d) const override {
    // E_u[PDR(Friis(d) - u)], u ~ U(0, L): exact integral of the piecewise-linear table,
    // by Simpson's rule on each 1 dB segment (piecewise linear => exact up to rounding).
    const double L = config().pister_max_loss_db;
    const double r = FriisRssi_dBm(d, config().tx_power_dbm, 0.0);
    if (L == 0) return PdrFromRssi(r);
    // Integrate PDR(x) for x in [r - L, r]; break at the table's integer knots.
    const double lo = r - L, hi = r;
    double sum = 0, a = lo;
    while (a < hi) {
      double b = std::floor(a) + 1.0;
      if (b > hi) b = hi;
      sum += (b - a) * 0.5 * (PdrFromRssi(a) + PdrFromRssi(b));  // linear on [a, b]
      a = b;
    }
    return sum / L;
  }
  bool ChannelDelivers(double d2, uint64_t bits) const override {
    const double loss = UniformLo(bits) * config().pister_max_loss_db;
    return UniformHi(bits) < PdrFromRssi(FriisFromD2(d2, config().tx_power_dbm, loss));
  }
  double channel_range_m() const override {
    return FriisDistanceForRssi_m(kPdrZeroRssi_dBm, config().tx_power_dbm, 0.0);
  }
};

/// k_nearest: the channel delivers everything; selection keeps the k closest.
class KNearestRadio final : public RadioModel {
 public:
  explicit KNearestRadio(const RadioConfig& c) : RadioModel(c) { Finish(); }

 protected:
  double ChannelProbability(double) const override { return 1.0; }
  bool ChannelDelivers(double, uint64_t) const override { return true; }
  bool random_channel() const override { return false; }
  double channel_range_m() const override { return kInf; }
  int select_nearest() const override { return config().k; }
};

/// Log-distance path loss with log-normal shadowing (clipped) and a receiver threshold.
/// Received iff tx - PL(d0) - 10 n log10(d / d0) - X >= threshold, X ~ N(0, sigma^2)
/// clipped to [-c sigma, c sigma], i.e. with margin m(d) = mean power - threshold:
///   P = 0 if m < -c sigma;  Phi(m / sigma) if |m| <= c sigma;  1 if m > c sigma.
/// Per-link, per-round shadowing makes each delivery an independent Bernoulli(P), which is
/// what is drawn.
class LogDistanceRadio final : public RadioModel {
 public:
  explicit LogDistanceRadio(const RadioConfig& c) : RadioModel(c) { Finish(); }

 protected:
  double Margin_dB(double d2) const {
    const auto& c = config();
    const double d0_2 = c.d0_m * c.d0_m;
    return c.tx_power_dbm - c.pl_d0_db -
           0.5 * c.path_loss_exponent * kTenLog10Of2 * std::log2(std::max(d2, 1e-8) / d0_2) -
           c.threshold_dbm;
  }
  double ProbabilityFromMargin(double m) const {
    const double s = config().shadowing_sigma_db, clip = config().shadowing_clip_sigma * s;
    if (s == 0) return m >= 0 ? 1.0 : 0.0;
    if (m < -clip) return 0.0;
    if (m > clip) return 1.0;
    return 0.5 * std::erfc(-m / (s * std::sqrt(2.0)));
  }
  double ChannelProbability(double d) const override {
    return ProbabilityFromMargin(Margin_dB(d * d));
  }
  bool ChannelDelivers(double d2, uint64_t bits) const override {
    return UniformHi(bits) < ProbabilityFromMargin(Margin_dB(d2));
  }
  double channel_range_m() const override {
    // Margin = -clip sigma  <=>  10 n log10(d/d0) = tx - PL0 - thr + clip sigma.
    const auto& c = config();
    const double budget = c.tx_power_dbm - c.pl_d0_db - c.threshold_dbm +
                          c.shadowing_clip_sigma * c.shadowing_sigma_db;
    return c.d0_m * std::pow(10.0, budget / (10.0 * c.path_loss_exponent));
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------
RadioModel::RadioModel(const RadioConfig& config) : config_(config) { config_.Validate(); }

void RadioModel::Finish() {
  range_m_ = channel_range_m();
  if (config_.max_range_m > 0) range_m_ = std::min(range_m_, config_.max_range_m);
  range2_ = range_m_ * range_m_;
}

double RadioModel::DeliveryProbability(double d_m) const {
  if (d_m > range_m_) return 0.0;
  return ChannelProbability(d_m);
}

template <class ForEachCandidate>
void RadioModel::DecideReceiver(std::span<const Vec2> p, int j, uint64_t key, LinkScratch* s,
                                ForEachCandidate&& each, std::vector<int32_t>* out) const {
  auto& d = s->delivered;
  d.clear();
  const Vec2 pj = p[j];
  const bool random = random_channel();
  const bool symmetric = config_.symmetric;
  each([&](int32_t i) {
    if (i == j) return;
    const double dx = p[i].x() - pj.x(), dy = p[i].y() - pj.y();
    const double d2 = dx * dx + dy * dy;
    if (!(d2 <= range2_)) return;
    uint64_t bits = 0;
    if (random) {
      const uint32_t a = static_cast<uint32_t>(symmetric ? std::min(i, j) : i);
      const uint32_t b = static_cast<uint32_t>(symmetric ? std::max(i, j) : j);
      bits = LinkBits(key, a, b);
    }
    if (ChannelDelivers(d2, bits)) d.emplace_back(d2, i);
  });
  // Canonical order (by sender index) whatever the enumeration order was.
  auto by_index = [](const auto& x, const auto& y) { return x.second < y.second; };
  if (!std::is_sorted(d.begin(), d.end(), by_index)) std::sort(d.begin(), d.end(), by_index);
  // (squared distance, index) pairs order nearest first, ties by index (nearest_k.h).
  const auto keep_nearest = [&d](int k) {
    d.resize(SelectNearest(d.data(), static_cast<int>(d.size()), k));
  };
  bool reordered = false;
  // k-nearest selection.
  const int k = select_nearest();
  if (k > 0 && static_cast<int>(d.size()) > k) {
    keep_nearest(k);
    reordered = true;
  }
  // Bandwidth cap.
  const int B = config_.bandwidth;
  if (B > 0 && static_cast<int>(d.size()) > B) {
    if (reordered) std::sort(d.begin(), d.end(), by_index);
    if (config_.bandwidth_order == "nearest") {
      keep_nearest(B);
    } else {
      // Partial Fisher-Yates over the index-ordered list with counter-based draws.
      const int m = static_cast<int>(d.size());
      for (int t = 0; t < B; ++t) {
        const double u = UniformHi(LinkBits(key, static_cast<uint32_t>(j),
                                            static_cast<uint32_t>(t), kSaltBandwidth));
        const int r = t + std::min(static_cast<int>(u * (m - t)), m - t - 1);
        std::swap(d[t], d[r]);
      }
    }
    d.resize(B);
    reordered = true;
  }
  if (reordered) std::sort(d.begin(), d.end(), by_index);
  for (const auto& [d2, i] : d) out->push_back(i);
}

void RadioModel::LinksWithKey(std::span<const Vec2> p, uint64_t round_key, LinkSet* out,
                              LinkPath path) const {
  const int n = static_cast<int>(p.size());
  out->Clear(n);
  LinkScratch* s = &out->scratch;
  std::vector<int32_t>& senders = s->receiver_senders;
  const bool finite = std::isfinite(range_m_);
  const bool use_hash = finite && (path == LinkPath::kSpatialHash ||
                                   (path == LinkPath::kAuto && n >= config_.spatial_hash_min_agents));
  if (use_hash && range_m_ > 0 && n > 0) {
    UniformGrid2<double>& grid = s->grid;
    grid.Reserve(n, range_m_);
    grid.Build(&p[0].x(), &p[0].y(), nullptr, n, /*stride=*/2);
    for (int j = 0; j < n; ++j) {
      senders.clear();
      DecideReceiver(p, j, round_key, s,
                     [&](auto&& fn) {
                       grid.ForEachCandidate(p[j].x(), p[j].y(), range_m_,
                                             [&](int i, double, double) { fn(i); });
                     },
                     &senders);
      out->AddReceiver(senders);
    }
  } else {
    for (int j = 0; j < n; ++j) {
      senders.clear();
      DecideReceiver(p, j, round_key, s,
                     [&](auto&& fn) {
                       for (int32_t i = 0; i < n; ++i) fn(i);
                     },
                     &senders);
      out->AddReceiver(senders);
    }
  }
  out->FinishEmpty();
}

void RadioModel::Incoming(std::span<const Vec2> p, int receiver, uint64_t round_key,
                          LinkScratch* scratch, std::vector<int32_t>* senders) const {
  const int n = static_cast<int>(p.size());
  senders->clear();
  DecideReceiver(p, receiver, round_key, scratch,
                 [&](auto&& fn) {
                   for (int32_t i = 0; i < n; ++i) fn(i);
                 },
                 senders);
}

// ---------------------------------------------------------------------------------------
std::unique_ptr<RadioModel> MakeRadioModel(const RadioConfig& c) {
  c.Validate();
  if (c.model == "full") return std::make_unique<FullRadio>(c);
  if (c.model == "disk") return std::make_unique<DiskRadio>(c);
  if (c.model == "friis_upper") return std::make_unique<FriisRadio>(c, 0.0);
  if (c.model == "friis_average") return std::make_unique<FriisRadio>(c, 20.0);
  if (c.model == "friis_lower") return std::make_unique<FriisRadio>(c, 40.0);
  if (c.model == "pister_hack") return std::make_unique<PisterHackRadio>(c);
  if (c.model == "k_nearest") return std::make_unique<KNearestRadio>(c);
  if (c.model == "log_distance") return std::make_unique<LogDistanceRadio>(c);
  throw Error("radio.model: unknown radio model '" + c.model + "'");  // Validate() catches it
}

// ---------------------------------------------------------------------------------------
RadioChannel::RadioChannel(const RadioConfig& config)
    : model_(MakeRadioModel(config)), ring_(config.latency_rounds + 1) {}

void RadioChannel::Reset() { round_ = 0; }

const LinkSet& RadioChannel::Step(std::span<const Vec2> p, Rng& rng) {
  const int L = latency();
  const int n = static_cast<int>(p.size());
  if (L == 0) {
    model_->Links(p, rng, &decided_);
    ++round_;
    return decided_;
  }
  const int slots = L + 1;
  LinkSet& slot = ring_[round_ % slots];
  model_->Links(p, rng, &slot);
  const int64_t t = round_++;
  if (t < L) {
    empty_.Clear(n);
    empty_.FinishEmpty();
    return empty_;
  }
  return ring_[(t - L) % slots];
}

}  // namespace counterswarm::comms
