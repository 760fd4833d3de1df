#include "counterswarm/rl/league/player.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "counterswarm/baselines/dogfight_pilot.h"
#include "counterswarm/common/check.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/rl/sac/sac.h"

namespace counterswarm::rl::league {
namespace {

class RandomPlayer final : public Player {
 public:
  explicit RandomPlayer(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  void Act(std::span<const float>, int64_t n, Rng& rng, std::span<float> actions) override {
    CS_DEMAND(actions.size() % std::max<int64_t>(1, n) == 0, "random player: action size");
    for (auto& a : actions) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
  }

 private:
  std::string name_;
};

class ScriptedPlayer final : public Player {
 public:
  ScriptedPlayer(const env::dogfight::DogfightConfig& env, std::string name)
      : name_(std::move(name)), pilot_(env), obs_dim_(env::dogfight::DogfightObsDim(env)) {}
  const std::string& name() const override { return name_; }
  void Act(std::span<const float> obs, int64_t n, Rng&, std::span<float> actions) override {
    pilot_.ActBatch(obs, n, actions, obs_dim_);
  }

 private:
  std::string name_;
  baselines::DogfightPilot pilot_;
  int obs_dim_;
};

class ActorPlayer final : public Player {
 public:
  ActorPlayer(std::unique_ptr<fused::SacLearner> learner, bool deterministic, std::string name)
      : name_(std::move(name)), learner_(std::move(learner)), deterministic_(deterministic) {}
  const std::string& name() const override { return name_; }
  void Act(std::span<const float> obs, int64_t n, Rng& rng, std::span<float> actions) override {
    const int od = learner_->config().obs_dim, ad = learner_->config().act_dim;
    ThrowUnless(obs.size() == static_cast<size_t>(n * od) &&
                    actions.size() == static_cast<size_t>(n * ad),
                "player '{}': {} observations need {} and {} numbers, got {} and {}", name_, n,
                n * od, n * ad, obs.size(), actions.size());
    if (deterministic_) {
      learner_->Act(obs.data(), n, nullptr, actions.data());
      return;
    }
    eps_.resize(static_cast<size_t>(n * ad));
    for (auto& e : eps_) e = static_cast<float>(rng.Normal());
    learner_->Act(obs.data(), n, eps_.data(), actions.data());
  }

 private:
  std::string name_;
  std::unique_ptr<fused::SacLearner> learner_;
  bool deterministic_;
  std::vector<float> eps_;
};

}  // namespace

std::unique_ptr<Player> MakeRandomPlayer(std::string name) {
  return std::make_unique<RandomPlayer>(std::move(name));
}

std::unique_ptr<Player> MakeScriptedPlayer(const env::dogfight::DogfightConfig& env,
                                           std::string name) {
  return std::make_unique<ScriptedPlayer>(env, std::move(name));
}

std::unique_ptr<Player> MakeActorPlayer(const fused::SacLearner& learner, bool deterministic,
                                        std::string name) {
  fused::SacConfig config = learner.config();
  config.threads = 1;  // it only acts on a few rows per tick
  auto copy = std::make_unique<fused::SacLearner>(config);
  std::memcpy(copy->actor_params(), learner.actor_params(),
              learner.actor_table().size() * sizeof(float));
  copy->RefreshCopies();
  return std::make_unique<ActorPlayer>(std::move(copy), deterministic, std::move(name));
}

std::unique_ptr<Player> LoadActorPlayer(const std::filesystem::path& path, int obs_dim,
                                        int act_dim, bool deterministic, std::string name) {
  const io::Checkpoint ckpt = io::ReadCheckpoint(path, "sac");
  auto learner = sac::LearnerFromCheckpoint(ckpt, path.string());
  ThrowUnless(learner->config().obs_dim == obs_dim && learner->config().act_dim == act_dim,
              "{}: the policy takes {} observation numbers to {} actions; this arena needs {} "
              "to {} (a checkpoint of another env or observation frame?)",
              path.string(), learner->config().obs_dim, learner->config().act_dim, obs_dim,
              act_dim);
  return std::make_unique<ActorPlayer>(std::move(learner), deterministic, std::move(name));
}

}  // namespace counterswarm::rl::league
