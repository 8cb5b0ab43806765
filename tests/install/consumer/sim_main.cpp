// Links exodyn::sim from an installed exodyn: a pendulum swings for a second under CVODE.
#include <exodyn/exodyn.hpp>
#include <exodyn/sim/simulator.hpp>

#include <cmath>
#include <iostream>
#include <vector>

int main() {
  exodyn::Model model;
  exodyn::Link rod;
  rod.inertia = 0.02;
  rod.stiffness = 1.0e3;
  model.addLink(rod);
  model.setGravity(Eigen::Vector3d(-9.81, 0.0, 0.0));  // hanging along -x, away from psi = +-pi/2

  exodyn::sim::SimulationOptions options;
  options.t_end = 1.0;
  exodyn::sim::Simulator sim(model, std::vector<exodyn::LinkInputs>(1), options);
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 2.6, 0.1, rod.rest_length;  // phi, psi, l: about 0.55 rad from hanging at rest
  int samples = 0;
  const exodyn::sim::SimulationResult r = sim.run(q, qd, [&](const exodyn::sim::SimulationSample&) {
    ++samples;
    return true;
  });
  std::cout << "exodyn::sim: " << (r.ok() ? "completed" : r.message) << ", " << samples
            << " samples to t = " << r.t_final << "\n";
  return r.ok() && samples > 1 && std::abs(r.t_final - 1.0) < 1e-9 ? 0 : 1;
}
