// exosim — the key tables: the one place that lists the keys of every map of the config
// (docs/config.md follows this order; declared in schema.hpp).
#include "schema.hpp"

namespace exosim {

const KeyTable& rootKeys() {
  static const KeyTable t = {
      {"schema_version", Need::Optional, "", "the version of the config format, 1"},
      {"angles", Need::Optional, "", "the unit of the angle inputs: rad (the default) or deg"},
      {"gravity", Need::Optional, "[m/s^2]", "the gravity vector"},
      {"chart", Need::Optional, "", "the angle chart's pole and azimuth origin in the world"},
      {"links", Need::Required, "", "the list of links"},
      {"external_forces", Need::Optional, "", "forces applied at points of links"},
      {"simulation", Need::Optional, "", "the settings of exosim run"},
      {"definitions", Need::Optional, "", "anything: a place for YAML anchors, not read"},
  };
  return t;
}

const KeyTable& linkKeys() {
  static const KeyTable t = {
      {"name", Need::Optional, "", "the link's name"},
      {"parent", Need::Optional, "", "'base' or the name of an earlier link"},
      {"mass", Need::Required, "[kg]", "the link's mass"},
      {"inertia", Need::Required, "[kg m^2]", "the transverse moment of inertia about the COM"},
      {"com_ratio", Need::Required, "", "the COM's distance from the proximal joint over the length"},
      {"rest_length", Need::Required, "[m]", "the unstretched length"},
      {"stiffness", Need::Optional, "[N/m]", "the axial stiffness"},
      {"damping", Need::Optional, "[N s/m]", "the axial viscous damping"},
      {"length", Need::Optional, "", "how the length evolves: mode elastic, prescribed or rigid"},
      {"joint", Need::Optional, "", "the joint to the parent: its axes and motors"},
      {"initial", Need::Optional, "", "the initial state"},
      {"force", Need::Optional, "", "the generalized forces"},
  };
  return t;
}

const KeyTable& initialKeys() {
  static const KeyTable t = {
      {"phi", Need::Optional, "[rad]", "the azimuth"},
      {"psi", Need::Optional, "[rad]", "the elevation"},
      {"length", Need::Optional, "[m]", "the length"},
      {"phi_rate", Need::Optional, "[rad/s]", "the azimuth rate"},
      {"psi_rate", Need::Optional, "[rad/s]", "the elevation rate"},
      {"length_rate", Need::Optional, "[m/s]", "the length rate"},
      {"theta", Need::Optional, "[rad]", "the joint angles (instead of phi, psi)"},
      {"theta_rate", Need::Optional, "[rad/s]", "the joint angle rates (instead of phi_rate, psi_rate)"},
  };
  return t;
}

const KeyTable& forceKeys() {
  static const KeyTable t = {
      {"phi", Need::Optional, "[N m]", "the generalized force M_phi"},
      {"psi", Need::Optional, "[N m]", "the generalized force M_psi"},
      {"axial", Need::Optional, "[N]", "the axial force F_l"},
  };
  return t;
}

const KeyTable& jointKeys() {
  static const KeyTable t = {
      {"type", Need::Required, "", "hinge, universal, chart, or a preset: knee, hip_left, hip_right"},
      {"axis", Need::Optional, "", "a hinge's axis in the parent's body frame"},
      {"axes", Need::Optional, "", "a universal joint's two axes (parent's frame, link's frame)"},
      {"rod", Need::Optional, "", "the rod's direction in the link's body frame"},
      {"motor", Need::Optional, "[N m]", "the joint motor: one signal (hinge) or two (universal)"},
  };
  return t;
}

const KeyTable& chartKeys() {
  static const KeyTable t = {
      {"pole", Need::Optional, "", "the chart's polar axis, where cos psi = 0"},
      {"azimuth_zero", Need::Optional, "", "the direction of phi = 0, psi = 0"},
  };
  return t;
}

const KeyTable& externalForceKeys() {
  static const KeyTable t = {
      {"link", Need::Required, "", "the name of the link it acts on"},
      {"at", Need::Optional, "", "the point: the fraction of the link's length from its proximal joint"},
      {"force", Need::Required, "[N]", "the force's three world components, each a signal"},
  };
  return t;
}

const KeyTable& lengthKeys() {
  static const KeyTable t = {
      {"mode", Need::Optional, "", "elastic (the default), prescribed or rigid"},
      {"delta", Need::Optional, "[m]", "the imposed length change delta(t) = l(t) - rest_length"},
  };
  return t;
}

const KeyTable& signalKindKeys() {
  static const KeyTable t = {
      {"sine", Need::Optional, "", "offset + amplitude sin(omega t + phase)"},
      {"table", Need::Optional, "", "values interpolated from a CSV file (time, value)"},
      {"pd", Need::Optional, "", "a PD motor tracking a reference angle (torques only)"},
  };
  return t;
}

const KeyTable& sineKeys() {
  static const KeyTable t = {
      {"offset", Need::Optional, "", "the mean value"},
      {"amplitude", Need::Required, "", "the amplitude"},
      {"omega", Need::Required, "[rad/s]", "the angular frequency"},
      {"phase", Need::Optional, "[rad]", "the phase at t = 0"},
  };
  return t;
}

const KeyTable& tableKeys() {
  static const KeyTable t = {
      {"file", Need::Required, "", "the CSV file of (time [s], value) rows"},
      {"interpolation", Need::Optional, "", "linear or cubic"},
      {"periodic", Need::Optional, "", "whether the table repeats with its time span as period"},
      {"scale", Need::Optional, "", "a factor applied to the file's values"},
  };
  return t;
}

const KeyTable& pdKeys() {
  static const KeyTable t = {
      {"kp", Need::Required, "[N m/rad]", "the proportional gain"},
      {"kd", Need::Optional, "[N m s/rad]", "the derivative gain"},
      {"reference", Need::Required, "[rad]", "the reference angle: a number, sine or table"},
  };
  return t;
}

const KeyTable& simulationKeys() {
  static const KeyTable t = {
      {"t_end", Need::Optional, "[s]", "the end time (required by exosim run)"},
      {"dt_out", Need::Optional, "[s]", "the output sample period"},
      {"method", Need::Optional, "", "bdf, adams, erk or auto"},
      {"order", Need::Optional, "", "the order of method erk: 5 or 8"},
      {"linear_solver", Need::Optional, "", "BDF's Newton solver: dense, krylov or auto"},
      {"rtol", Need::Optional, "", "the relative tolerance"},
      {"atol", Need::Optional, "", "the absolute tolerance: a number or one per state component"},
      {"max_step", Need::Optional, "[s]", "the largest step (0: no limit)"},
      {"max_steps", Need::Optional, "", "the step budget of the run"},
      {"cos_psi_margin", Need::Optional, "", "stop when |cos psi| of a link falls below this"},
      {"length_margin", Need::Optional, "", "stop when a length falls below this fraction of its rest_length"},
  };
  return t;
}

}  // namespace exosim
