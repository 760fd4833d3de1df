#include "counterswarm/rl/sac/replay_buffer.h"

#include <algorithm>
#include <cstring>

#include "counterswarm/common/check.h"

namespace counterswarm::rl::sac {

ReplayBuffer::ReplayBuffer(int64_t capacity, int obs_dim, int act_dim)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim) {
  ThrowUnless(capacity >= 1 && capacity <= 100'000'000,
              "replay buffer size must be in [1, 100000000], got {}", capacity);
  ThrowUnless(obs_dim >= 1 && act_dim >= 1,
              "replay buffer needs obs and action dimensions >= 1, got {} and {}", obs_dim,
              act_dim);
  // Reserved, not sized: memory grows with the fill (a 1 M buffer of a short run stays small).
}

void ReplayBuffer::Add(std::span<const float> obs, std::span<const float> action, float reward,
                       std::span<const float> next_obs, bool done) {
  CS_DEMAND(obs.size() == static_cast<size_t>(obs_dim_) &&
                next_obs.size() == static_cast<size_t>(obs_dim_) &&
                action.size() == static_cast<size_t>(act_dim_),
            "replay buffer: transition of the wrong size");
  if (size_ < capacity_) {  // growing: append
    obs_.insert(obs_.end(), obs.begin(), obs.end());
    next_obs_.insert(next_obs_.end(), next_obs.begin(), next_obs.end());
    action_.insert(action_.end(), action.begin(), action.end());
    reward_.push_back(reward);
    done_.push_back(done ? 1.f : 0.f);
    ++size_;
    next_ = size_ % capacity_;
  } else {
    std::copy(obs.begin(), obs.end(), obs_.begin() + next_ * obs_dim_);
    std::copy(next_obs.begin(), next_obs.end(), next_obs_.begin() + next_ * obs_dim_);
    std::copy(action.begin(), action.end(), action_.begin() + next_ * act_dim_);
    reward_[next_] = reward;
    done_[next_] = done ? 1.f : 0.f;
    next_ = (next_ + 1) % capacity_;
  }
  ++added_;
}

fused::SacBatch ReplayBuffer::Sample(int64_t n, Rng& rng) {
  ThrowUnless(size_ > 0, "replay buffer: cannot sample from an empty buffer");
  b_obs_.resize(n * obs_dim_);
  b_next_obs_.resize(n * obs_dim_);
  b_action_.resize(n * act_dim_);
  b_reward_.resize(n);
  b_done_.resize(n);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t k = static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(size_)));
    std::memcpy(&b_obs_[i * obs_dim_], &obs_[k * obs_dim_], sizeof(float) * obs_dim_);
    std::memcpy(&b_next_obs_[i * obs_dim_], &next_obs_[k * obs_dim_], sizeof(float) * obs_dim_);
    std::memcpy(&b_action_[i * act_dim_], &action_[k * act_dim_], sizeof(float) * act_dim_);
    b_reward_[i] = reward_[k];
    b_done_[i] = done_[k];
  }
  fused::SacBatch b;
  b.n = n;
  b.obs = b_obs_.data();
  b.action = b_action_.data();
  b.reward = b_reward_.data();
  b.next_obs = b_next_obs_.data();
  b.done = b_done_.data();
  return b;
}

namespace {
void PutI64(std::string* s, int64_t v) { s->append(reinterpret_cast<const char*>(&v), sizeof v); }
void PutFloats(std::string* s, const std::vector<float>& v) {
  s->append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}
}  // namespace

std::string ReplayBuffer::Serialize() const {
  std::string s;
  for (int64_t v : {capacity_, int64_t{obs_dim_}, int64_t{act_dim_}, size_, next_, added_}) {
    PutI64(&s, v);
  }
  for (const auto* v : {&obs_, &action_, &reward_, &next_obs_, &done_}) PutFloats(&s, *v);
  return s;
}

void ReplayBuffer::Deserialize(const std::string& bytes) {
  constexpr size_t kHeader = 6 * sizeof(int64_t);
  ThrowUnless(bytes.size() >= kHeader, "replay buffer section: {} bytes, too short", bytes.size());
  int64_t h[6];
  std::memcpy(h, bytes.data(), kHeader);
  ThrowUnless(h[1] == obs_dim_ && h[2] == act_dim_,
              "replay buffer section holds obs/action dimensions {}/{}, this run has {}/{}", h[1],
              h[2], obs_dim_, act_dim_);
  ThrowUnless(h[3] >= 0 && h[3] <= capacity_ && h[4] >= 0 && h[4] < std::max<int64_t>(1, capacity_) &&
                  h[5] >= h[3],
              "replay buffer section: counters out of range (size {}, capacity {})", h[3],
              capacity_);
  const int64_t n = h[3];
  const size_t floats = static_cast<size_t>(n) * (2 * obs_dim_ + act_dim_ + 2);
  ThrowUnless(bytes.size() == kHeader + floats * sizeof(float),
              "replay buffer section: {} bytes, expected {} for {} transitions", bytes.size(),
              kHeader + floats * sizeof(float), n);
  ThrowUnless(h[0] == capacity_ || n < capacity_,
              "replay buffer section was written with buffer_size {} and is full; this run has "
              "buffer_size {}",
              h[0], capacity_);
  const char* p = bytes.data() + kHeader;
  auto take = [&](std::vector<float>* v, size_t count) {
    v->resize(count);
    std::memcpy(v->data(), p, count * sizeof(float));
    p += count * sizeof(float);
  };
  take(&obs_, n * obs_dim_);
  take(&action_, n * act_dim_);
  take(&reward_, n);
  take(&next_obs_, n * obs_dim_);
  take(&done_, n);
  size_ = n;
  next_ = n < capacity_ ? n : h[4];
  added_ = h[5];
}

}  // namespace counterswarm::rl::sac
