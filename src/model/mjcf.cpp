// Modelling choices of the generated MJCF (why, where it is not obvious):
//  * The boom is three joints on the pelvis, slide x, slide z, hinge pitch, in that order, so
//    qpos = q of the planar model. The pelvis body sits at the world origin, hence qpos[1] is the
//    absolute height of the pitch axis and the boom z range applies to it directly.
//  * Inertials use fullinertia, exactly the description's tensors. Off-diagonal terms and y offsets
//    only create roll/yaw moments the joints cannot move along (see planar_model.hpp), so MuJoCo's
//    generalized dynamics equal the planar model's.
//  * inertiafromgeom="false": the description is the only mass source; geoms are visual or contact.
//  * Only the feet collide. Each foot is a sphere of the disc radius at the disc centre: in the
//    sagittal plane a sphere and the disc have the same profile, hence the same contact point,
//    normal and distance against the floor, and since y motion and roll are impossible on the
//    slides the difference never shows. A sphere gives one contact where a cylinder gives several
//    (cheaper, and no rocking between contact points).
//  * Actuators: ctrl is the motor voltage. The DC motor law at the joint is
//    tau = (k_t N / R) V - (k_t N)(k_e N) / R * w, so the gear is k_t N / R and the w term is the
//    joint damping (back-EMF plus gearbox viscous). Damping in the joint, unlike an explicit force,
//    is integrated implicitly by MuJoCo's Euler integrator, which keeps the tiny pitch inertia
//    stable at 0.5 ms (an explicit damping force on it diverges). A coasting (open-winding) motor
//    has no back-EMF damping; a back-end modelling that changes dof_damping at run time.
//  * Motor and gearbox friction: the viscous part is in the joint damping above, the dry part is
//    the joint's frictionloss (a constraint MuJoCo's solver keeps within +-friction, so a joint
//    with less torque than that sticks instead of creeping). The rotor's inertia x N^2 is the
//    joint's armature, as in the planar model's mass matrix. The planar model has no dry friction.
#include "model/mjcf.hpp"

