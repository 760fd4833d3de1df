// counterswarm._core: the pybind11 layer of the Python package (python/counterswarm/).
//
// What lives here is only what needs C++: the env registry and specs, one env (SingleEnv)
// and the batched env (BatchedEnv) stepping into C++-owned buffers, and the flight API
// (World). The Gymnasium / PettingZoo conventions are the pure-Python wrappers in
// python/counterswarm/ (docs/python.md). Rules kept here:
//  - the GIL is released while C++ steps (env steps, world steps, camera renders);
//  - BatchedEnv's observation/reward/terminated/truncated arrays are NumPy views of the
//    C++ buffers (their base is the BatchedEnv object, so they keep it alive): their
//    contents are overwritten by the next step()/reset();
//  - bad input raises: counterswarm::Error -> RuntimeError (pybind11's std::runtime_error
//    translation) unless mapped below to ValueError (bad values, shapes, dtypes, NaN) or
//    KeyError (unknown env names, unknown config keys).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/env/core/env.h"
#include "counterswarm/env/core/env_spec.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/world/camera.h"
#include "counterswarm/world/config_file.h"
#include "counterswarm/world/settings.h"
#include "counterswarm/world/world.h"


namespace py = pybind11;
using namespace counterswarm;

namespace {

// ---- Errors --------------------------------------------------------------------------

[[noreturn]] void ThrowValue(const std::string& msg) { throw py::value_error(msg); }

// Re-raises a counterswarm::Error from building an env or reading a config as KeyError when
// it names an unknown env or key, else ValueError (a bad value).
template <class F>
auto ConfigCall(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.find("unknown key") != std::string::npos ||
        what.find("unknown env") != std::string::npos) {
      throw py::key_error(what);
    }
    throw py::value_error(what);
  }
}

// ---- Python values -> TOML -----------------------------------------------------------

toml::table TableFromDict(const py::dict& d, const std::string& where);


void InsertValue(toml::table& t, const std::string& key, const py::handle& v,
                 const std::string& where);

toml::array ArrayFromSeq(const py::sequence& s, const std::string& where) {
  toml::array a;
  for (size_t i = 0; i < s.size(); ++i) {
    py::handle v = s[i];
    const std::string w = where + "[" + std::to_string(i) + "]";
    if (py::isinstance<py::bool_>(v)) {
      a.push_back(v.cast<bool>());
    } else if (py::isinstance<py::int_>(v)) {
      a.push_back(v.cast<int64_t>());
    } else if (py::isinstance<py::float_>(v)) {
      a.push_back(v.cast<double>());
    } else if (py::isinstance<py::str>(v)) {
      a.push_back(v.cast<std::string>());
    } else if (py::isinstance<py::dict>(v)) {
      a.push_back(TableFromDict(v.cast<py::dict>(), w));
    } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      a.push_back(ArrayFromSeq(v.cast<py::sequence>(), w));
    } else if (py::hasattr(v, "item")) {  // NumPy scalars
      const py::object item = v.attr("item")();
      toml::table tmp;
      InsertValue(tmp, "x", item, w);
      a.push_back(*tmp.get("x"));
    } else {
      ThrowValue("config value " + w + " has unsupported type " +
                 py::str(py::type::of(v)).cast<std::string>() +
                 " (expected bool, int, float, str, list or dict)");
    }
  }
  return a;
}

