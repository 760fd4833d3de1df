// counterswarm._core.Policy: the inference-only actor of a PPO checkpoint written by the
// C++ trainers (rl/ppo/policy.h), acting on batches of observations from NumPy. Built only
// with libtorch (COUNTERSWARM_WITH_TORCH); Python's torch is not used.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/env/core/env_spec.h"
#include "counterswarm/io/checkpoint.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/rl/league/arena_observation.h"
#include "counterswarm/rl/league/player.h"
#include "counterswarm/rl/ppo/env_ppo.h"
#include "counterswarm/rl/ppo/policy.h"

namespace py = pybind11;
using namespace counterswarm;

namespace {

class PyPolicy {
 public:
  explicit PyPolicy(const std::string& path) {
    try {
      policy_ = std::make_unique<rl::ppo::Policy>(rl::ppo::Policy::Load(path));
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  }

  rl::ppo::Policy& p() { return *policy_; }

  // obs: dict field name -> float32 array (rows, *field shape) or (*field shape) for one
  // row; spec: the env's field layout (defaults to the trained spec).
  py::array_t<float> Act(const py::dict& obs, bool deterministic, uint64_t seed) {
    const env::EnvSpec& spec = policy_->trained_spec();
    int64_t rows = -1;
    std::vector<py::array_t<float, py::array::c_style | py::array::forcecast>> arrays;
    for (const auto& f : spec.obs) {
      if (!obs.contains(f.name)) {
        std::string known;
        for (auto [k, v] : obs) known += (known.empty() ? "" : ", ") + py::str(k).cast<std::string>();
        throw py::key_error("observation field '" + f.name + "' missing (got: " + known + ")");
      }
      py::array a = obs[py::str(f.name)].cast<py::array>();
      if (a.dtype().kind() != 'f') {
        throw py::value_error("observation field '" + f.name + "' must be a float array");
      }
      auto fa = a.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>();
      const int64_t per = f.size();
      if (per == 0 || fa.size() % per != 0) {
        throw py::value_error("observation field '" + f.name + "' has " + std::to_string(fa.size()) +
                              " numbers, not a multiple of its per-agent size " + std::to_string(per));
      }
      const int64_t r = fa.size() / per;
      if (rows >= 0 && r != rows) {
        throw py::value_error("observation field '" + f.name + "' has " + std::to_string(r) +
                              " rows, the other fields " + std::to_string(rows));
      }
      rows = r;
      arrays.push_back(fa);
    }
    py::array_t<float> actions({static_cast<py::ssize_t>(rows),
                                static_cast<py::ssize_t>(policy_->action_dim())});
    {
      const auto& bufs = policy_->Observations(spec, rows);
      for (size_t i = 0; i < arrays.size(); ++i) {
        std::memcpy(bufs[i].data(), arrays[i].data(), sizeof(float) * bufs[i].size());
      }
      std::span<float> out(actions.mutable_data(), static_cast<size_t>(actions.size()));
      py::gil_scoped_release nogil;
      if (deterministic) {
        policy_->Act(out);
      } else {
        Rng rng(seed, 0);
        policy_->Sample(out, rng);
      }
    }
    return actions;
  }

 private:
  std::unique_ptr<rl::ppo::Policy> policy_;
};

// The actor of a SAC checkpoint (`dogfight train`: a generation's policy.ckpt or any
// checkpoint of kind "sac"), through the league's frozen-actor player: tanh(μ) when
// deterministic, else tanh(μ + σ·ε).
class PySacPolicy {
 public:
  PySacPolicy(const std::string& path, int obs_dim, int act_dim) : obs_dim_(obs_dim), act_dim_(act_dim) {
    try {
      mean_ = rl::league::LoadActorPlayer(path, obs_dim, act_dim, true, "mean");
      sample_ = rl::league::LoadActorPlayer(path, obs_dim, act_dim, false, "sample");
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  }
  py::array_t<float> Act(const py::array_t<float, py::array::c_style | py::array::forcecast>& obs,
                         bool deterministic, uint64_t seed) {
    if (obs.size() % obs_dim_ != 0 || obs.size() == 0) {
      throw py::value_error("observations have " + std::to_string(obs.size()) +
                            " numbers, not a positive multiple of obs_dim " + std::to_string(obs_dim_));
    }
    const int64_t n = obs.size() / obs_dim_;
    py::array_t<float> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(act_dim_)});
    std::span<const float> in(obs.data(), static_cast<size_t>(obs.size()));
    std::span<float> o(out.mutable_data(), static_cast<size_t>(out.size()));
    Rng rng(seed, 0);
    py::gil_scoped_release nogil;
    (deterministic ? mean_ : sample_)->Act(in, n, rng, o);
    return out;
  }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

