#include "counterswarm/world/sensors/gps.h"

#include <cmath>
#include <numbers>

namespace counterswarm::world::sensors {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

GpsFix FixOf(const GpsParams& p, double eph) {
  return eph <= p.eph_min_3d ? GpsFix::kFix3D : eph <= p.eph_min_2d ? GpsFix::kFix2D : GpsFix::kNoFix;
}

// GpsSimple::addOutputToDelayLine, plus the position and velocity noise.
GpsReading Sample(const GpsParams& p, const SensorTruth& truth, double eph, double epv,
                  Rng& rng) {
  GpsReading r;
  r.time_s = truth.time_s;
  const double sh = p.position_noise_scale * eph, sv = p.position_noise_scale * epv;
  const double ne = rng.Normal(), nn = rng.Normal(), nu = rng.Normal();
  r.p_W = truth.p_W + Eigen::Vector3d(ne * sh, nn * sh, nu * sv);
  const double ve = rng.Normal(), vn = rng.Normal(), vu = rng.Normal();
  r.v_W = truth.v_W + Eigen::Vector3d(ve, vn, vu) * p.velocity_noise_sigma;
  r.geo = EnuToGeodetic(r.p_W, truth.origin);
  r.eph_m = eph;
  r.epv_m = epv;
  r.fix = FixOf(p, eph);
  r.valid = true;
  return r;
}

}  // namespace

GeoPoint EnuToGeodetic(const Eigen::Vector3d& p_W, const GeoPoint& origin) {
  // NED x = north = ENU y, NED y = east = ENU x, altitude = origin + up.
  const double x_rad = p_W.y() / kEarthRadiusM;
  const double y_rad = p_W.x() / kEarthRadiusM;
  const double c = std::sqrt(x_rad * x_rad + y_rad * y_rad);
  GeoPoint g;
  g.altitude_m = origin.altitude_m + p_W.z();
  if (c < 1e-20) {  // AirSim: Utils::isApproximatelyZero(c)
    g.latitude_deg = origin.latitude_deg;
    g.longitude_deg = origin.longitude_deg;
    return g;
  }
  const double lat0 = origin.latitude_deg * kDeg, lon0 = origin.longitude_deg * kDeg;
  const double sin_lat0 = std::sin(lat0), cos_lat0 = std::cos(lat0);
  const double sin_c = std::sin(c), cos_c = std::cos(c);
  const double lat = std::asin(cos_c * sin_lat0 + (x_rad * sin_c * cos_lat0) / c);
  const double lon =
      lon0 + std::atan2(y_rad * sin_c, c * cos_lat0 * cos_c - x_rad * sin_lat0 * sin_c);
  g.latitude_deg = lat / kDeg;
  g.longitude_deg = lon / kDeg;
  return g;
}

GpsReading TrueGps(const SensorTruth& truth) {
  GpsReading r;
  r.time_s = truth.time_s;
  r.p_W = truth.p_W;
  r.v_W = truth.v_W;
  r.geo = EnuToGeodetic(truth.p_W, truth.origin);
  r.eph_m = 0.0;
  r.epv_m = 0.0;
  r.fix = GpsFix::kFix3D;
  r.valid = true;
  return r;
}

void InitGps(const GpsParams& params, int64_t tick_ns, GpsState* state) {
  state->pipe.Init(params.update_latency, tick_ns);
}

void ResetGps(const GpsParams& p, const SensorTruth& truth, int64_t now_ns, bool hot, Rng& rng,
              GpsState* s) {
  if (hot) {
    s->eph.Reset(p.eph_final, p.eph_final);
    s->epv.Reset(p.epv_final, p.epv_final);
    s->pipe.ResetHot(now_ns, p.update_frequency,
                     Sample(p, truth, s->eph.output, s->epv.output, rng));
  } else {
    // FirstOrderFilter::initialize(time constant, input = final, output = initial).
    s->eph.Reset(p.eph_final, p.eph_initial);
    s->epv.Reset(p.epv_final, p.epv_initial);
    s->pipe.ResetCold(now_ns, p.update_frequency, p.startup_delay,
                      Sample(p, truth, s->eph.output, s->epv.output, rng));
  }
}

void UpdateGps(const GpsParams& p, const SensorTruth& truth, int64_t now_ns, double dt_s,
               Rng& rng, GpsState* s) {
  s->eph.Step(p.eph_time_constant, dt_s);
  s->epv.Step(p.epv_time_constant, dt_s);
  s->pipe.Update(now_ns, [&] { return Sample(p, truth, s->eph.output, s->epv.output, rng); });
}

void FlushGps(const GpsParams& p, const SensorTruth& truth, int64_t now_ns, Rng& rng,
              GpsState* s) {
  s->pipe.Flush(now_ns, Sample(p, truth, s->eph.output, s->epv.output, rng), s->pipe.output.valid);
}

}  // namespace counterswarm::world::sensors
