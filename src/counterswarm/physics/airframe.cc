#include "counterswarm/physics/airframe.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/ranges.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/data_dir.h"
#include "counterswarm/math/eigen_config.h"
#include "counterswarm/math/rotations.h"

namespace counterswarm::physics {

namespace {

// The file schema (docs/physics.md, "Airframe files"). Zero means "not given" where noted.
struct BodySection {
  double mass_kg = 0;                      // total mass incl. motors
  std::array<double, 3> box_m = {0, 0, 0};  // body box x, y, z
  double motor_mass_kg = 0;                // each of the four motors (point masses at the rotors)
  std::array<double, 3> inertia_kgm2 = {0, 0, 0};  // diagonal override; 0 = derive
  double collision_radius_m = 0;           // 0 = arm length + propeller radius
  double ground_clearance_m = 0;           // 0 = box z / 2
  template <class V>
  void Visit(V& v) {
    v("mass_kg", mass_kg);
    v("box_m", box_m);
    v("motor_mass_kg", motor_mass_kg);
    v("inertia_kgm2", inertia_kgm2);
    v("collision_radius_m", collision_radius_m);
    v("ground_clearance_m", ground_clearance_m);
  }
};

struct RotorsSection {
  std::string layout = "quad_x";
  double arm_length_m = 0;
  double z_offset_m = 0;
  std::string thrust_model = "linear";
  double thrust_coefficient = 0;   // C_T
  double power_coefficient = 0;    // C_P
  double propeller_diameter_m = 0;
  double kf_n_per_rpm2 = 0;        // alternative to C_T: thrust = kf rpm²
  double km_nm_per_rpm2 = 0;       // alternative to C_P: torque = km rpm²
  double max_rpm = 0;
  double thrust_to_weight = 0;     // alternative to max_rpm
  template <class V>
  void Visit(V& v) {
    v("layout", layout);
    v("arm_length_m", arm_length_m);
    v("z_offset_m", z_offset_m);
    v("thrust_model", thrust_model);
    v("thrust_coefficient", thrust_coefficient);
    v("power_coefficient", power_coefficient);
    v("propeller_diameter_m", propeller_diameter_m);
    v("kf_n_per_rpm2", kf_n_per_rpm2);
    v("km_nm_per_rpm2", km_nm_per_rpm2);
    v("max_rpm", max_rpm);
    v("thrust_to_weight", thrust_to_weight);
  }
};

struct MotorSection {
  double tau_s = 0.005;
  std::string reaction_torque = "command";  // "command" (AirSim) or "motor" (lagged)
  template <class V>
  void Visit(V& v) {
    v("tau_s", tau_s);
    v("reaction_torque", reaction_torque);
  }
};

struct AeroSection {
  double air_density_kgm3 = 1.225;
  std::string drag_model = "airsim";      // "airsim" or "rotor_discs"
  double linear_drag_coefficient = 0.325;
  bool rotor_disk_drag = true;
  double propeller_height_m = 0.01;       // AirSim RotorParams::propeller_height
  double drag_min_speed_mps = 0.1;        // AirSim FastPhysicsEngine::kDragMinVelocity
  template <class V>
  void Visit(V& v) {
    v("air_density_kgm3", air_density_kgm3);
    v("drag_model", drag_model);
    v("linear_drag_coefficient", linear_drag_coefficient);
    v("rotor_disk_drag", rotor_disk_drag);
    v("propeller_height_m", propeller_height_m);
    v("drag_min_speed_mps", drag_min_speed_mps);
  }
};

struct AirframeFile {
  std::string name;
  std::string description;
  double gravity_mps2 = 9.81;
  BodySection body;
  RotorsSection rotors;
  MotorSection motor;
  AeroSection aero;
  template <class V>
  void Visit(V& v) {
    v("name", name);
    v("description", description);
    v("gravity_mps2", gravity_mps2);
    v.Section("body", body);
    v.Section("rotors", rotors);
    v.Section("motor", motor);
    v.Section("aero", aero);
  }
  void Validate() const {}
};

// Error "file:line: key: message" for a key of the parsed table (line of the key if present).
class Checker {
 public:
  Checker(const toml::table& t, std::string source) : t_(t), source_(std::move(source)) {}
  template <typename... Args>
  void Require(bool cond, const char* key, fmt::format_string<Args...> f, Args&&... args) const {
    if (cond) return;
    const toml::node* node = t_.at_path(key).node();
    throw Error(fmt::format("{}airframe key '{}': {}{}", config::Where(source_, node), key,
                            fmt::format(f, std::forward<Args>(args)...),
                            node ? "" : " (key missing)"));
  }
  bool Has(const char* key) const { return t_.at_path(key).node() != nullptr; }