#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace stride::model {
namespace {

/// Visual link thickness relative to the foot radius (only looks; nothing collides).
constexpr double kLinkRadiusPerFootRadius = 0.4;
/// The touch site is a little larger than the foot sphere: MuJoCo counts a contact when its point
/// (the middle of the penetration) lies inside the site, so the margin covers penetration depth.
constexpr double kTouchSiteScale = 1.1;

/// An XML writer that prints every double with 17 significant digits (bit-exact round trip).
class Xml {
 public:
  Xml() {
    out_.imbue(std::locale::classic());
    out_.precision(17);
  }
  Xml& operator<<(double v) {
    out_ << v;
    return *this;
  }
  Xml& operator<<(int v) {
    out_ << v;
    return *this;
  }
  Xml& operator<<(std::string_view s) {
    out_ << s;
    return *this;
  }
  Xml& operator<<(char c) {
    out_ << c;
    return *this;
  }
  Xml& operator<<(const char* s) {
    out_ << s;
    return *this;
  }
  /// " x y z" of a 3-vector.
  Xml& vec(const Eigen::Vector3d& v) {
    out_ << v.x() << ' ' << v.y() << ' ' << v.z();
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void inertial(Xml& x, const BodyInertia& b, std::string_view indent) {
  const auto& i = b.inertia_kgm2;
  x << indent << "<inertial pos=\"";
  x.vec(b.com_m) << "\" mass=\"" << b.mass_kg << "\" fullinertia=\"" << i[0] << ' ' << i[1] << ' '
                 << i[2] << ' ' << i[3] << ' ' << i[4] << ' ' << i[5] << "\"/>\n";
}

void range_attr(Xml& x, const Range& r) {
  x << " limited=\"true\" range=\"" << r.min << ' ' << r.max << '"';
}

void contact_attrs(Xml& x, const MjcfOptions& o) {
  x << " solref=\"" << o.contact_solref[0] << ' ' << o.contact_solref[1] << "\" solimp=\"";
  for (int i = 0; i < 5; ++i) x << (i ? " " : "") << o.contact_solimp[i];
  x << "\" condim=\"3\"";
}

void leg(Xml& x, const RobotDescription& r, Side side, const MjcfOptions& o) {
  const std::string s(name(side));
  const LegDescription& l = r.leg(side);
  const double link_radius = kLinkRadiusPerFootRadius * r.foot_radius_m;
  const double damping = r.joint_damping_Nms_per_rad();
  const double armature = r.joint_armature_kgm2();
  const double friction = r.joint_coulomb_friction_Nm;
  const auto joint = [&](std::string_view indent, const std::string& joint_name, const Range& rg) {
    x << indent << "<joint name=\"" << joint_name << "\" type=\"hinge\" axis=\"0 1 0\"";
    range_attr(x, rg);
    x << " damping=\"" << damping << "\" armature=\"" << armature << "\" frictionloss=\""
      << friction << "\"/>\n";
  };
  x << "      <body name=\"" << s << "_thigh\" pos=\"";
  x.vec(l.hip_position_m) << "\">\n";
  joint("        ", s + "_hip", r.hip_range_rad);
  inertial(x, l.thigh, "        ");
  x << "        <geom name=\"" << s << "_thigh\" type=\"capsule\" fromto=\"0 0 0 ";
  x.vec(l.knee_position_m) << "\" size=\"" << link_radius
                           << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.2 0.4 0.8 1\"/>\n";
  x << "        <site name=\"" << s << "_knee\" pos=\"";
  x.vec(l.knee_position_m) << "\" size=\"" << link_radius << "\"/>\n";
  x << "        <body name=\"" << s << "_shin\" pos=\"";
  x.vec(l.knee_position_m) << "\">\n";
  joint("          ", s + "_knee", r.knee_range_rad);
  inertial(x, l.shin, "          ");
  x << "          <geom name=\"" << s << "_shin\" type=\"capsule\" fromto=\"0 0 0 ";
  x.vec(l.foot_center_m) << "\" size=\"" << link_radius
                         << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.3 0.6 0.9 1\"/>\n";
  // Foot: contype 1 / conaffinity 0 collides with the floor (0 / 1) but not with the other foot.
  x << "          <geom name=\"" << s << "_foot\" type=\"sphere\" pos=\"";
  x.vec(l.foot_center_m) << "\" size=\"" << r.foot_radius_m
                         << "\" contype=\"1\" conaffinity=\"0\" friction=\"" << r.foot_friction
                         << " 0.005 0.0001\"";
  contact_attrs(x, o);
  x << " rgba=\"0.9 0.5 0.1 1\"/>\n";
  x << "          <site name=\"" << s << "_foot\" type=\"sphere\" pos=\"";
  x.vec(l.foot_center_m) << "\" size=\"" << kTouchSiteScale * r.foot_radius_m
                         << "\" rgba=\"0 0 0 0\"/>\n";
  x << "        </body>\n      </body>\n";
}

void check_options(const MjcfOptions& o) {
  if (o.integrator != "Euler" && o.integrator != "RK4" && o.integrator != "implicit") {
    throw std::invalid_argument("MjcfOptions.integrator must be Euler, RK4 or implicit, not '" +
                                o.integrator + "'");
  }
  if (o.solver != "PGS" && o.solver != "CG" && o.solver != "Newton") {
    throw std::invalid_argument("MjcfOptions.solver must be PGS, CG or Newton, not '" + o.solver +
                                "'");
  }
  if (!(o.timestep_s > 0.0) || o.iterations < 1 || o.floor_friction < 0.0 ||
      o.offscreen_width_px < 1 || o.offscreen_height_px < 1) {
    throw std::invalid_argument(
        "MjcfOptions: timestep_s, iterations and offscreen size must be positive, "
        "floor_friction non-negative");
  }
}

}  // namespace

std::string generate_mjcf(const RobotDescription& r, const MjcfOptions& o) {
  check_options(o);
  Xml x;
  x << "<mujoco model=\"" << r.name << "\">\n";
  x << "  <compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"false\"/>\n";
  x << "  <option timestep=\"" << o.timestep_s << "\" integrator=\"" << o.integrator
    << "\" solver=\"" << o.solver << "\" iterations=\"" << o.iterations << "\" gravity=\"0 0 "
    << -o.gravity_mps2 << "\"/>\n";
  x << "  <visual>\n    <global offwidth=\"" << o.offscreen_width_px << "\" offheight=\""
    << o.offscreen_height_px << "\"/>\n  </visual>\n";
  x << "  <asset>\n"
       "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" width=\"512\" height=\"512\" "
       "rgb1=\"0.3 0.35 0.4\" rgb2=\"0.4 0.45 0.5\"/>\n"
       "    <material name=\"grid\" texture=\"grid\" texrepeat=\"4 4\" texuniform=\"true\"/>\n";
  x << o.asset_extra_xml;
  if (!o.asset_extra_xml.empty() && o.asset_extra_xml.back() != '\n') x << "\n";
  x << "  </asset>\n";
  x << "  <worldbody>\n";
  x << "    <light name=\"sun\" pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n";
  // The plane collides everywhere whatever its size; size only bounds the rendering (0 = infinite).
  x << "    <geom name=\"floor\" type=\"plane\" pos=\"0 0 " << o.floor_height_m
    << "\" size=\"0 0 0.05\" material=\"grid\" contype=\"0\" "
       "conaffinity=\"1\" friction=\""
    << o.floor_friction << " 0.005 0.0001\" priority=\"" << (o.floor_friction_overrides ? 1 : 0)
    << '"';
  contact_attrs(x, o);
  x << "/>\n";
  x << o.worldbody_extra_xml;
  if (!o.worldbody_extra_xml.empty() && o.worldbody_extra_xml.back() != '\n') x << "\n";

  const BoomDescription& b = r.boom;
  x << "    <body name=\"pelvis\" pos=\"0 0 0\">\n";
  x << "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\" damping=\"" << b.x_damping_Ns_per_m
    << "\" armature=\"" << b.x_armature_kg << "\"/>\n";
  x << "      <joint name=\"z\" type=\"slide\" axis=\"0 0 1\"";
  range_attr(x, b.z_range_m);
  x << " damping=\"" << b.z_damping_Ns_per_m << "\" armature=\"" << b.z_armature_kg << "\"/>\n";
  x << "      <joint name=\"pitch\" type=\"hinge\" axis=\"0 1 0\"";
  range_attr(x, b.pitch_range_rad);
  x << " damping=\"" << b.pitch_damping_Nms_per_rad << "\"/>\n";
  inertial(x, r.pelvis, "      ");
  // Pelvis box: spans the pitch axis down to the hips and the hips' width.
  const Eigen::Vector3d& hr = r.leg(Side::kRight).hip_position_m;
  const Eigen::Vector3d& hl = r.leg(Side::kLeft).hip_position_m;
  const double link_radius = kLinkRadiusPerFootRadius * r.foot_radius_m;
  const Eigen::Vector3d box_center(0.25 * (hr.x() + hl.x()), 0.25 * (hr.y() + hl.y()),
                                   0.25 * (hr.z() + hl.z()));
  const Eigen::Vector3d box_half(link_radius + 0.25 * std::abs(hr.x() + hl.x()),
                                 link_radius + 0.5 * std::abs(hr.y() - hl.y()),
                                 link_radius + 0.25 * std::abs(hr.z() + hl.z()));
  x << "      <geom name=\"pelvis\" type=\"box\" pos=\"";
  x.vec(box_center) << "\" size=\"";
  x.vec(box_half) << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.6 0.6 0.6 1\"/>\n";
  x << "      <site name=\"" << kMjcfImuSite << "\" pos=\"";
  x.vec(r.imu_position_m) << "\" size=\"" << 0.5 * link_radius << "\"/>\n";
  for (Side s : {Side::kRight, Side::kLeft}) {
    x << "      <site name=\"" << name(s) << "_hip\" pos=\"";
    x.vec(r.leg(s).hip_position_m) << "\" size=\"" << link_radius << "\"/>\n";
  }
  x << "      <camera name=\"side\" mode=\"trackcom\" pos=\"0 " << -o.camera_distance_m
    << " 0\" xyaxes=\"1 0 0 0 0 1\"/>\n";
  leg(x, r, Side::kRight, o);
  leg(x, r, Side::kLeft, o);
  x << "    </body>\n  </worldbody>\n";

  x << "  <actuator>\n";
  for (std::string_view j : kJointNames) {
    x << "    <motor name=\"" << j << "\" joint=\"" << j << "\" gear=\""
      << r.motor.voltage_gain_Nm_per_V() << "\" ctrllimited=\"true\" ctrlrange=\""
      << -r.motor.voltage_limit_V << ' ' << r.motor.voltage_limit_V << "\"/>\n";
  }
  x << "  </actuator>\n";

  x << "  <sensor>\n";
  for (Side s : {Side::kRight, Side::kLeft}) {
    x << "    <touch name=\"" << name(s) << "_touch\" site=\"" << name(s) << "_foot\"/>\n";
  }
  for (std::string_view j : kJointNames) {
    x << "    <jointpos name=\"" << j << "_pos\" joint=\"" << j << "\"/>\n";
  }
  for (std::string_view j : kJointNames) {
    x << "    <jointvel name=\"" << j << "_vel\" joint=\"" << j << "\"/>\n";
  }
  x << "    <framequat name=\"" << kMjcfImuQuatSensor << "\" objtype=\"site\" objname=\""
    << kMjcfImuSite << "\"/>\n";
  x << "    <gyro name=\"" << kMjcfImuGyroSensor << "\" site=\"" << kMjcfImuSite << "\"/>\n";
  x << "    <accelerometer name=\"" << kMjcfImuAccelSensor << "\" site=\"" << kMjcfImuSite
    << "\"/>\n";
  x << "  </sensor>\n</mujoco>\n";
  return x.str();
}

}  // namespace stride::model
