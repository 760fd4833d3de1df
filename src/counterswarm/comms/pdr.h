// Received power and packet delivery ratio (PDR) of the BotNet case-study radios.
//
// Free-space Friis at 2.4 GHz with 0 dBm transmit power and 0 dBi antennas gives
//   Pr(d) = -40.046 - 20 log10(d / 1 m) dBm,
// where 40.046 dB = 20 log10(4 pi f / c) with f = 2.4 GHz and c = 3e8 m/s is the free-space
// loss at 1 m. The PDR of a received power comes from a table measured on 2.4 GHz motes
// (the case study's data set), interpolated piecewise linearly and clipped: PDR = 0 at or
// below -97 dBm, 1 at or above -79 dBm.
#pragma once

#include <array>

namespace counterswarm::comms {

/// Free-space loss at 1 m for 2.4 GHz (c = 3e8 m/s), dB.
inline constexpr double kFriisLoss1m_dB = 40.046;
/// Lowest tabulated RSSI (PDR = 0 at and below), dBm.
inline constexpr double kPdrZeroRssi_dBm = -97.0;
/// Highest tabulated RSSI (PDR = 1 at and above), dBm.
inline constexpr double kPdrOneRssi_dBm = -79.0;

/// The measured table: PDR at RSSI = -97, -96, ..., -79 dBm (1 dB steps, 19 entries).
inline constexpr std::array<double, 19> kPdrTable = {
    0.0000, 0.1494, 0.2340, 0.4071, 0.6359, 0.6866, 0.7476, 0.8603, 0.8702, 0.9324,
    0.9427, 0.9562, 0.9611, 0.9739, 0.9745, 0.9844, 0.9854, 0.9903, 1.0000};

/// Friis received power at distance `d_m` (m, > 0) with transmit power + antenna gains
/// `tx_dbm` (dBm) and an extra loss `extra_loss_db` (dB): tx - 40.046 - 20 log10 d - extra.
/// Distances below 1 cm are clamped to 1 cm (the far-field formula diverges at 0).
double FriisRssi_dBm(double d_m, double tx_dbm = 0.0, double extra_loss_db = 0.0);

/// PDR of a received power (dBm): piecewise-linear in the table, clipped to [0, 1].
/// NaN maps to 0.
double PdrFromRssi(double rssi_dbm);

/// Distance (m) at which the Friis power with these parameters falls to `rssi_dbm`.
double FriisDistanceForRssi_m(double rssi_dbm, double tx_dbm = 0.0, double extra_loss_db = 0.0);

}  // namespace counterswarm::comms