  // The reference for the bindings' tests: a 2-agent env (the dogfight) played in C++ with
  // this actor (deterministic) for both agents, observations flattened by the league's own
  // ArenaObservation; env fresh from `config_text`, seeded Rng(seed, 0). Returns (per-agent
  // returns, ticks played, final state hash).
  py::tuple Rollout(const std::string& env_name, const std::string& config_text, uint64_t seed,
                    int max_ticks) {
    try {
      const toml::table t = config::ParseToml(config_text, "config");
      auto e = env::FindEnv(env_name).make(t, "config");
      if (e->spec().agents_per_env != 2) throw Error("Rollout needs a 2-agent env");
      rl::league::ArenaObservation obs(e->spec());
      if (obs.dim() != obs_dim_) throw Error("env observation size differs from the actor's");
      Rng rng(seed, 0), act_rng(0, 0);
      e->Reset(rng);
      std::vector<float> o(2 * obs_dim_), a(2 * act_dim_);
      double ret[2] = {0, 0};
      int ticks = 0;
      py::gil_scoped_release nogil;
      while (ticks < max_ticks && !e->done()) {
        obs.Write(*e, o.data(), o.data() + obs_dim_);
        mean_->Act(o, 2, act_rng, a);
        e->Step(a);
        ret[0] += e->rewards()[0];
        ret[1] += e->rewards()[1];
        ++ticks;
      }
      py::gil_scoped_acquire gil;
      return py::make_tuple(py::make_tuple(ret[0], ret[1]), ticks, e->StateHash());
    } catch (const Error& err) {
      throw py::value_error(err.what());
    }
  }

 private:
  int obs_dim_, act_dim_;
  std::unique_ptr<rl::league::Player> mean_, sample_;
};

}  // namespace

PYBIND11_MODULE(_policy, m) {
  m.doc() = "counterswarm's policy loader (use counterswarm.Policy).";
  m.def("checkpoint_kind", [](const std::string& path) {
    try {
      return io::ReadCheckpoint(path).kind;
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  }, py::arg("path"), "The kind of a checkpoint file (\"ppo\", \"sac\", ...).");

  py::class_<PySacPolicy>(m, "SacPolicy", "The actor of a SAC checkpoint (dogfight league).")
      .def(py::init<const std::string&, int, int>(), py::arg("path"), py::arg("obs_dim"),
           py::arg("act_dim"))
      .def_property_readonly("obs_dim", &PySacPolicy::obs_dim)
      .def_property_readonly("action_dim", &PySacPolicy::act_dim)
      .def("act", &PySacPolicy::Act, py::arg("obs"), py::arg("deterministic") = true,
           py::arg("seed") = 0)
      .def("rollout", &PySacPolicy::Rollout, py::arg("env"), py::arg("config"), py::arg("seed"),
           py::arg("max_ticks"));

  py::class_<PyPolicy>(m, "Policy", "The actor of a PPO checkpoint (C++ side of counterswarm.Policy).")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("env_name", [](PyPolicy& p) { return p.p().env_name(); })
      .def_property_readonly("env_config", [](PyPolicy& p) {
        std::ostringstream s;
        s << p.p().env_config();
        return s.str();
      })
      .def_property_readonly("embedding_kind", [](PyPolicy& p) { return p.p().embedding_kind(); })
      .def_property_readonly("action_dim", [](PyPolicy& p) { return p.p().action_dim(); })
      .def_property_readonly("backend", [](PyPolicy& p) { return p.p().backend(); })
      .def_property_readonly("action_std", [](PyPolicy& p) {
        auto s = p.p().action_std();
        return std::vector<float>(s.begin(), s.end());
      })
      .def_property_readonly("field_names", [](PyPolicy& p) {
        std::vector<std::string> n;
        for (const auto& f : p.p().trained_spec().obs) n.push_back(f.name);
        return n;
      })
      .def("act", &PyPolicy::Act, py::arg("obs"), py::arg("deterministic") = true,
           py::arg("seed") = 0)
      .def("evaluate", [](PyPolicy& p, int episodes, uint64_t seed) {
        if (episodes < 1) throw py::value_error("episodes must be >= 1");
        std::vector<env::EpisodeStats> st;
        {
          py::gil_scoped_release nogil;
          st = rl::ppo::EvaluateEnvPolicy(p.p(), episodes, seed);
        }
        py::list out;
        for (const auto& s : st) {
          py::dict d;
          d["team_reward"] = s.team_reward;
          d["length"] = s.length;
          d["win"] = s.win;
          d["loss"] = s.loss;
          d["env"] = s.env;
          const auto& names = p.p().trained_spec().episode_stats;
          for (size_t i = 0; i < names.size() && i < env::EpisodeStats::kMaxExtra; ++i) {
            d[py::str(names[i])] = s.extra[i];
          }
          out.append(d);
        }
        return out;
      }, py::arg("episodes"), py::arg("seed") = 0,
         "The C++ eval (rl::ppo::EvaluateEnvPolicy): `episodes` deterministic episodes, env k "
         "seeded Rng(seed, k).");
}
