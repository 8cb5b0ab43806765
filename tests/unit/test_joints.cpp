// Joints, body frames, joint angles, joint motors and point forces (docs/model.md §12, rules
// B1, A1, A2, T1, X1): against the independent SymPy oracle (tools/oracle/joints.py,
// tests/data/joints), automatic differentiation of θ(q), the power identities, the root's
// world-z property and the planar leg's conventions.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <random>
#include <string>

#include "exodyn/external_force.hpp"
#include "exodyn/joints.hpp"
#include "test_data.hpp"
#include "test_support.hpp"

namespace {

using exotest::closeRel;
using exotest::relErr;

const std::string kDir = std::string(EXODYN_TEST_DATA_DIR) + "/joints/";
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

exodyn::Model modelFromParents(const std::vector<int>& parents) {
  exodyn::Model model;
  for (std::size_t i = 0; i < parents.size(); ++i)
    model.addLink(exotest::makeLink("L" + std::to_string(i + 1), parents[i], 1.0 + 0.3 * double(i), 0.01, 0.45,
                                    0.5));
  return model;
}

/// A random rotation, exactly orthonormal up to rounding.
Eigen::Matrix3d randomRotation(std::mt19937& gen) {
  std::normal_distribution<double> N01;
  Eigen::Quaterniond qt(N01(gen), N01(gen), N01(gen), N01(gen));
  return qt.normalized().toRotationMatrix();
}

/// Random joints: oblique Cardan joints and hinges.
exodyn::Joints randomJoints(const exodyn::Model& model, unsigned seed) {
  std::mt19937 gen(seed);
  exodyn::Joints joints(model);
  for (int i = 0; i < model.nlinks(); ++i) {
    const Eigen::Matrix3d R = randomRotation(gen);
    joints.setJoint(i, i % 3 == 2 ? exodyn::Joint::hinge(R.col(2), R.col(0))
                                  : exodyn::Joint::cardan(R.col(2), R.col(1), R.col(0)));
  }
  return joints;
}

/// ∂θ/∂q (2n × 3n, row 2i+k for axis k+1 of link i) from T1 with unit torques.
Eigen::MatrixXd thetaJacobianByMotors(const exodyn::Model& model, const exodyn::Joints& joints,
                                      const exodyn::Data& data, exodyn::JointData& jdata) {
  const int n = model.nlinks();
  Eigen::MatrixXd D(2 * n, 3 * n);
  Eigen::Matrix2Xd tau(2, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      tau.setZero();
      tau(k, i) = 1.0;
      D.row(2 * i + k) = exodyn::jointMotorForcesFromFrames(model, joints, data, jdata, tau).transpose();
    }
  return D;
}

}  // namespace

TEST_CASE("joints: oracle cases are a chain, a z-up leg, a tree with knees and oblique axes", "[joints]") {
  const auto names = exotest::caseNames(kDir);
  REQUIRE(names.size() >= 4);
  bool knee_below_root = false;
  for (const auto& name : names) {
    const YAML::Node c = YAML::LoadFile(kDir + name);
    const auto parents = c["parents"];
    for (std::size_t i = 0; i < parents.size(); ++i) {
      const int p = parents[i].as<int>();
      if (p >= 0 && parents[static_cast<std::size_t>(p)].as<int>() >= 0 &&
          c["joints"][i]["kind"].as<std::string>() == "hinge")
        knee_below_root = true;
    }
  }
  CHECK(knee_below_root);
}

