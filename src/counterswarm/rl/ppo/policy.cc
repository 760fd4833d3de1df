#include "counterswarm/rl/ppo/policy.h"

#include <algorithm>
#include <cstring>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/perimeter/perimeter_env.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/nn/fused_bridge.h"
#include "counterswarm/rl/ppo/env_ppo.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::rl::ppo {

Policy::Policy(const nn::ActorCritic& model)
    : embedding_(model->actor_embedding()),
      mu_head_(model->mu_head()),
      bound_mean_(model->config().bound_mean),
      kind_(model->embedding_kind()),
      action_dim_(model->action_dim()),
      backend_(model->config().backend) {
  torch::NoGradGuard no_grad;
  if (backend_ == "fused") {
    auto net = std::make_shared<fused::ActorCritic>(nn::NetSpecOf(
        model->config(), model->dims(), model->action_dim(), model->critic_extra_dim()));
    nn::ActorCritic source = model;  // CopyFromTorch reads through a non-const handle
    nn::CopyFromTorch(*source, net.get());
    fused_ = std::move(net);
  }
  const auto sigma = model->log_std().exp().contiguous();
  std_.assign(sigma.data_ptr<float>(), sigma.data_ptr<float>() + sigma.numel());
}

Policy Policy::Load(const std::filesystem::path& path) {
  const CheckpointInfo info = ReadCheckpointInfo(path);
  const toml::table config = config::ParseToml(info.config_toml, path.string());
  const toml::table* env = config["env"].as_table();
  if (env != nullptr && (*env)["name"].is_string()) {  // a `train --env NAME` run
    const EnvTrainConfig c = LoadEnvTrainConfig(config, path.string());
    const auto made = env::FindEnv(c.env_name).make(c.env, path.string());
    const ObsLayout layout = ObsLayout::Of(made->spec());
    const PpoEnvAdapter adapter = AdapterFor(c.env_name, c.env, path.string());
    const int extra = c.ppo.centralized_critic ? adapter.critic_extra_dim : 0;
    const io::Checkpoint ckpt = io::ReadCheckpoint(path, "ppo");
    Policy p(LoadModel(PpoSection(ckpt, path.string()), c.model, layout.dims,
                       made->spec().action.dim, extra, adapter.critic_sets, path.string()));
    p.env_name_ = c.env_name;
    p.env_config_ = c.env;
    p.trained_spec_ = made->spec();
    return p;
  }
  // A `perimeter train` run: the arena's config is the [env] table.
  auto [model, c] = LoadPolicyCheckpoint(path);
  Policy p(model);
  p.env_name_ = "perimeter";
  p.env_config_ = config::ToTable(c.env);
  p.trained_spec_ = env::perimeter::MakeEnvSpec(c.env);
  return p;
}

const std::vector<std::span<float>>& Policy::Observations(const env::EnvSpec& spec, int64_t rows) {
  std::vector<int64_t> key = {rows};
  for (const auto& f : spec.obs) {
    key.push_back(static_cast<int64_t>(f.kind));
    key.insert(key.end(), f.shape.begin(), f.shape.end());
    key.push_back(-1);  // separates the fields' shapes
  }
  if (key != buf_.shape_key) {
    buf_.layout = ObsLayout::Of(spec);
    buf_.obs = ObsTensors::Zeros(rows, spec);
    buf_.spans = buf_.obs.Spans();
    buf_.shape_key = std::move(key);
    buf_.sized.reset();
    buf_.torch_only = false;
    const nn::SetDims& d = buf_.layout.dims;
    const fused::Dims& t = fused_ ? fused_->spec().dims : fused::Dims{};
    if (fused_ && fused_->spec().actor.kind != "concat" &&
        (d.max_mates != t.max_mates || d.max_foes != t.max_foes)) {
      fused::NetSpec sized = fused_->spec();
      sized.dims.max_mates = static_cast<int>(d.max_mates);
      sized.dims.max_foes = static_cast<int>(d.max_foes);
      std::shared_ptr<fused::ActorCritic> net;
      try {
        net = std::make_shared<fused::ActorCritic>(sized);
      } catch (const Error&) {
        // Beyond the fused kernels' limits (attention: 256 opponent slots, e.g. 1000 v
        // 1000): these buffers act through libtorch, which has none.
        buf_.torch_only = true;
        return buf_.spans;
      }
      ThrowUnless(net->num_params() == fused_->num_params(),
                  "Policy: the fused network for {} teammates and {} opponents has {} "
                  "parameters, the trained one {}",
                  d.max_mates, d.max_foes, net->num_params(), fused_->num_params());
      std::copy_n(fused_->params(), fused_->num_params(), net->params());
      net->RefreshCopies();
      buf_.sized = std::move(net);
    }
  }
  return buf_.spans;
}

