// A two-link leg with telescopic links: mass matrix, forward dynamics, and inverse
// dynamics as the round-trip check. This file is README.md's example, verbatim.
#include <exodyn/exodyn.hpp>

#include <iostream>
#include <vector>

int main() {
  exodyn::Model model;  // gravity (0, 0, -9.81) m/s^2 by default

  exodyn::Link thigh;
  thigh.name = "thigh";
  thigh.parent = exodyn::kBase;  // attached to the fixed point O
  thigh.mass = 8.0;              // [kg]
  thigh.inertia = 0.14;          // transverse, about the COM [kg m^2]
  thigh.com_ratio = 0.43;        // the COM lies at 0.43 l from the proximal joint
  thigh.rest_length = 0.45;      // [m]
  thigh.stiffness = 2.0e4;       // axial spring [N/m]
  thigh.damping = 150.0;         // axial damper [N s/m]
  const int t = model.addLink(thigh);

  exodyn::Link shank = thigh;
  shank.name = "shank";
  shank.parent = t;
  shank.mass = 3.5;
  shank.inertia = 0.05;
  shank.rest_length = 0.42;
  model.addLink(shank);

  const std::vector<exodyn::ModelIssue> issues = exodyn::validate(model);
  for (const exodyn::ModelIssue& issue : issues) std::cerr << issue.full() << "\n";
  if (!issues.empty()) return 1;

  exodyn::Data data(model);  // all workspaces, allocated once
  const int n = model.nq();  // 3 per link, block order q = [phi; psi; l]
  Eigen::VectorXd q(n), qd(n), Q(n);
  //    phi_thigh phi_shank  psi_thigh psi_shank  l_thigh l_shank
  q  << 0.10,     0.25,      -1.20,    -1.45,     0.452,  0.418;
  qd << 0.30,    -0.20,       0.80,     1.10,     0.05,  -0.02;
  Q  << 0.0,      0.0,        5.0,      1.0,      20.0,   0.0;  // generalized forces

  const Eigen::MatrixXd& M = exodyn::massMatrix(model, data, q);  // into data.M
  std::cout << "exodyn " << EXODYN_VERSION_STRING << ": M(q) is " << M.rows() << "x" << M.cols()
            << ", symmetric: " << M.isApprox(M.transpose()) << "\n";

  // Forward dynamics: qdd = M^-1 (Q - h(q, qd)), by Cholesky; data.qdd holds the result.
  const Eigen::VectorXd qdd = exodyn::forwardDynamics(model, data, q, qd, Q);
  if (data.llt.info() != Eigen::Success) return 1;

  // Inverse dynamics, O(n) without forming M: gives back the forces, in data.tau.
  const Eigen::VectorXd& tau = exodyn::inverseDynamics(model, data, q, qd, qdd);
  const double err = (tau - Q).norm() / (1.0 + Q.norm());

  std::cout << "qdd = " << qdd.transpose() << "\n"
            << "round trip |tau - Q| / (1 + |Q|) = " << err << "\n";
  return err < 1e-10 ? 0 : 1;
}