TEST_CASE("joints: frames, angles, rates, motor and point forces match the SymPy oracle to 1e-10", "[joints]") {
  const double tol = 1e-10;
  for (const auto& name : exotest::caseNames(kDir)) {
    DYNAMIC_SECTION(name) {
      const YAML::Node c = YAML::LoadFile(kDir + name);
      std::vector<int> parents;
      for (const auto& p : c["parents"]) parents.push_back(p.as<int>());
      const exodyn::Model model = modelFromParents(parents);
      const int n = model.nlinks();
      exodyn::Joints joints(model);
      for (int i = 0; i < n; ++i) {
        const YAML::Node j = c["joints"][static_cast<std::size_t>(i)];
        const Eigen::Vector3d a1 = exotest::vec(j["axis1"]), a2 = exotest::vec(j["axis2"]),
                              d = exotest::vec(j["rod_axis"]);
        if (j["kind"].as<std::string>() == "hinge") {
          joints.setJoint(i, exodyn::Joint::hinge(a1, d));
          CHECK((joints.joint(i).axis2 - a2).norm() < 1e-15);  // the implied axis d × a1
          CHECK(joints.joint(i).kind == exodyn::JointKind::Hinge);
        } else {
          joints.setJoint(i, exodyn::Joint::cardan(a1, a2, d));
        }
      }
      exodyn::Data data(model);
      exodyn::JointData jdata(model);
      const Eigen::VectorXd q = exotest::vec(c["q"]), qd = exotest::vec(c["qd"]);
      const Eigen::MatrixXd tau = exotest::mat(c["tau"]).transpose();  // 2 × n

      // A1, B1: angles and body frames.
      const Eigen::MatrixXd theta = exodyn::jointAngles(model, joints, data, jdata, q);
      const Eigen::MatrixXd theta_ref = exotest::mat(c["theta"]).transpose();
      INFO("theta err " << (theta - theta_ref).cwiseAbs().maxCoeff());
      CHECK(closeRel(theta, theta_ref, tol, 1.0));
      for (int i = 0; i < n; ++i) {
        const Eigen::Matrix3d R_ref = exotest::mat(c["R"][static_cast<std::size_t>(i)]);
        INFO("R of link " << i + 1 << " err " << (jdata.bodyFrame(i) - R_ref).cwiseAbs().maxCoeff());
        CHECK(closeRel(Eigen::Matrix3d(jdata.bodyFrame(i)), R_ref, tol, 1.0));
        CHECK((jdata.bodyFrame(i) * joints.joint(i).rod_axis - data.u.col(i)).norm() < 1e-14);  // R_i d = u_i
      }

      // T1: ∂θ/∂q row by row, and the case's torques.
      const Eigen::MatrixXd D = thetaJacobianByMotors(model, joints, data, jdata);
      const Eigen::MatrixXd D_ref = exotest::mat(c["dtheta_dq"]);
      INFO("dtheta/dq rel err " << relErr(D, D_ref));
      CHECK(closeRel(D, D_ref, tol));
      Eigen::MatrixXd Dj(2 * n, 3 * n);
      exodyn::jointAngleJacobianFromFrames(model, joints, data, jdata, Dj);
      INFO("jointAngleJacobian rel err " << relErr(Dj, D_ref));
      CHECK(closeRel(Dj, D_ref, tol));
      const Eigen::VectorXd Qm = exodyn::jointMotorForcesFromFrames(model, joints, data, jdata, tau);
      const Eigen::VectorXd Qm_ref = exotest::vec(c["Q_motor"]);
      INFO("Q_motor rel err " << relErr(Qm, Qm_ref));
      CHECK(closeRel(Qm, Qm_ref, tol));

      // A2: rates and body angular velocities.
      const Eigen::MatrixXd theta_dot = exodyn::jointRatesFromFrames(model, joints, data, jdata, qd);
      const Eigen::MatrixXd theta_dot_ref = exotest::mat(c["theta_dot"]).transpose();
      INFO("theta_dot rel err " << relErr(theta_dot, theta_dot_ref));
      CHECK(closeRel(theta_dot, theta_dot_ref, tol));
      const Eigen::MatrixXd omega_ref = exotest::mat(c["omega"]).transpose();
      INFO("omega rel err " << relErr(jdata.omega, omega_ref));
      CHECK(closeRel(jdata.omega, omega_ref, tol));
      const double P = exodyn::jointMotorPower(jdata, tau);
      CHECK(P == Approx(c["motor_power"].as<double>()).epsilon(tol));
      CHECK(P == Approx(Qm.dot(qd)).epsilon(1e-12));

      // X1: point forces.
      for (const auto& f : c["forces"]) {
        const int link = f["link"].as<int>();
        const double s = f["fraction"].as<double>();
        const Eigen::Vector3d F = exotest::vec(f["force"]);
        Eigen::VectorXd Qf = Eigen::VectorXd::Zero(3 * n);
        exodyn::addPointForce(model, data, link, s, F, Qf);
        const Eigen::VectorXd Qf_ref = exotest::vec(f["Q"]);
        INFO("force on link " << link + 1 << " at " << s << ": Q rel err " << relErr(Qf, Qf_ref));
        CHECK(closeRel(Qf, Qf_ref, tol));
        Eigen::MatrixXd Jp(3, 3 * n);
        exodyn::pointJacobian(model, data, link, s, Jp);
        CHECK(closeRel(Eigen::VectorXd(Jp.transpose() * F), Qf_ref, tol));
        CHECK(closeRel(exodyn::pointPosition(model, data, link, s), exotest::vec(f["position"]), tol));
        CHECK(closeRel(exodyn::pointVelocity(model, data, link, s, qd), exotest::vec(f["velocity"]), tol));
        const double Pf = exodyn::pointForcePower(model, data, link, s, F, qd);
        CHECK(Pf == Approx(f["power"].as<double>()).epsilon(tol));
        CHECK(Pf == Approx(Qf.dot(qd)).epsilon(1e-12));
      }
    }
  }
}