void InsertValue(toml::table& t, const std::string& key, const py::handle& v,
                 const std::string& where) {
  if (py::isinstance<py::bool_>(v)) {
    t.insert_or_assign(key, v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    t.insert_or_assign(key, v.cast<int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    t.insert_or_assign(key, v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    t.insert_or_assign(key, v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    t.insert_or_assign(key, TableFromDict(v.cast<py::dict>(), where));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    t.insert_or_assign(key, ArrayFromSeq(v.cast<py::sequence>(), where));
  } else if (py::isinstance<py::array>(v)) {
    InsertValue(t, key, v.attr("tolist")(), where);
  } else if (py::hasattr(v, "item")) {  // NumPy scalars
    InsertValue(t, key, v.attr("item")(), where);
  } else {
    ThrowValue("config key '" + where + "' has unsupported type " +
               py::str(py::type::of(v)).cast<std::string>() +
               " (expected bool, int, float, str, list or dict)");
  }
}

// Dotted keys ("observation.max_foes") are split into sub-tables, as --set spells them.
toml::table TableFromDict(const py::dict& d, const std::string& where) {
  toml::table t;
  for (auto [k, v] : d) {
    if (!py::isinstance<py::str>(k)) ThrowValue("config keys must be str, got " + py::repr(k).cast<std::string>());
    const std::string key = k.cast<std::string>();
    const std::string w = where.empty() ? key : where + "." + key;
    const size_t dot = key.find('.');
    if (dot == std::string::npos) {
      InsertValue(t, key, v, w);
    } else {
      py::dict inner;
      inner[py::str(key.substr(dot + 1))] = v;
      toml::table sub = TableFromDict(inner, w.substr(0, w.size() - key.size() + dot));
      const std::string head = key.substr(0, dot);
      if (auto* existing = t.get_as<toml::table>(head)) {
        for (auto&& [sk, sv] : sub) existing->insert_or_assign(sk, sv);
      } else {
        t.insert_or_assign(head, std::move(sub));
      }
    }
  }
  return t;
}

// None -> {}; dict -> table; str -> TOML text (a file path when it names a file).
toml::table ConfigTable(const py::object& config, std::string* source) {
  if (config.is_none()) {
    *source = "config";
    return {};
  }
  if (py::isinstance<py::dict>(config)) {
    *source = "config";
    return ConfigCall([&] { return TableFromDict(config.cast<py::dict>(), ""); });
  }
  if (py::isinstance<py::str>(config)) {
    *source = "config text";
    const std::string text = config.cast<std::string>();
    return ConfigCall([&] { return config::ParseToml(text, *source); });
  }
  ThrowValue("config must be None, a dict or TOML text, got " +
             py::str(py::type::of(config)).cast<std::string>());
}

// ---- Specs -> Python -----------------------------------------------------------------

py::dict FieldDict(const env::ObsField& f) {
  py::dict d;
  d["name"] = f.name;
  d["kind"] = std::string(env::FieldKindName(f.kind));
  d["shape"] = py::tuple(py::cast(f.shape));
  d["low"] = f.low;
  d["high"] = f.high;
  d["unit"] = f.unit;
  d["description"] = f.description;
  d["mask"] = f.mask;
  d["role"] = f.role;
  return d;
}

py::dict SpecDict(const env::EnvSpec& s) {
  py::dict d;
  d["name"] = s.name;
  d["description"] = s.description;
  d["agents_per_env"] = s.agents_per_env;
  d["teams"] = s.teams;
  d["team_of"] = s.team_of;
  py::list fields;
  for (const auto& f : s.obs) fields.append(FieldDict(f));
  d["obs"] = fields;
  py::dict a;
  a["dim"] = s.action.dim;
  a["low"] = s.action.low;
  a["high"] = s.action.high;
  a["unit"] = s.action.unit;
  a["description"] = s.action.description;
  d["action"] = a;
  d["dt_s"] = s.dt_s;
  d["max_ticks"] = s.max_ticks;
  d["rewards"] = s.rewards;
  d["terminations"] = s.terminations;
  d["episode_stats"] = s.episode_stats;
  d["card"] = s.Card();
  return d;
}

py::dict StatsDict(const env::EpisodeStats& st, const env::EnvSpec& spec) {
  py::dict d;
  d["team_reward"] = st.team_reward;
  d["length"] = st.length;
  d["win"] = st.win;
  d["loss"] = st.loss;
  d["env"] = st.env;
  for (size_t i = 0; i < spec.episode_stats.size() && i < env::EpisodeStats::kMaxExtra; ++i) {
    d[py::str(spec.episode_stats[i])] = st.extra[i];
  }
  return d;
}

// Per-agent field shape (A, *shape) with a leading batch dimension when `envs` >= 0.
std::vector<py::ssize_t> FieldShape(const env::ObsField& f, int agents, int envs) {
  std::vector<py::ssize_t> shape;
  if (envs >= 0) shape.push_back(envs);
  shape.push_back(agents);
  for (int n : f.shape) shape.push_back(n);
  return shape;
}

// Checks an action array (float32, `want` numbers, finite) and returns its data.
std::span<const float> CheckActions(const py::array& a, int64_t want, const std::string& expect) {
  if (!py::isinstance<py::array_t<float>>(a) || a.dtype().kind() != 'f' || a.itemsize() != 4) {
    ThrowValue("actions must be a float32 array of shape " + expect + ", got dtype " +
               py::str(a.dtype()).cast<std::string>());
  }
  if (!(a.flags() & py::array::c_style)) {
    ThrowValue("actions must be C-contiguous (np.ascontiguousarray)");
  }
  if (a.size() != want) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    ThrowValue("actions have shape " + shape + " (" + std::to_string(a.size()) +
               " numbers), expected " + expect + " (" + std::to_string(want) + " numbers)");
  }
  const float* p = static_cast<const float*>(a.data());
  for (int64_t i = 0; i < want; ++i) {
    if (!std::isfinite(p[i])) {
      ThrowValue("actions[" + std::to_string(i) + "] (flat index) is " + std::to_string(p[i]) +
                 ": actions must be finite");
    }
  }
  return {p, static_cast<size_t>(want)};
}

std::string ShapeText(std::vector<py::ssize_t> s) {
  std::string t = "(";
  for (size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + (s.size() == 1 ? ",)" : ")");
}

// ---- One env -------------------------------------------------------------------------

class SingleEnv {
 public:
  SingleEnv(const std::string& name, const py::object& config, uint64_t seed) : name_(name) {
    std::string source;
    table_ = ConfigTable(config, &source);
    env_ = ConfigCall([&] { return env::FindEnv(name).make(table_, source); });
    spec_ = env_->spec();
    rng_ = Rng(seed, 0);
    for (const auto& f : spec_.obs) obs_.emplace_back(f.size() * spec_.agents_per_env, 0.f);
    view_.num_fields = static_cast<int>(obs_.size());
    for (size_t f = 0; f < obs_.size(); ++f) view_.field[f] = obs_[f];
  }

  const env::EnvSpec& spec() const { return spec_; }

  py::dict Reset(std::optional<uint64_t> seed, uint64_t stream) {
    Live();
    if (seed) {
      // A fresh env, as the batched env's reset(seed) builds: an env may carry state from
      // episode to episode (the dogfight alternates its spawn cubes), and reset(seed=s)
      // must give the same episode every time.
      env_ = ConfigCall([&] { return env::FindEnv(name_).make(table_, "config"); });
      rng_ = Rng(*seed, stream);
    }
    {
      py::gil_scoped_release nogil;
      env_->Reset(rng_);
      env_->WriteObservation(view_);
    }
    need_reset_ = false;
    return Observation();
  }

  // (obs, rewards (A,), terminated, truncated, episode stats or None)
  py::tuple Step(const py::array& actions) {
    Live();
    if (need_reset_) throw std::runtime_error("step() before reset(), or after the episode ended: call reset() first");
    const int64_t want = int64_t{spec_.agents_per_env} * spec_.action.dim;
    auto span = CheckActions(actions, want, ShapeText({spec_.agents_per_env, spec_.action.dim}));
    env::StepOutcome r;
    {
      py::gil_scoped_release nogil;
      r = env_->Step(span);
      env_->WriteObservation(view_);
    }
    auto rw = env_->rewards();
    py::array_t<float> rewards(static_cast<py::ssize_t>(rw.size()));
    std::memcpy(rewards.mutable_data(), rw.data(), sizeof(float) * rw.size());
    py::object stats = py::none();
    if (r.terminated || r.truncated) {
      need_reset_ = true;
      stats = StatsDict(env_->Episode(), spec_);
    }
    return py::make_tuple(Observation(), rewards, r.terminated, r.truncated, stats);
  }

  void Close() { env_.reset(); }
  bool closed() const { return env_ == nullptr; }
  uint64_t StateHash() const {
    Live();
    return env_->StateHash();
  }
  int64_t SanitizedActions() const {
    Live();
    return env_->sanitized_actions();
  }
  const std::string& name() const { return name_; }
  std::string ResolvedConfig() const {
    return ConfigCall([&] { return env::FindEnv(name_).resolve(table_, "config"); });
  }

 private:
  void Live() const {
    if (!env_) throw std::runtime_error("env '" + name_ + "' is closed");
  }
  py::dict Observation() const {
    py::dict d;
    for (size_t f = 0; f < obs_.size(); ++f) {
      py::array_t<float> a(FieldShape(spec_.obs[f], spec_.agents_per_env, -1));
      std::memcpy(a.mutable_data(), obs_[f].data(), sizeof(float) * obs_[f].size());
      d[py::str(spec_.obs[f].name)] = a;
    }
    return d;
  }

  std::string name_;
  toml::table table_;
  std::unique_ptr<env::Env> env_;
  env::EnvSpec spec_;
  Rng rng_;
  std::vector<std::vector<float>> obs_;
  env::ObsView view_;
  bool need_reset_ = true;
};

// ---- The batched env -----------------------------------------------------------------

class PyBatchedEnv {
 public:
  PyBatchedEnv(const std::string& name, const py::object& config, int num_envs, uint64_t seed,
               int num_threads)
      : name_(name), num_envs_(num_envs) {
    if (num_envs < 1) ThrowValue("num_envs must be >= 1, got " + std::to_string(num_envs));
    if (num_threads < 1) ThrowValue("num_threads must be >= 1, got " + std::to_string(num_threads));
    table_ = ConfigTable(config, &source_);
    if (num_threads > 1) pool_ = std::make_unique<ThreadPool>(num_threads);
    Build(seed);
    spec_ = batch_->spec();
    storage_ = std::make_unique<env::BatchStorage>(spec_, num_envs_, true);
  }

  const env::EnvSpec& spec() const { return spec_; }
  int num_envs() const { return num_envs_; }

  void Reset(std::optional<uint64_t> seed) {
    Live();
    if (seed) Build(*seed);  // env e's stream restarts as Rng(seed, e)
    py::gil_scoped_release nogil;
    batch_->Reset(storage_->buffers());
    stepped_ = true;
  }

  void Step(const py::array& actions) {
    Live();
    if (!stepped_) throw std::runtime_error("step() before reset(): call reset() first");
    const int A = spec_.agents_per_env, dim = spec_.action.dim;
    auto span = CheckActions(actions, int64_t{num_envs_} * A * dim,
                             ShapeText({num_envs_, A, dim}));
    py::gil_scoped_release nogil;
    batch_->Step(span, storage_->buffers());
  }

  // Zero-copy views (base = self).
  static py::array ObsView(py::object self, int field, bool final_obs) {
    auto& b = self.cast<PyBatchedEnv&>();
    if (field < 0 || field >= static_cast<int>(b.spec_.obs.size())) {
      throw py::index_error("field " + std::to_string(field) + " out of range (0.." +
                            std::to_string(b.spec_.obs.size()) + ")");
    }
    auto span = final_obs ? b.storage_->buffers().final_obs[field] : b.storage_->buffers().obs[field];
    return py::array_t<float>(FieldShape(b.spec_.obs[field], b.spec_.agents_per_env, b.num_envs_),
                              span.data(), self);
  }
  static py::array Rewards(py::object self) {
    auto& b = self.cast<PyBatchedEnv&>();
    return py::array_t<float>({static_cast<py::ssize_t>(b.num_envs_),
                               static_cast<py::ssize_t>(b.spec_.agents_per_env)},
                              b.storage_->buffers().reward.data(), self);
  }
  static py::array Flags(py::object self, bool truncated) {
    auto& b = self.cast<PyBatchedEnv&>();
    auto span = truncated ? b.storage_->buffers().truncated : b.storage_->buffers().terminated;
    // uint8 0/1 is a valid NumPy bool buffer.
    return py::array(py::dtype("bool"), {static_cast<py::ssize_t>(b.num_envs_)},
                     {static_cast<py::ssize_t>(1)}, span.data(), self);
  }

  py::list TakeFinishedEpisodes() {
    Live();
    py::list out;
    for (const auto& st : batch_->TakeFinishedEpisodes()) out.append(StatsDict(st, spec_));
    return out;
  }
  uint64_t StateHash() const {
    Live();
    return batch_->StateHash();
  }
  uint64_t EnvStateHash(int e) const {
    Live();
    if (e < 0 || e >= num_envs_) throw py::index_error("env index out of range");
    return batch_->env(e).StateHash();
  }
  int64_t SanitizedActions() const {
    Live();
    return batch_->sanitized_actions();
  }
  void Close() { batch_.reset(); }
  bool closed() const { return batch_ == nullptr; }
  int num_threads() const { return pool_ ? pool_->num_threads() : 1; }
  const std::string& name() const { return name_; }

 private:
  void Build(uint64_t seed) {
    batch_.reset();
    batch_ = std::make_unique<env::BatchedEnv>(ConfigCall([&] {
      return env::MakeBatchedEnv(name_, table_, source_, num_envs_, seed, pool_.get());
    }));
  }
  void Live() const {
    if (!batch_) throw std::runtime_error("vector env '" + name_ + "' is closed");
  }

  std::string name_, source_;
  toml::table table_;
  int num_envs_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<env::BatchedEnv> batch_;
  env::EnvSpec spec_;
  std::unique_ptr<env::BatchStorage> storage_;  // lives as long as the object (views)
  bool stepped_ = false;
};

// ---- The flight API ------------------------------------------------------------------

py::array_t<double> Vec3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_data()[i] = v[i];
  return a;
}

Eigen::Vector3d ToVec3(const py::handle& h, const char* what) {
  auto v = h.cast<std::vector<double>>();
  if (v.size() != 3) ThrowValue(std::string(what) + " must have 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

class PyWorld {
 public:
  PyWorld(const py::object& settings, const std::optional<std::string>& map,
          std::optional<uint64_t> seed, int num_threads) {
    toml::table t;
    std::string source = "settings";
    if (py::isinstance<py::str>(settings)) {
      const std::string s = settings.cast<std::string>();
      // A settings file path, or TOML text.
      if (s.find('\n') == std::string::npos && s.find('=') == std::string::npos) {
        source = s;
        t = ConfigCall([&] { return config::ParseTomlFile(s); });
      } else {
        source = "settings text";
        t = ConfigCall([&] { return config::ParseToml(s, source); });
      }
    } else if (!settings.is_none()) {
      t = ConfigTable(settings, &source);
    }
    if (map) {
      if (!t.contains("map")) t.insert("map", toml::table{});
      t["map"].as_table()->insert_or_assign("name", *map);
    }
    if (seed) t.insert_or_assign("seed", static_cast<int64_t>(*seed));
    settings_ = ConfigCall([&] { return world::FromTableLocated<world::WorldSettings>(t, source); });
    const int threads = num_threads > 0 ? num_threads : settings_.threads;
    if (threads > 1) pool_ = std::make_unique<ThreadPool>(threads);
    world_ = ConfigCall([&] { return std::make_unique<world::World>(settings_, pool_.get()); });
    initial_ = world_->Snapshot();
  }

  world::World& w() { return *world_; }
  const world::WorldSettings& settings() const { return settings_; }
  int Drone(const py::handle& h) const {
    if (py::isinstance<py::str>(h)) {
      const std::string name = h.cast<std::string>();
      std::string known;
      for (int i = 0; i < world_->num_drones(); ++i) {
        if (world_->name(i) == name) return i;
        known += (known.empty() ? "" : ", ") + world_->name(i);
      }
      throw py::key_error("unknown drone '" + name + "' (drones: " + known + ")");
    }
    const int i = h.cast<int>();
    if (i < 0 || i >= world_->num_drones()) {
      throw py::index_error("drone " + std::to_string(i) + " out of range (world has " +
                            std::to_string(world_->num_drones()) + " drones)");
    }
    return i;
  }
  int TicksOf(double duration_s) const {
    if (!std::isfinite(duration_s) || duration_s < 0) {
      ThrowValue("duration must be a finite number of seconds >= 0, got " + std::to_string(duration_s));
    }
    return static_cast<int>(std::llround(duration_s / world_->tick_s()));
  }
  void Step(int ticks) {
    if (ticks < 0) ThrowValue("ticks must be >= 0, got " + std::to_string(ticks));
    py::gil_scoped_release nogil;
    if (ticks > 0) world_->Step(ticks);
  }
  void Reset() { world_->Restore(initial_); }

 private:
  world::WorldSettings settings_;
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<world::World> world_;
  world::WorldSnapshot initial_;
};

// Calls a World command setter, turning its Error (bad argument) into ValueError.
template <class F>
void Command(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    throw py::value_error(e.what());
  }
}

py::dict StateDict(const world::DroneSensors& s) {
  py::dict d;
  d["position"] = Vec3(s.p_WB);
  d["velocity"] = Vec3(s.v_WB);
  py::array_t<double> q(4);
  q.mutable_data()[0] = s.q_WB.w();
  q.mutable_data()[1] = s.q_WB.x();
  q.mutable_data()[2] = s.q_WB.y();
  q.mutable_data()[3] = s.q_WB.z();
  d["orientation"] = q;
  d["euler_rpy"] = Vec3(s.euler_rpy);
  d["angular_velocity"] = Vec3(s.w_WB_B);
  d["motors"] = py::array_t<double>(4, s.motor.data());
  d["rotor_rpm"] = py::array_t<double>(4, s.rotor_rpm.data());
  d["landed"] = s.landed;
  d["crashed"] = s.crashed;
  d["invalid"] = s.invalid;
  d["time_s"] = s.time_s;
  py::dict c;
  c["has_collided"] = s.collision.has_collided;
  c["crash"] = s.collision.crash;
  c["tick"] = s.collision.tick;
  c["time_s"] = s.collision.time_s;
  c["impact_speed_mps"] = s.collision.impact_speed_mps;
  c["box_index"] = s.collision.box_index;
  c["other_drone"] = s.collision.other_drone;
  d["collision"] = c;
  return d;
}

}  // namespace

// For comms.cc.
toml::table PyConfigTable(const py::object& config, std::string* source) {
  return ConfigTable(config, source);
}
void BindComms(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "counterswarm's C++ core (use the `counterswarm` package, not this module).";

  BindComms(m);

  m.def("env_names", [] {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : env::EnvRegistry()) out.emplace_back(e.name, e.summary);
    return out;
  }, "The registered envs as (name, one-line summary) pairs, in name order.");
  m.def("env_spec", [](const std::string& name, const py::object& config) {
    std::string source;
    toml::table t = ConfigTable(config, &source);
    auto env = ConfigCall([&] { return env::FindEnv(name).make(t, source); });
    return SpecDict(env->spec());
  }, py::arg("name"), py::arg("config") = py::none(),
     "The spec (env card) of env `name` built with `config`, as a dict.");
  m.def("resolve_config", [](const std::string& name, const py::object& config) {
    std::string source;
    toml::table t = ConfigTable(config, &source);
    return ConfigCall([&] { return env::FindEnv(name).resolve(t, source); });
  }, py::arg("name"), py::arg("config") = py::none(),
     "The fully resolved config of env `name` (defaults filled in) as TOML text.");

  m.def("bench_batched_step", [](const std::string& name, const py::object& config, int num_envs,
                                  int steps, uint64_t seed, int num_threads) {
    // The C++ side of python/bench/bench_step.py: the same BatchedEnv::Step loop, with
    // actions prepared once, timed in C++ (no Python in the loop).
    std::string source;
    toml::table t = ConfigTable(config, &source);
    std::unique_ptr<ThreadPool> pool;
    if (num_threads > 1) pool = std::make_unique<ThreadPool>(num_threads);
    auto batch = ConfigCall([&] {
      return std::make_unique<env::BatchedEnv>(
          env::MakeBatchedEnv(name, t, source, num_envs, seed, pool.get()));
    });
    env::BatchStorage storage(batch->spec(), num_envs, true);
    std::vector<float> actions(batch->num_rows() * batch->spec().action.dim);
    Rng rng(seed, 99);
    for (auto& a : actions) a = static_cast<float>(rng.Uniform(-1.0, 1.0));
    py::gil_scoped_release nogil;
    batch->Reset(storage.buffers());
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) batch->Step(actions, storage.buffers());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }, py::arg("name"), py::arg("config") = py::none(), py::arg("num_envs") = 1024,
     py::arg("steps") = 100, py::arg("seed") = 0, py::arg("num_threads") = 1,
     "Seconds for `steps` BatchedEnv::Step calls of `num_envs` envs, timed in C++.");

  py::class_<SingleEnv>(m, "SingleEnv", "One env of the registry (C++ side of counterswarm.Env).")
      .def(py::init<const std::string&, const py::object&, uint64_t>(), py::arg("name"),
           py::arg("config") = py::none(), py::arg("seed") = 0)
      .def_property_readonly("spec", [](const SingleEnv& e) { return SpecDict(e.spec()); })
      .def_property_readonly("name", &SingleEnv::name)
      .def_property_readonly("closed", &SingleEnv::closed)
      .def("reset", &SingleEnv::Reset, py::arg("seed") = py::none(), py::arg("stream") = 0,
           "Starts an episode (seed: the stream restarts as Rng(seed, stream)); returns obs.")
      .def("step", &SingleEnv::Step, py::arg("actions"),
           "One tick with float32 (agents, action_dim) actions; returns "
           "(obs, rewards, terminated, truncated, episode_stats_or_None).")
      .def("state_hash", &SingleEnv::StateHash)
      .def("sanitized_actions", &SingleEnv::SanitizedActions)
      .def("resolved_config", &SingleEnv::ResolvedConfig)
      .def("close", &SingleEnv::Close);

  py::class_<PyBatchedEnv>(m, "BatchedEnv",
                           "E envs stepped together into C++-owned buffers (C++ side of "
                           "counterswarm.VectorEnv).")
      .def(py::init<const std::string&, const py::object&, int, uint64_t, int>(), py::arg("name"),
           py::arg("config") = py::none(), py::arg("num_envs") = 1, py::arg("seed") = 0,
           py::arg("num_threads") = 1)
      .def_property_readonly("spec", [](const PyBatchedEnv& e) { return SpecDict(e.spec()); })
      .def_property_readonly("num_envs", &PyBatchedEnv::num_envs)
      .def_property_readonly("num_threads", &PyBatchedEnv::num_threads)
      .def_property_readonly("name", &PyBatchedEnv::name)
      .def_property_readonly("closed", &PyBatchedEnv::closed)
      .def("reset", &PyBatchedEnv::Reset, py::arg("seed") = py::none(),
           "Resets every env (seed: env e restarts as Rng(seed, e)); fills the buffers.")
      .def("step", &PyBatchedEnv::Step, py::arg("actions"),
           "Steps every env with float32 (num_envs, agents, action_dim) actions (GIL released); "
           "finished envs auto-reset (same step).")
      .def("obs", [](py::object self, int f) { return PyBatchedEnv::ObsView(self, f, false); },
           py::arg("field"), "Zero-copy view of field `field`'s buffer (num_envs, agents, *shape).")
      .def("final_obs", [](py::object self, int f) { return PyBatchedEnv::ObsView(self, f, true); },
           py::arg("field"), "Zero-copy view of the last observations of episodes that ended this step.")
      .def("rewards", [](py::object self) { return PyBatchedEnv::Rewards(self); },
           "Zero-copy view of the rewards (num_envs, agents).")
      .def("terminated", [](py::object self) { return PyBatchedEnv::Flags(self, false); })
      .def("truncated", [](py::object self) { return PyBatchedEnv::Flags(self, true); })
      .def("take_finished_episodes", &PyBatchedEnv::TakeFinishedEpisodes)
      .def("state_hash", &PyBatchedEnv::StateHash)
      .def("env_state_hash", &PyBatchedEnv::EnvStateHash, py::arg("env"))
      .def("sanitized_actions", &PyBatchedEnv::SanitizedActions)
      .def("close", &PyBatchedEnv::Close);

  py::class_<world::WorldSnapshot>(m, "WorldSnapshot",
                                   "Everything that changes in a world (World.snapshot()).");

  py::class_<PyWorld>(m, "World", "The flight simulator (C++ side of counterswarm.World).")
      .def(py::init<const py::object&, const std::optional<std::string>&, std::optional<uint64_t>, int>(),
           py::arg("settings") = py::none(), py::arg("map") = py::none(),
           py::arg("seed") = py::none(), py::arg("num_threads") = 0)
      .def_property_readonly("num_drones", [](PyWorld& w) { return w.w().num_drones(); })
      .def_property_readonly("tick", [](PyWorld& w) { return w.w().tick(); })
      .def_property_readonly("time_s", [](PyWorld& w) { return w.w().time_s(); })
      .def_property_readonly("tick_s", [](PyWorld& w) { return w.w().tick_s(); })
      .def("drone_names", [](PyWorld& w) {
        std::vector<std::string> n;
        for (int i = 0; i < w.w().num_drones(); ++i) n.push_back(w.w().name(i));
        return n;
      })
      .def("drone_index", [](PyWorld& w, py::object d) { return w.Drone(d); })
      .def("ticks_of", &PyWorld::TicksOf, py::arg("duration_s"))
      .def("step", &PyWorld::Step, py::arg("ticks") = 1)
      .def("reset", &PyWorld::Reset)
      .def("snapshot", [](PyWorld& w) { return w.w().Snapshot(); })
      .def("restore", [](PyWorld& w, const world::WorldSnapshot& s) { Command([&] { w.w().Restore(s); }); })
      .def("state_hash", [](PyWorld& w) { return w.w().StateHash(); })
      .def("events", [](PyWorld& w) {
        py::list out;
        for (const auto& e : w.w().events()) {
          py::dict d;
          d["kind"] = std::string(world::EventKindName(e.kind));
          d["drone"] = e.drone;
          d["tick"] = e.tick;
          d["time_s"] = e.time_s;
          d["impact_speed_mps"] = e.impact_speed_mps;
          d["box_index"] = e.box_index;
          d["other_drone"] = e.other_drone;
          out.append(d);
        }
        return out;
      })
      .def("get_state", [](PyWorld& w, py::object d) { return StateDict(w.w().Sense(w.Drone(d))); },
           py::arg("drone") = 0)
      .def("command_done", [](PyWorld& w, py::object d) { return w.w().CommandDone(w.Drone(d)); },
           py::arg("drone") = 0)
      .def("set_motors", [](PyWorld& w, py::object d, double a, double b, double c, double e) {
        Command([&] { w.w().SetMotors(w.Drone(d), a, b, c, e); });
      })
      .def("set_attitude_throttle", [](PyWorld& w, py::object d, double r, double p, double y, double t) {
        Command([&] { w.w().SetAttitudeThrottle(w.Drone(d), r, p, y, t); });
      })
      .def("set_rates_throttle", [](PyWorld& w, py::object d, double r, double p, double y, double t) {
        Command([&] { w.w().SetRatesThrottle(w.Drone(d), r, p, y, t); });
      })
      .def("set_velocity_headless", [](PyWorld& w, py::object d, py::object v, double yaw) {
        Command([&] { w.w().SetVelocityHeadless(w.Drone(d), ToVec3(v, "velocity"), yaw); });
      })
      .def("set_velocity_yaw_rate", [](PyWorld& w, py::object d, py::object v, double rate) {
        Command([&] { w.w().SetVelocityYawRate(w.Drone(d), ToVec3(v, "velocity"), rate); });
      })
      .def("move_to", [](PyWorld& w, py::object d, py::object p, double speed, std::optional<double> yaw) {
        Command([&] {
          if (yaw) {
            w.w().MoveToWithYaw(w.Drone(d), ToVec3(p, "position"), speed, *yaw);
          } else {
            w.w().MoveTo(w.Drone(d), ToVec3(p, "position"), speed);
          }
        });
      })
      .def("set_altitude", [](PyWorld& w, py::object d, double z) { Command([&] { w.w().SetAltitude(w.Drone(d), z); }); })
      .def("rotate_to_yaw", [](PyWorld& w, py::object d, double y) { Command([&] { w.w().RotateToYaw(w.Drone(d), y); }); })
      .def("hover", [](PyWorld& w, py::object d) { Command([&] { w.w().Hover(w.Drone(d)); }); })
      .def("takeoff", [](PyWorld& w, py::object d) { Command([&] { w.w().Takeoff(w.Drone(d)); }); })
      .def("land", [](PyWorld& w, py::object d) { Command([&] { w.w().Land(w.Drone(d)); }); })
      .def("place", [](PyWorld& w, py::object d, py::object p, double yaw, bool airborne) {
        Command([&] { w.w().PlaceDrone(w.Drone(d), ToVec3(p, "position"), yaw, airborne); });
      })
      .def("spawn_in_regions", [](PyWorld& w, const std::vector<py::dict>& regions, double sep,
                                  std::vector<int> ids) {
        std::vector<world::SpawnRegion> rs;
        for (const auto& r : regions) {
          world::SpawnRegion s;
          s.min_W = ToVec3(r["min"], "region min");
          s.max_W = ToVec3(r["max"], "region max");
          if (r.contains("yaw")) {
            auto y = r["yaw"].cast<std::vector<double>>();
            if (y.size() != 2) ThrowValue("region yaw must be [min, max] radians");
            s.yaw_min_rad = y[0];
            s.yaw_max_rad = y[1];
          }
          rs.push_back(s);
        }
        Command([&] { w.w().SpawnInRegions(rs, sep, ids); });
      })
      .def("camera", [](PyWorld& w, py::object d, std::optional<py::dict> cfg) {
        const int i = w.Drone(d);
        world::CameraConfig cam;
        if (static_cast<size_t>(i) < w.settings().vehicles.size()) cam = w.settings().vehicles[i].camera;
        if (cfg) {
          std::string src;
          toml::table t = ConfigTable(*cfg, &src);
          cam = ConfigCall([&] { return config::FromTable<world::CameraConfig>(t, "camera"); });
        }
        world::CameraImage img;
        {
          py::gil_scoped_release nogil;
          w.w().RenderCamera(i, cam, &img);
        }
        py::array_t<float> depth({img.height, img.width});
        std::memcpy(depth.mutable_data(), img.depth_m.data(), sizeof(float) * img.depth_m.size());
        py::array_t<uint16_t> seg({img.height, img.width});
        std::memcpy(seg.mutable_data(), img.segmentation.data(), sizeof(uint16_t) * img.segmentation.size());
        return py::make_tuple(depth, seg);
      }, py::arg("drone") = 0, py::arg("camera") = py::none());

}
