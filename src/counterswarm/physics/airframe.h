// Airframes as data: data/airframes/<name>.toml describe a quadrotor by its physical
// constants (mass, body box, motor masses, arm length, rotor coefficients); the loader
// derives the model (inertia, max thrust and torque per rotor, drag faces)
// and validates it. docs/physics.md lists every key. Errors name file, key and line.
#pragma once

#include <filesystem>
#include <string>

#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::physics {

/// Loads and validates an airframe file. Throws counterswarm::Error naming the file, the
/// key and its line (syntax errors, unknown keys, wrong types, out-of-range values).
QuadrotorParams LoadAirframe(const std::filesystem::path& path);

/// Parses airframe TOML text; `source` names it in error messages.
QuadrotorParams ParseAirframe(const std::string& text, const std::string& source);

/// Directory holding airframes: DataDir()/airframes (common/data_dir.h: $COUNTERSWARM_DATA_DIR,
/// else <prefix>/share/counterswarm next to an installed binary, else the source tree's data/).
std::filesystem::path AirframeDir();

/// Loads AirframeDir()/<name>.toml ("generic_quad", "crazyflie2", "racer"); an unknown
/// name is an error that lists the available ones.
QuadrotorParams LoadAirframeByName(const std::string& name);

/// AirSim's generic quad built in code from the same constants as
/// data/airframes/generic_quad.toml (no file access; for tests and defaults).
QuadrotorParams GenericQuad();

}  // namespace counterswarm::physics