namespace {
constexpr int kTreeLinks = 5;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 3 * kTreeLinks, 1>>;
}  // namespace

TEST_CASE("joints: automatic differentiation of theta(q) equals T1's dtheta/dq and A2's rates", "[joints]") {
  const std::vector<std::vector<int>> topologies = {{-1, 0, 1, 2, 3}, {-1, 0, 1, 0, 3}, {-1, 0, -1, 2, 2}};
  unsigned seed = 7;
  for (const auto& parents : topologies) {
    const exodyn::Model model = modelFromParents(parents);
    for (int variant = 0; variant < 2; ++variant) {
      ++seed;
      exodyn::Joints joints = variant == 0 ? exodyn::Joints(model) : randomJoints(model, seed);
      const auto s = exotest::randomState(model, seed);
      exodyn::Data data(model);
      exodyn::JointData jdata(model);
      exodyn::jointAngles(model, joints, data, jdata, s.q);
      const Eigen::MatrixXd D = thetaJacobianByMotors(model, joints, data, jdata);
      const Eigen::MatrixXd theta_dot = exodyn::jointRatesFromFrames(model, joints, data, jdata, s.qd);
      const Eigen::MatrixXd theta = jdata.theta;

      const auto mo = model.cast<AD>();
      const auto jo = joints.cast<AD>();
      exodyn::DataTpl<AD> dad(mo);
      exodyn::JointDataTpl<AD> jad(mo);
      Eigen::Matrix<AD, Eigen::Dynamic, 1> qa(model.nq());
      for (int k = 0; k < model.nq(); ++k) qa[k] = AD(s.q[k], model.nq(), k);
      exodyn::jointAngles(mo, jo, dad, jad, qa);
      Eigen::MatrixXd D_ad(2 * model.nlinks(), model.nq());
      Eigen::MatrixXd theta_ad(2, model.nlinks());
      for (int i = 0; i < model.nlinks(); ++i)
        for (int k = 0; k < 2; ++k) {
          D_ad.row(2 * i + k) = jad.theta(k, i).derivatives().transpose();
          theta_ad(k, i) = jad.theta(k, i).value();
        }
      INFO("parents " << Eigen::Map<const Eigen::VectorXi>(parents.data(), int(parents.size())).transpose()
                      << ", variant " << variant << ": rel err " << relErr(D, D_ad));
      CHECK(closeRel(theta_ad, theta, 1e-15, 1.0));
      CHECK(closeRel(D, D_ad, 1e-12));
      Eigen::MatrixXd Dj(2 * model.nlinks(), model.nq());
      exodyn::jointAngleJacobianFromFrames(model, joints, data, jdata, Dj);
      CHECK(closeRel(Dj, D_ad, 1e-12));
      // A2: θ̇ = (∂θ/∂q) q̇.
      const Eigen::VectorXd rates = D_ad * s.qd;
      for (int i = 0; i < model.nlinks(); ++i)
        for (int k = 0; k < 2; ++k) CHECK(theta_dot(k, i) == Approx(rates[2 * i + k]).margin(1e-12));
      // The angles do not depend on the lengths.
      CHECK(D_ad.rightCols(model.nlinks()).cwiseAbs().maxCoeff() == 0.0);

      // X1: the point Jacobian is ∂p/∂q.
      for (int link = 0; link < model.nlinks(); ++link) {
        const auto p = exodyn::pointPosition(mo, dad, link, AD(0.3));
        Eigen::MatrixXd Jp(3, model.nq()), Jp_ad(3, model.nq());
        exodyn::pointJacobian(model, data, link, 0.3, Jp);
        for (int r = 0; r < 3; ++r) Jp_ad.row(r) = p[r].derivatives().transpose();
        CHECK(closeRel(Jp, Jp_ad, 1e-13));
      }
    }
  }
}

