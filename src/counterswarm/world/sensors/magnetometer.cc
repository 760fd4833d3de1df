#include "counterswarm/world/sensors/magnetometer.h"

namespace counterswarm::world::sensors {

namespace {

Eigen::Vector3d FieldW(const MagnetometerParams& p) {
  return {p.field_gauss[0], p.field_gauss[1], p.field_gauss[2]};
}

// MagnetometerSimple::getOutputInternal.
MagnetometerReading Sample(const MagnetometerParams& p, const SensorTruth& truth, Rng& rng,
                           const MagnetometerState& s) {
  MagnetometerReading r;
  r.time_s = truth.time_s;
  const double nx = rng.Normal(), ny = rng.Normal(), nz = rng.Normal();
  r.field_B = (truth.q_WB.conjugate() * FieldW(p)) * p.scale_factor +
              Eigen::Vector3d(nx, ny, nz) * p.noise_sigma + s.bias;
  r.valid = true;
  return r;
}

}  // namespace

MagnetometerReading TrueMagnetometer(const MagnetometerParams& p, const SensorTruth& truth) {
  MagnetometerReading r;
  r.time_s = truth.time_s;
  r.field_B = truth.q_WB.conjugate() * FieldW(p);
  r.valid = true;
  return r;
}

void InitMagnetometer(const MagnetometerParams& params, int64_t tick_ns, MagnetometerState* state) {
  state->pipe.Init(params.update_latency, tick_ns);
}

void ResetMagnetometer(const MagnetometerParams& p, const SensorTruth& truth, int64_t now_ns,
                       bool hot, Rng& rng, MagnetometerState* s) {
  // RandomVectorR(-noise_bias, noise_bias).next().
  const double bx = rng.Uniform(-p.noise_bias, p.noise_bias);
  const double by = rng.Uniform(-p.noise_bias, p.noise_bias);
  const double bz = rng.Uniform(-p.noise_bias, p.noise_bias);
  s->bias = Eigen::Vector3d(bx, by, bz);
  const MagnetometerReading first = Sample(p, truth, rng, *s);
  if (hot) {
    s->pipe.ResetHot(now_ns, p.update_frequency, first);
  } else {
    s->pipe.ResetCold(now_ns, p.update_frequency, p.startup_delay, first);
  }
}

void UpdateMagnetometer(const MagnetometerParams& p, const SensorTruth& truth, int64_t now_ns,
                        Rng& rng, MagnetometerState* s) {
  s->pipe.Update(now_ns, [&] { return Sample(p, truth, rng, *s); });
}

void FlushMagnetometer(const MagnetometerParams& p, const SensorTruth& truth, int64_t now_ns,
                       Rng& rng, MagnetometerState* s) {
  s->pipe.Flush(now_ns, Sample(p, truth, rng, *s), s->pipe.output.valid);
}

}  // namespace counterswarm::world::sensors
