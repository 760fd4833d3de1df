#include "counterswarm/comms/pdr.h"

#include <algorithm>
#include <cmath>

namespace counterswarm::comms {

double FriisRssi_dBm(double d_m, double tx_dbm, double extra_loss_db) {
  const double d = std::max(d_m, 0.01);
  return tx_dbm - kFriisLoss1m_dB - 20.0 * std::log10(d) - extra_loss_db;
}

double PdrFromRssi(double rssi_dbm) {
  // Branch-free (the RSSI of random links is unpredictable, and mispredicted clipping
  // branches dominated the link cost): clamp the table coordinate to [0, 18] (NaN -> 0),
  // then interpolate linearly; the end knots give exactly 0 and 1.
  constexpr int kLast = static_cast<int>(kPdrTable.size()) - 1;  // 18
  double x = rssi_dbm - kPdrZeroRssi_dBm;
  x = std::max(0.0, x);                         // maxsd: NaN -> 0
  x = std::min(static_cast<double>(kLast), x);  // minsd
  int i = static_cast<int>(x);
  i = i < kLast - 1 ? i : kLast - 1;
  const double f = x - i;
  return kPdrTable[i] + f * (kPdrTable[i + 1] - kPdrTable[i]);
}

double FriisDistanceForRssi_m(double rssi_dbm, double tx_dbm, double extra_loss_db) {
  return std::pow(10.0, (tx_dbm - kFriisLoss1m_dB - extra_loss_db - rssi_dbm) / 20.0);
}

}  // namespace counterswarm::comms