TEST_CASE("joints: motor power tau theta_dot and force power F.v equal Q^T qd", "[joints]") {
  const std::vector<std::vector<int>> topologies = {
      exotest::chainParents(1), exotest::chainParents(4), {-1, 0, 1, 0, 3, 4}, {-1, 0, -1, 2, 0, 4, 5}, exotest::chainParents(12)};
  unsigned seed = 100;
  for (const auto& parents : topologies) {
    const exodyn::Model model = modelFromParents(parents);
    const int n = model.nlinks();
    for (int rep = 0; rep < 4; ++rep) {
      ++seed;
      const exodyn::Joints joints = rep % 2 ? randomJoints(model, seed) : exodyn::Joints(model);
      const auto s = exotest::randomState(model, seed);
      std::mt19937 gen(seed);
      std::uniform_real_distribution<double> U(-1.0, 1.0);
      Eigen::Matrix2Xd tau(2, n);
      for (int i = 0; i < n; ++i) tau.col(i) << 20 * U(gen), 20 * U(gen);
      exodyn::Data data(model);
      exodyn::JointData jdata(model);
      exodyn::jointRates(model, joints, data, jdata, s.q, s.qd);
      const Eigen::VectorXd Q = exodyn::jointMotorForcesFromFrames(model, joints, data, jdata, tau);
      const double P = exodyn::jointMotorPower(jdata, tau);
      INFO(n << " links, rep " << rep << ": P = " << P << ", Q.qd = " << Q.dot(s.qd));
      CHECK(P == Approx(Q.dot(s.qd)).epsilon(1e-12).margin(1e-12));
      for (int i = 0; i < n; ++i) CHECK(Q[model.idxLength(i)] == 0.0);
      Eigen::VectorXd Qf = Eigen::VectorXd::Zero(3 * n);
      double Pf = 0.0;
      for (int link = 0; link < n; ++link) {
        const Eigen::Vector3d F(50 * U(gen), 50 * U(gen), 50 * U(gen));
        const double frac = 0.5 * (1 + U(gen));
        exodyn::addPointForce(model, data, link, frac, F, Qf);  // accumulates
        Pf += exodyn::pointForcePower(model, data, link, frac, F, s.qd);
      }
      CHECK(Pf == Approx(Qf.dot(s.qd)).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("joints: a motor about the world z axis on a root gives exactly Q_phi = tau, not tau cos^2 psi", "[joints]") {
  const exodyn::Model model = modelFromParents({-1, 0, 1, -1});
  const exodyn::Joints joints(model);  // the default joints: azimuth (z) then elevation (-y)
  exodyn::Data data(model);
  exodyn::JointData jdata(model);
  for (unsigned seed : {1u, 2u, 3u}) {
    auto s = exotest::randomState(model, seed);
    s.q[model.idxPsi(0)] = seed == 3 ? 1.5 : s.q[model.idxPsi(0)];  // near the chart's pole too
    exodyn::jointRates(model, joints, data, jdata, s.q, s.qd);
    for (int root : {0, 3}) {
      // θ = (φ, ψ) and the body frame is the chart frame [u, e_φ, e_ψ].
      CHECK(std::remainder(jdata.theta(0, root) - s.q[model.idxPhi(root)], 2 * kPi) == Approx(0).margin(1e-14));
      CHECK(jdata.theta(1, root) == Approx(s.q[model.idxPsi(root)]).margin(1e-14));
      Eigen::Matrix3d chart;
      chart << data.u.col(root), data.e_phi.col(root), data.e_psi.col(root);
      CHECK((jdata.bodyFrame(root) - chart).cwiseAbs().maxCoeff() < 1e-14);
      for (int k = 0; k < 2; ++k) {
        Eigen::Matrix2Xd tau = Eigen::Matrix2Xd::Zero(2, model.nlinks());
        tau(k, root) = 3.7;
        const Eigen::VectorXd Q = exodyn::jointMotorForcesFromFrames(model, joints, data, jdata, tau);
        Eigen::VectorXd expected = Eigen::VectorXd::Zero(model.nq());
        expected[k == 0 ? model.idxPhi(root) : model.idxPsi(root)] = 3.7;
        INFO("root " << root << " axis " << k + 1 << ": Q = " << Q.transpose());
        CHECK((Q - expected).cwiseAbs().maxCoeff() < 1e-14);
      }
      // The body turns about z at φ̇ (the spin included); the rod alone, u × u̇, at cos²ψ φ̇.
      const double phid = s.qd[model.idxPhi(root)], cp = data.cos_psi[root];
      CHECK(jdata.omega(2, root) == Approx(phid).margin(1e-13));
      const Eigen::Vector3d u_dot = cp * phid * data.e_phi.col(root) + s.qd[model.idxPsi(root)] * data.e_psi.col(root);
      CHECK(data.u.col(root).cross(u_dot).z() == Approx(cp * cp * phid).margin(1e-13));
    }
  }
}

TEST_CASE("joints: a planar z-up leg gives the usual signed hip and knee flexion angles", "[joints]") {
  // Thigh from the hip (O), shank; legs hang along −z, x forward, y to the left.
  const exodyn::Model model = modelFromParents({-1, 0});
  exodyn::Joints joints(model);
  joints.setJoint(0, exodyn::Joint::hip(exodyn::Side::Left));
  joints.setJoint(1, exodyn::Joint::knee());
  exodyn::Data data(model);
  exodyn::JointData jdata(model);
  // A leg direction in the sagittal plane, `forward` rad in front of the downward vertical.
  auto sagittal = [](double forward, double& phi, double& psi) {
    const double ux = std::sin(forward), uz = -std::cos(forward);
    phi = std::atan2(0.0, ux);
    psi = std::atan2(uz, std::abs(ux));
  };
  const struct {
    double thigh, shank, hip, knee;
  } poses[] = {{30, 10, 30, 20}, {30, -15, 30, 45}, {-10, -40, -10, 30}, {60, 60, 60, 0}, {5, -80, 5, 85}};
  for (const auto& pose : poses) {
    Eigen::VectorXd q(6);
    sagittal(pose.thigh * kDeg, q[0], q[2]);
    sagittal(pose.shank * kDeg, q[1], q[3]);
    q[4] = q[5] = 0.45;
    const auto& theta = exodyn::jointAngles(model, joints, data, jdata, q);
    INFO("thigh " << pose.thigh << " deg, shank " << pose.shank << " deg forward");
    CHECK(theta(0, 0) / kDeg == Approx(pose.hip).margin(1e-12));   // hip flexion
    CHECK(theta(1, 0) / kDeg == Approx(0).margin(1e-12));          // hip abduction
    CHECK(theta(0, 1) / kDeg == Approx(pose.knee).margin(1e-12));  // knee flexion
    CHECK(theta(1, 1) / kDeg == Approx(0).margin(1e-12));          // out of the hinge plane
  }
  // Abduction: the left hip's positive angle moves the leg to the left (+y), the right hip's
  // to the right (−y).
  for (const auto side : {exodyn::Side::Left, exodyn::Side::Right}) {
    joints.setJoint(0, exodyn::Joint::hip(side));
    const double y = side == exodyn::Side::Left ? 0.2 : -0.2;
    const Eigen::Vector3d u = Eigen::Vector3d(0.1, y, -1).normalized();
    Eigen::VectorXd q(6);
    q << std::atan2(u.y(), u.x()), 0.0, std::asin(u.z()), -1.5, 0.4, 0.4;
    const auto& theta = exodyn::jointAngles(model, joints, data, jdata, q);
    CHECK(theta(1, 0) == Approx(std::asin(std::abs(u.y()))).margin(1e-12));
    CHECK(theta(0, 0) == Approx(std::atan2(0.1, 1.0)).margin(1e-12));
  }
}

TEST_CASE("joints: configurationFromJointAngles inverts the joint angles and rates", "[joints]") {
  const exodyn::Model model = modelFromParents({-1, 0, 1, 0, 3});
  for (unsigned seed : {11u, 12u}) {
    const exodyn::Joints joints = seed == 11 ? exodyn::Joints(model) : randomJoints(model, seed);
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Eigen::Matrix2Xd theta(2, 5), theta_dot(2, 5);
    for (int i = 0; i < 5; ++i) {
      theta.col(i) << 2.5 * U(gen), 1.2 * U(gen);
      theta_dot.col(i) << 2 * U(gen), 2 * U(gen);
    }
    exodyn::JointData jdata(model);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(15, 0.5), qd = Eigen::VectorXd::Zero(15);
    exodyn::configurationFromJointAngles(model, joints, jdata, theta, theta_dot, q, qd);
    exodyn::Data data(model);
    exodyn::JointData jdata2(model);
    exodyn::jointRates(model, joints, data, jdata2, q, qd);
    CHECK(closeRel(jdata2.theta, theta, 1e-13, 1.0));
    CHECK(closeRel(jdata2.theta_dot, theta_dot, 1e-12, 1.0));
  }
}

TEST_CASE("joints: joint descriptions are checked; float and fixed-size work", "[joints]") {
  CHECK_THROWS_AS(exodyn::Joint::cardan(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0.1), Eigen::Vector3d(1, 0, 0)),
                  std::invalid_argument);
  CHECK_THROWS_AS(exodyn::Joint::hinge(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 1)), std::invalid_argument);
  CHECK_THROWS_AS(exodyn::Joint::hinge(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)), std::invalid_argument);
  const exodyn::Joint k = exodyn::Joint::knee();
  CHECK((k.axis2 - Eigen::Vector3d(1, 0, 0)).norm() == 0.0);  // d × a1 = (−z) × y = x

  const exodyn::Model model = modelFromParents({-1, 0, 1});
  exodyn::Joints joints(model);
  joints.setJoint(0, exodyn::Joint::hip(exodyn::Side::Right));
  joints.setJoint(1, exodyn::Joint::knee());
  const auto s = exotest::randomState(model, 5);
  Eigen::Matrix2Xd tau(2, 3);
  tau << 1, 2, 3, 4, 5, 6;
  exodyn::Data data(model);
  exodyn::JointData jdata(model);
  const Eigen::VectorXd Q = exodyn::jointMotorForces(model, joints, data, jdata, s.q, tau);

  const auto mf = model.cast<float>();
  const auto jf = joints.cast<float>();
  exodyn::DataTpl<float> df(mf);
  exodyn::JointDataTpl<float> jdf(mf);
  const Eigen::VectorXf Qf = exodyn::jointMotorForces(mf, jf, df, jdf, s.q.cast<float>(), tau.cast<float>());
  CHECK(closeRel(Qf.cast<double>(), Q, 1e-4));

  exodyn::ModelTpl<double, 3> m3;
  for (int i = 0; i < 3; ++i) m3.addLink(model.link(i));
  exodyn::DataTpl<double, 3> d3(m3);
  exodyn::JointDataTpl<double, 3> j3(m3);
  const Eigen::Matrix<double, 9, 1> q3 = s.q;
  const Eigen::Matrix<double, 9, 1> Q3 = exodyn::jointMotorForces(m3, joints, d3, j3, q3, tau);
  CHECK((Q3 - Q).cwiseAbs().maxCoeff() == 0.0);
}
