#include "counterswarm/world/settings.h"

#include <cmath>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/world/config_file.h"

namespace counterswarm::world {

void VehicleSettings::Validate() const {
  ThrowUnless(!name.empty(), "vehicle name must not be empty");
  ThrowUnless(!airframe.empty(), "vehicle '{}': airframe must not be empty", name);
  for (double x : start_m) {
    ThrowUnless(std::isfinite(x), "vehicle '{}': start_m must be finite numbers", name);
  }
  ThrowUnless(std::isfinite(start_yaw_deg) && std::abs(start_yaw_deg) <= 360,
              "vehicle '{}': start_yaw_deg must be in [-360, 360] deg, got {}", name,
              start_yaw_deg);
  camera.Validate();
}

void WorldSettings::Validate() const {
  ThrowUnless(threads >= 1 && threads <= 256, "threads must be in [1, 256], got {}", threads);
  map.Validate();
  physics.Validate();
  control.Validate();
  sensors.Validate();
  ThrowUnless(vehicles.size() <= 100000, "at most 100000 vehicles, got {}", vehicles.size());
  for (size_t i = 0; i < vehicles.size(); ++i) {
    try {
      vehicles[i].Validate();
    } catch (const Error& e) {
      throw Error("vehicles[" + std::to_string(i) + "]: " + e.what());
    }
  }
}

WorldSettings LoadWorldSettings(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides) {
  return LoadConfigFile<WorldSettings>(path, overrides);
}

}  // namespace counterswarm::world
