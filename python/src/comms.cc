// counterswarm._core radio and formation functions over NumPy arrays (docs/comms.md,
// docs/formation.md): the radio models' delivery probability and one round's links, and
// one line-formation trial.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/comms/link_set.h"
#include "counterswarm/comms/radio_config.h"
#include "counterswarm/comms/radio_model.h"
#include "counterswarm/env/formation/formation.h"

namespace py = pybind11;
using namespace counterswarm;

toml::table PyConfigTable(const py::object& config, std::string* source);  // module.cc

namespace {

template <class C>
C LoadConfig(const py::object& config, const char* what) {
  std::string source;
  toml::table t = PyConfigTable(config, &source);
  try {
    return config::FromTable<C>(t, what);
  } catch (const Error& e) {
    const std::string m = e.what();
    if (m.find("unknown key") != std::string::npos) throw py::key_error(m);
    throw py::value_error(m);
  }
}

std::vector<comms::Vec2> Positions(const py::array_t<double, py::array::c_style | py::array::forcecast>& p) {
  if (p.ndim() != 2 || p.shape(1) != 2) {
    throw py::value_error("positions must have shape (N, 2), got ndim " + std::to_string(p.ndim()));
  }
  std::vector<comms::Vec2> out(p.shape(0));
  for (py::ssize_t i = 0; i < p.shape(0); ++i) {
    out[i] = {p.at(i, 0), p.at(i, 1)};
    if (!out[i].allFinite()) throw py::value_error("positions[" + std::to_string(i) + "] is not finite");
  }
  return out;
}

}  // namespace

void BindComms(py::module_& m) {
  m.def("radio_delivery_probability", [](const py::object& config,
                                         py::array_t<double, py::array::forcecast> d) {
    auto cfg = LoadConfig<comms::RadioConfig>(config, "radio");
    auto model = comms::MakeRadioModel(cfg);
    py::array_t<double> out(d.request().shape);
    const double* in = d.data();
    double* o = out.mutable_data();
    for (py::ssize_t i = 0; i < d.size(); ++i) o[i] = model->DeliveryProbability(in[i]);
    return out;
  }, py::arg("config"), py::arg("distances_m"),
     "Analytic delivery probability of the radio `config` ([radio] keys) at each distance.");

  m.def("radio_links", [](const py::object& config, const py::array& positions, uint64_t round_key) {
    auto cfg = LoadConfig<comms::RadioConfig>(config, "radio");
    auto model = comms::MakeRadioModel(cfg);
    auto p = Positions(positions.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>());
    comms::LinkSet links;
    {
      py::gil_scoped_release nogil;
      model->LinksWithKey(p, round_key, &links);
    }
    const int n = static_cast<int>(p.size());
    py::array_t<int64_t> offsets(n + 1);
    py::array_t<int32_t> senders(links.num_links());
    int64_t k = 0;
    offsets.mutable_data()[0] = 0;
    for (int j = 0; j < n; ++j) {
      for (int32_t s : links.senders(j)) senders.mutable_data()[k++] = s;
      offsets.mutable_data()[j + 1] = k;
    }
    return py::make_tuple(offsets, senders);
  }, py::arg("config"), py::arg("positions"), py::arg("round_key") = 0,
     "One round's links of N agents at `positions` (N, 2): CSR (offsets (N+1,), senders): "
     "receiver j hears senders[offsets[j]:offsets[j+1]]. Same key = same links.");

  m.def("formation_trial", [](const py::object& config, uint64_t seed, const py::object& positions) {
    auto cfg = LoadConfig<env::formation::FormationConfig>(config, "formation");
    std::unique_ptr<env::formation::FormationSim> sim;
    try {
      sim = std::make_unique<env::formation::FormationSim>(cfg, seed);
      if (!positions.is_none()) {
        auto p = Positions(positions.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>());
        sim->SetPositions(p);
      }
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
    env::formation::FormationResult r;
    {
      py::gil_scoped_release nogil;
      r = sim->Run();
    }
    auto pos = sim->positions();
    py::array_t<double> final_pos({static_cast<py::ssize_t>(pos.size()), static_cast<py::ssize_t>(2)});
    for (size_t i = 0; i < pos.size(); ++i) {
      final_pos.mutable_at(i, 0) = pos[i].x();
      final_pos.mutable_at(i, 1) = pos[i].y();
    }
    py::dict d;
    d["converged"] = r.converged;
    d["rounds"] = r.rounds;
    d["ols_residual"] = r.ols_residual;
    d["orth_residual"] = r.orth_residual;
    d["mean_in_degree"] = r.mean_in_degree;
    d["links"] = r.links;
    d["positions"] = final_pos;
    return d;
  }, py::arg("config") = py::none(), py::arg("seed") = 0, py::arg("positions") = py::none(),
     "One line-formation trial (docs/formation.md keys; [radio] as `radio`): the result and "
     "the final positions.");
}