void Policy::Act(std::span<float> actions) {
  ThrowUnless(!buf_.spans.empty(), "Policy::Act: no observations (call Observations first)");
  const int64_t rows = buf_.obs.fields[0].size(0);
  ThrowUnless(static_cast<int64_t>(actions.size()) == rows * action_dim_,
              "Policy::Act: {} action values expected, the buffer has {}", rows * action_dim_,
              actions.size());
  const nn::SetBatch batch = buf_.obs.Batch(buf_.layout);
  if (fused_ && !buf_.torch_only) {
    // The checks the libtorch embeddings make (nn/embedding.cc), with their messages.
    const fused::Dims& d = fused_->spec().dims;
    const int64_t mates = batch.mates.size(1), foes = batch.foes.size(1);
    ThrowUnless(fused_->spec().actor.kind != "concat" ||
                    (mates == d.max_mates && foes == d.max_foes),
                "the concat embedding was trained for {} teammates and {} attackers per defender "
                "({} defenders vs {} attackers) and cannot run with {} teammates and {} attackers; "
                "concatenation is not quantity invariant: use the mean or attention embedding "
                "to change the swarm size",
                d.max_mates, d.max_foes, d.max_mates + 1, d.max_foes, mates, foes);
    ThrowUnless(batch.self.size(1) == d.self_dim && (mates == 0 || batch.mates.size(2) == d.mate_dim) &&
                    (foes == 0 || batch.foes.size(2) == d.foe_dim),
                "{} embedding: expected self_dim {}, mate_dim {}, foe_dim {}; got {}, {}, {}",
                fused_->spec().actor.kind, d.self_dim, d.mate_dim, d.foe_dim, batch.self.size(1),
                batch.mates.size(2), batch.foes.size(2));
    const nn::SetBatch b{batch.self.contiguous(), batch.mates.contiguous(),
                         batch.mate_mask.contiguous(), batch.foes.contiguous(),
                         batch.foe_mask.contiguous()};
    const fused::AcInput in{nn::SetInputOf(b), {}};
    if (static_cast<int64_t>(buf_.iota.size()) < rows) {
      buf_.iota.resize(rows);
      for (int64_t i = 0; i < rows; ++i) buf_.iota[i] = i;
    }
    const fused::ActorCritic& net = buf_.sized ? *buf_.sized : *fused_;
    // Chunks bound the scratch (a 1000-agent swarm is one call).
    constexpr int64_t kChunk = 256;
    for (int64_t b0 = 0; b0 < rows; b0 += kChunk) {
      net.Forward(buf_.ctx, in, buf_.iota.data() + b0, std::min(kChunk, rows - b0),
                  actions.data() + b0 * action_dim_, nullptr);
    }
    return;
  }
  torch::NoGradGuard no_grad;
  auto mu = mu_head_->forward(embedding_->forward(batch));
  if (bound_mean_) mu = torch::tanh(mu);
  mu = mu.contiguous();
  std::memcpy(actions.data(), mu.data_ptr<float>(), sizeof(float) * actions.size());
}

void Policy::Sample(std::span<float> actions, Rng& rng) {
  Act(actions);
  for (size_t i = 0; i < actions.size(); ++i) {
    actions[i] += std_[i % std_.size()] * static_cast<float>(rng.Normal());
  }
}

}  // namespace counterswarm::rl::ppo