 private:
  const toml::table& t_;
  std::string source_;
};

bool Positive(double x) { return std::isfinite(x) && x > 0; }

QuadrotorParams Build(const AirframeFile& f, const Checker& c) {
  const BodySection& b = f.body;
  const RotorsSection& r = f.rotors;
  c.Require(!f.name.empty(), "name", "must be a non-empty string");
  c.Require(Positive(f.gravity_mps2), "gravity_mps2", "must be > 0 m/s², got {}", f.gravity_mps2);
  c.Require(Positive(b.mass_kg), "body.mass_kg", "must be > 0 kg, got {}", b.mass_kg);
  for (double x : b.box_m) c.Require(std::isfinite(x) && x >= 0, "body.box_m", "sizes must be >= 0 m");
  c.Require(std::isfinite(b.motor_mass_kg) && b.motor_mass_kg >= 0 && 4 * b.motor_mass_kg < b.mass_kg,
            "body.motor_mass_kg", "must be >= 0 and 4 motors must weigh less than body.mass_kg ({} kg), got {}",
            b.mass_kg, b.motor_mass_kg);
  c.Require(r.layout == "quad_x", "rotors.layout", "only 'quad_x' is supported, got '{}'", r.layout);
  c.Require(Positive(r.arm_length_m), "rotors.arm_length_m", "must be > 0 m, got {}", r.arm_length_m);
  c.Require(std::isfinite(r.z_offset_m), "rotors.z_offset_m", "must be finite");
  c.Require(r.thrust_model == "linear" || r.thrust_model == "quadratic", "rotors.thrust_model",
            "must be 'linear' or 'quadratic', got '{}'", r.thrust_model);
  c.Require(Positive(f.motor.tau_s) || f.motor.tau_s == 0, "motor.tau_s", "must be >= 0 s, got {}",
            f.motor.tau_s);
  c.Require(Positive(f.aero.air_density_kgm3), "aero.air_density_kgm3", "must be > 0 kg/m³, got {}",
            f.aero.air_density_kgm3);
  c.Require(std::isfinite(f.aero.linear_drag_coefficient) && f.aero.linear_drag_coefficient >= 0,
            "aero.linear_drag_coefficient", "must be >= 0, got {}", f.aero.linear_drag_coefficient);
  c.Require(f.aero.drag_model == "airsim" || f.aero.drag_model == "rotor_discs", "aero.drag_model",
            "must be 'airsim' or 'rotor_discs', got '{}'", f.aero.drag_model);
  c.Require(std::isfinite(f.aero.propeller_height_m) && f.aero.propeller_height_m >= 0,
            "aero.propeller_height_m", "must be >= 0 m, got {}", f.aero.propeller_height_m);
  c.Require(std::isfinite(f.aero.drag_min_speed_mps) && f.aero.drag_min_speed_mps >= 0,
            "aero.drag_min_speed_mps", "must be >= 0 m/s, got {}", f.aero.drag_min_speed_mps);
  c.Require(f.motor.reaction_torque == "command" || f.motor.reaction_torque == "motor",
            "motor.reaction_torque", "must be 'command' (AirSim) or 'motor' (lagged), got '{}'",
            f.motor.reaction_torque);

  // Rotor law: thrust = kf rpm², torque = km rpm², from C_T/C_P (with rho, D) or given directly.
  const bool coeff = c.Has("rotors.thrust_coefficient") || c.Has("rotors.power_coefficient");
  const bool direct = c.Has("rotors.kf_n_per_rpm2") || c.Has("rotors.km_nm_per_rpm2");
  c.Require(coeff != direct, coeff ? "rotors.kf_n_per_rpm2" : "rotors.thrust_coefficient",
            "give either thrust_coefficient + power_coefficient + propeller_diameter_m, or "
            "kf_n_per_rpm2 + km_nm_per_rpm2, not both or neither");
  double kf = 0, km = 0;
  const double rho = f.aero.air_density_kgm3;
  if (coeff) {
    c.Require(Positive(r.thrust_coefficient), "rotors.thrust_coefficient", "must be > 0, got {}",
              r.thrust_coefficient);
    c.Require(Positive(r.power_coefficient), "rotors.power_coefficient", "must be > 0, got {}",
              r.power_coefficient);
    c.Require(Positive(r.propeller_diameter_m), "rotors.propeller_diameter_m", "must be > 0 m, got {}",
              r.propeller_diameter_m);
    const double D = r.propeller_diameter_m;
    // T = C_T rho n² D⁴ and Q = C_P rho n² D⁵ / (2 pi), n in rev/s = rpm / 60.
    kf = r.thrust_coefficient * rho * std::pow(D, 4) / 3600.0;
    km = r.power_coefficient * rho * std::pow(D, 5) / (2.0 * math::kPi * 3600.0);
  } else {
    c.Require(Positive(r.kf_n_per_rpm2), "rotors.kf_n_per_rpm2", "must be > 0, got {}", r.kf_n_per_rpm2);
    c.Require(Positive(r.km_nm_per_rpm2), "rotors.km_nm_per_rpm2", "must be > 0, got {}", r.km_nm_per_rpm2);
    kf = r.kf_n_per_rpm2;
    km = r.km_nm_per_rpm2;
  }
  const bool has_rpm = c.Has("rotors.max_rpm"), has_tw = c.Has("rotors.thrust_to_weight");
  c.Require(has_rpm != has_tw, "rotors.max_rpm", "give exactly one of max_rpm and thrust_to_weight");
  double max_rpm = r.max_rpm;
  if (has_rpm) {
    c.Require(Positive(r.max_rpm), "rotors.max_rpm", "must be > 0 rev/min, got {}", r.max_rpm);
  } else {
    c.Require(Positive(r.thrust_to_weight), "rotors.thrust_to_weight", "must be > 0, got {}",
              r.thrust_to_weight);
    max_rpm = std::sqrt(r.thrust_to_weight * b.mass_kg * f.gravity_mps2 / (4.0 * kf));
  }

  QuadrotorParams p;
  p.name = f.name;
  p.mass_kg = b.mass_kg;
  p.gravity = f.gravity_mps2;
  p.thrust_model = r.thrust_model == "linear" ? ThrustModel::kLinear : ThrustModel::kQuadratic;
  p.motor_tau_s = f.motor.tau_s;
  p.torque_from_command = f.motor.reaction_torque == "command";
  p.body_box_B = Eigen::Vector3d(b.box_m[0], b.box_m[1], b.box_m[2]);

  // QuadX: 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW.
  const double a = r.arm_length_m / std::sqrt(2.0);
  const double xs[4] = {a, -a, a, -a}, ys[4] = {-a, a, a, -a};
  const int spins[4] = {1, 1, -1, -1};
  for (int i = 0; i < kNumRotors; ++i) {
    Rotor& rot = p.rotors[i];
    rot.p_BR = Eigen::Vector3d(xs[i], ys[i], r.z_offset_m);
    rot.spin = spins[i];
    rot.max_rpm = max_rpm;
    rot.max_thrust_n = kf * max_rpm * max_rpm;
    rot.max_torque_nm = km * max_rpm * max_rpm;
  }

  // Inertia: solid box (mass less motors) + point-mass motors at the rotor hubs.
  if (c.Has("body.inertia_kgm2")) {
    for (double x : b.inertia_kgm2) c.Require(Positive(x), "body.inertia_kgm2", "entries must be > 0 kg·m²");
    p.I_B = Eigen::Vector3d(b.inertia_kgm2[0], b.inertia_kgm2[1], b.inertia_kgm2[2]).asDiagonal();
  } else {
    const double mb = b.mass_kg - 4 * b.motor_mass_kg;
    const double bx = b.box_m[0], by = b.box_m[1], bz = b.box_m[2];
    Eigen::Matrix3d I = Eigen::Vector3d(mb / 12 * (by * by + bz * bz), mb / 12 * (bx * bx + bz * bz),
                                        mb / 12 * (bx * bx + by * by)).asDiagonal();
    for (const Rotor& rot : p.rotors) {
      const Eigen::Vector3d& q = rot.p_BR;
      I += b.motor_mass_kg * (q.squaredNorm() * Eigen::Matrix3d::Identity() - q * q.transpose());
    }
    p.I_B = I;
    c.Require(I.diagonal().minCoeff() > 0, "body.box_m",
              "derived inertia is not positive; give a body box or body.inertia_kgm2");
  }

  const double prop_r = c.Has("rotors.propeller_diameter_m") ? 0.5 * r.propeller_diameter_m : 0.0;
  p.collision_radius_m = b.collision_radius_m > 0 ? b.collision_radius_m : r.arm_length_m + prop_r;
  p.ground_clearance_m = b.ground_clearance_m > 0 ? b.ground_clearance_m : 0.5 * b.box_m[2];
  c.Require(p.ground_clearance_m > 0, "body.ground_clearance_m",
            "must be > 0 m (or give body.box_m with a height)");

  // Drag faces (physics/aero.h). Body box faces: front/back b_y b_z, left/right b_x b_z,
  // top/bottom b_x b_y. AirSim (MultiRotorPhysicsBody::createDragVertices) lumps the rotors
  // into them: per rotor pi D^2 ("propeller_area") on z and pi D h ("propeller_xsection") on
  // x and y. rotor_discs puts a face pair per axis at each hub instead: the disc pi D^2 / 4
  // on z and the edge-on disc D h on x and y.
  c.Require(!(c.Has("aero.rotor_disk_drag") && f.aero.rotor_disk_drag) || prop_r > 0, "aero.rotor_disk_drag",
            "true needs rotors.propeller_diameter_m (rotor faces are sized from D)");
  const double bx = b.box_m[0], by = b.box_m[1], bz = b.box_m[2];
  const double D = 2 * prop_r, h = f.aero.propeller_height_m;
  const double rotors = f.aero.rotor_disk_drag && prop_r > 0 ? kNumRotors : 0.0;
  p.air_density = rho;
  p.linear_drag_coefficient = f.aero.linear_drag_coefficient;
  p.drag_min_speed_mps = f.aero.drag_min_speed_mps;
  p.drag_area_B = Eigen::Vector3d(by * bz, bx * bz, bx * by);
  if (f.aero.drag_model == "airsim") {
    p.drag_model = DragModel::kAirSim;
    p.drag_area_B += rotors * Eigen::Vector3d(math::kPi * D * h, math::kPi * D * h, math::kPi * D * D);
  } else {
    p.drag_model = DragModel::kRotorDiscs;
    p.rotor_face_area_xy = rotors > 0 ? D * h : 0.0;
    p.rotor_face_area_z = rotors > 0 ? 0.25 * math::kPi * D * D : 0.0;
  }

  // Derived checks: it must be able to fly.
  c.Require(ThrustToWeight(p) > 1.0, has_rpm ? "rotors.max_rpm" : "rotors.thrust_to_weight",
            "the rotors cannot lift the airframe (thrust-to-weight {:.3f} <= 1)", ThrustToWeight(p));
  return p;
}

}  // namespace

QuadrotorParams ParseAirframe(const std::string& text, const std::string& source) {
  const toml::table t = config::ParseToml(text, source);
  const AirframeFile f = config::FromTable<AirframeFile>(t, source);
  return Build(f, Checker(t, source));
}

QuadrotorParams LoadAirframe(const std::filesystem::path& path) {
  const toml::table t = config::ParseTomlFile(path);
  const AirframeFile f = config::FromTable<AirframeFile>(t, path.string());
  return Build(f, Checker(t, path.string()));
}

std::filesystem::path AirframeDir() { return DataDir() / "airframes"; }

QuadrotorParams LoadAirframeByName(const std::string& name) {
  const std::filesystem::path dir = AirframeDir();
  const std::filesystem::path path = dir / (name + ".toml");
  bool safe = !name.empty() && name.find('/') == std::string::npos && name.find("..") == std::string::npos;
  if (!safe || !std::filesystem::exists(path)) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    throw Error(fmt::format("unknown airframe '{}': no file {} (available in {}: {})", name,
                            path.string(), dir.string(),
                            names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
  }
  return LoadAirframe(path);
}

namespace {
constexpr const char* kGenericQuadToml = R"(
name = "generic_quad"
[body]
mass_kg = 1.0
box_m = [0.18, 0.11, 0.04]
motor_mass_kg = 0.055
[rotors]
layout = "quad_x"
arm_length_m = 0.2275
z_offset_m = 0.025
thrust_model = "linear"
thrust_coefficient = 0.109919
power_coefficient = 0.040164
propeller_diameter_m = 0.2286
max_rpm = 6396.667
[motor]
tau_s = 0.005
reaction_torque = "command"
[aero]
air_density_kgm3 = 1.225
drag_model = "airsim"
linear_drag_coefficient = 0.325
rotor_disk_drag = true
propeller_height_m = 0.01
drag_min_speed_mps = 0.1
)";
}  // namespace

QuadrotorParams GenericQuad() {
  static const QuadrotorParams params = ParseAirframe(kGenericQuadToml, "<built-in generic_quad>");
  return params;
}

}  // namespace counterswarm::physics
