// GNSS receiver, as AirSim's GpsSimple (AirLib/include/sensors/gps/GpsSimple.hpp): the
// reported accuracies eph/epv converge from eph_initial/epv_initial to eph_final/epv_final
// through first-order filters (time constants eph/epv_time_constant, stepped every world
// tick), the fix type follows eph (<= eph_min_3d: 3-D, <= eph_min_2d: 2-D, else none), and
// samples pass the sample pipeline (sample_pipeline.h: update_frequency, startup_delay,
// update_latency). Unlike AirSim, whose position and velocity are exact, each sample adds
// white noise: position sigma = position_noise_scale * eph (east, north) and
// position_noise_scale * epv (up), velocity sigma = velocity_noise_sigma per axis (drawn in
// the order pE, pN, pU, vE, vN, vU). Latitude/longitude come from the (noisy) ENU position
// by AirSim's EarthUtils::nedToGeodetic around the origin geopoint.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "counterswarm/common/rng.h"
#include "counterswarm/world/sensors/first_order_filter.h"
#include "counterswarm/world/sensors/sample_pipeline.h"
#include "counterswarm/world/sensors/sensor_params.h"
#include "counterswarm/world/sensors/sensor_truth.h"

namespace counterswarm::world::sensors {

/// AirSim's GnssFixType values.
enum class GpsFix : int { kNoFix = 0, kFix2D = 2, kFix3D = 3 };

/// AirSim's getGpsData (GnssReport + is_valid).
struct GpsReading {
  double time_s = 0.0;                            // s, when sampled (latency before output)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m, position (ENU, world frame)
  GeoPoint geo;                                   // the same position, geodetic
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s, velocity (ENU)
  double eph_m = 0.0;                             // m, reported horizontal accuracy
  double epv_m = 0.0;                             // m, reported vertical accuracy
  GpsFix fix = GpsFix::kNoFix;
  bool valid = false;  // false until the first sample comes out of the pipeline
};

struct GpsState {
  FirstOrderFilter eph, epv;
  SamplePipeline<GpsReading> pipe;
};

/// ENU offset from `origin` -> geodetic point (AirSim's EarthUtils::nedToGeodetic, an
/// azimuthal equidistant projection on a sphere of radius kEarthRadiusM).
GeoPoint EnuToGeodetic(const Eigen::Vector3d& p_W, const GeoPoint& origin);

/// The ideal GPS: ground truth of this tick, eph = epv = 0, 3-D fix.
GpsReading TrueGps(const SensorTruth& truth);
/// Sizes the delay line (once per world; tick_ns = the world tick).
void InitGps(const GpsParams& params, int64_t tick_ns, GpsState* state);
/// AirSim's reset (cold start: eph/epv at their initial values, startup delay, no output) or
/// a hot start (eph/epv converged, output valid at once with a sample of now).
void ResetGps(const GpsParams& params, const SensorTruth& truth, int64_t now_ns, bool hot,
              Rng& rng, GpsState* state);
/// One world tick of dt seconds ending at now_ns.
void UpdateGps(const GpsParams& params, const SensorTruth& truth, int64_t now_ns, double dt_s,
               Rng& rng, GpsState* state);
/// After a teleport (sample_pipeline.h Flush).
void FlushGps(const GpsParams& params, const SensorTruth& truth, int64_t now_ns, Rng& rng,
              GpsState* state);

}  // namespace counterswarm::world::sensors
