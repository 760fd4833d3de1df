#include "counterswarm/comms/pdr.h"

#include <algorithm>
#include <cmath>

namespace counterswarm::comms {

double FriisRssi_dBm(double d_m, double tx_dbm, double extra_loss_db) {
  const double d = std::max(d_m, 0.01);
  return tx_dbm - kFriisLoss1m_dB - 20.0 * std::log10(d) - extra_loss_db;
}

double PdrFromRssi(double rssi_dbm) {
  if (!(rssi_dbm > kPdrZeroRssi_dBm)) return 0.0;  // also NaN
  if (rssi_dbm >= kPdrOneRssi_dBm) return 1.0;
  const double x = rssi_dbm - kPdrZeroRssi_dBm;  // in (0, 18)
  const int i = std::min(static_cast<int>(x), static_cast<int>(kPdrTable.size()) - 2);
  const double f = x - i;
  return kPdrTable[i] + f * (kPdrTable[i + 1] - kPdrTable[i]);
}

double FriisDistanceForRssi_m(double rssi_dbm, double tx_dbm, double extra_loss_db) {
  return std::pow(10.0, (tx_dbm - kFriisLoss1m_dB - extra_loss_db - rssi_dbm) / 20.0);
}

}  // namespace counterswarm::comms
