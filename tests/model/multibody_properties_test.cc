// Properties every planar rigid-body model must have (thesis Appendix A) and
// agreement between independent roads to the same quantity, for every
// shipped model and for a model using every joint type.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <type_traits>

#include "tests/support/finite_difference.h"
#include "tests/support/random_state.h"
#include "tests/support/test_models.h"
#include "workbench/common/number_format.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/nlp/nlp_function.h"
#include "workbench/nlp/sparse_nlp.h"

namespace workbench {
namespace {

using testing::Body;
using testing::CentralDifferenceJacobian;
using testing::Coordinate;
using testing::JetJacobian;
using testing::RandomConfiguration;
using testing::RandomVector;
using testing::RelativeDifference;

constexpr int kSamples = 25;

// A measured figure for the test report, in scientific notation.
std::string Sci(double value) {
  return FormatScientific(value, 3);
}  // random states per model and property

// Floating base, a prismatic slider, a revolute link, a welded tip body and
// two contact points: every joint type in one tree.
std::shared_ptr<const MultibodyModel> AllJointTypesModel() {
  ModelSpec spec;
  spec.name = "all_joint_types";
  spec.source = "<test>";
  spec.floor.slope = 0.1;  // rad, exercises the sloped-floor gap
  const BodySpec base =
      Body("base", "world", JointType::kFloating, Eigen::Vector2d::Zero(), 5.0,
           0.2, Eigen::Vector2d(0.05, -0.02));
  BodySpec slider =
      Body("slider", "base", JointType::kPrismatic, Eigen::Vector2d(0.2, 0.1),
           1.5, 0.03, Eigen::Vector2d(0.1, 0.0));
  slider.joint.angle_offset = 0.3;
  slider.joint.axis = Eigen::Vector2d(0.6, -0.8);
  slider.joint.coordinates = {Coordinate("slide", true)};
  BodySpec link =
      Body("link", "slider", JointType::kRevolute, Eigen::Vector2d(0.1, -0.05),
           2.0, 0.05, Eigen::Vector2d(0.0, -0.3));
  link.joint.angle_offset = -0.4;
  link.joint.coordinates = {Coordinate("pivot", true)};
  BodySpec tip =
      Body("tip", "link", JointType::kFixed, Eigen::Vector2d(0.0, -0.6), 0.5,
           0.01, Eigen::Vector2d(0.02, 0.03));
  tip.joint.angle_offset = 0.7;
  spec.bodies = {base, slider, link, tip};
  ContactPointSpec foot{"foot", "tip", Eigen::Vector2d(0.1, -0.1), 0};
  ContactPointSpec corner{"corner", "base", Eigen::Vector2d(-0.2, -0.1), 0};
  spec.contacts = {foot, corner};
  return std::make_shared<const MultibodyModel>(spec);
}

std::shared_ptr<const MultibodyModel> ModelByName(const std::string& name) {
  if (name == "all_joint_types") return AllJointTypesModel();
  return LoadModel(name);
}

class MultibodyPropertiesTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = ModelByName(GetParam()); }
  const MultibodyModel& model() const { return *model_; }
  int n() const { return model_->dof(); }

  std::shared_ptr<const MultibodyModel> model_;
  std::mt19937 rng_{20261213};
  double worst_bias_ = 0.0;
};

// A.0.1 and A.0.2: M = M^T and M > 0.
TEST_P(MultibodyPropertiesTest, MassMatrixIsSymmetricPositiveDefinite) {
  double worst_asymmetry = 0.0;
  double smallest_ratio = kInfinity;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::MatrixXd m = MassMatrix<double>(model(), q);
    worst_asymmetry =
        std::max(worst_asymmetry, (m - m.transpose()).cwiseAbs().maxCoeff() /
                                      m.cwiseAbs().maxCoeff());
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
    smallest_ratio = std::min(smallest_ratio, eig.minCoeff() / eig.maxCoeff());
  }
  EXPECT_LE(worst_asymmetry, 1e-14);
  EXPECT_GT(smallest_ratio, 1e-9);
  RecordProperty("min_eigenvalue_ratio", Sci(smallest_ratio));
  RecordProperty("max_relative_asymmetry", Sci(worst_asymmetry));
}

// A.0.3, A.0.4, A.0.5: with the Christoffel C, C != C^T in general while
// S = Mdot - 2C is skew-symmetric, so x^T S x = 0 for every x (A.0.5 asks
// for "positive definite"; for a skew matrix the quadratic form vanishes,
// which is the passivity property the appendix relies on).
TEST_P(MultibodyPropertiesTest, MdotMinusTwoCIsSkewSymmetric) {
  double worst_skew = 0.0;
  double worst_form = 0.0;
  double least_asymmetry = kInfinity;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const Eigen::MatrixXd c = CoriolisMatrix(model(), q, qd);
    const Eigen::MatrixXd mdot = MassMatrixTimeDerivative(model(), q, qd);
    const Eigen::MatrixXd skew = mdot - 2.0 * c;
    const double scale = std::max(1.0, mdot.cwiseAbs().maxCoeff());
    worst_skew = std::max(
        worst_skew, (skew + skew.transpose()).cwiseAbs().maxCoeff() / scale);
    const Eigen::VectorXd x = RandomVector(n(), 1.0, &rng_);
    worst_form = std::max(worst_form, std::abs(x.dot(skew * x)) / scale);
    if (c.cwiseAbs().maxCoeff() > 0.0) {
      least_asymmetry =
          std::min(least_asymmetry, (c - c.transpose()).cwiseAbs().maxCoeff() /
                                        c.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst_skew, 1e-12);
  EXPECT_LE(worst_form, 1e-12);
  RecordProperty("max_skew_residual", Sci(worst_skew));
  RecordProperty("max_quadratic_form", Sci(worst_form));
  if (n() > 1) {
    EXPECT_GT(least_asymmetry, 1e-3);  // A.0.3
  }
}

// Mdot from the one-direction Jet of M against a central difference of M
// along qd: dM/dt = lim (M(q + h qd) - M(q - h qd)) / 2h.
TEST_P(MultibodyPropertiesTest, MassMatrixTimeDerivativeMatchesDifference) {
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const double h = 1e-6;
    const Eigen::MatrixXd fd = (MassMatrix<double>(model(), q + h * qd) -
                                MassMatrix<double>(model(), q - h * qd)) /
                               (2 * h);
    EXPECT_LE(RelativeDifference(MassMatrixTimeDerivative(model(), q, qd), fd),
              1e-7);
  }
}

// Two roads to the bias forces: C(q, qd) qd + g(q) from the Christoffel
// symbols of the composite mass matrix, and RNEA with qdd = 0.
TEST_P(MultibodyPropertiesTest, ChristoffelBiasMatchesNewtonEuler) {
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const Eigen::VectorXd christoffel =
        CoriolisMatrix(model(), q, qd) * qd + GravityForces<double>(model(), q);
    const double diff =
        RelativeDifference(BiasForces<double>(model(), q, qd), christoffel);
    EXPECT_LE(diff, 1e-10);
    worst_bias_ = std::max(worst_bias_, diff);
  }
  RecordProperty("christoffel_vs_rnea", Sci(worst_bias_));
}

// RNEA(q, qd, qdd) - RNEA(q, qd, 0) = M(q) qdd (recursive road versus the
// composite-inertia road).
TEST_P(MultibodyPropertiesTest, NewtonEulerMatchesMassMatrix) {
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const Eigen::VectorXd qdd = RandomVector(n(), 5.0, &rng_);
    const Eigen::VectorXd rnea = InverseDynamics<double>(model(), q, qd, qdd) -
                                 BiasForces<double>(model(), q, qd);
    EXPECT_LE(RelativeDifference(rnea, MassMatrix<double>(model(), q) * qdd),
              1e-11);
  }
}

// g(q) = dV/dq (Jet gradient of the potential energy) and the kinetic
// energy from body velocities equals 1/2 qd^T M qd.
TEST_P(MultibodyPropertiesTest, EnergiesMatchMassMatrixAndGravity) {
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const double kinetic = KineticEnergy<double>(model(), q, qd);
    const double quadratic = 0.5 * qd.dot(MassMatrix<double>(model(), q) * qd);
    EXPECT_NEAR(kinetic, quadratic, 1e-11 * std::max(1.0, kinetic));
    const Eigen::MatrixXd dv = JetJacobian(
        [&](const VectorX<Jet1>& qj) {
          VectorX<Jet1> v(1);
          v[0] = PotentialEnergy<Jet1>(model(), qj);
          return v;
        },
        q);
    EXPECT_LE(
        RelativeDifference(dv.transpose(), GravityForces<double>(model(), q)),
        1e-11);
  }
}

// Forward dynamics followed by the inverse-dynamics residual returns the
// input: M qdd + C qd + g - B u - J^T lambda = 0 for qdd = FD(q, qd, u, l).
TEST_P(MultibodyPropertiesTest, ForwardThenInverseDynamicsIsIdentity) {
  double worst = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const Eigen::VectorXd u =
        RandomVector(model().actuated_count(), 20.0, &rng_);
    const Eigen::VectorXd lambda =
        RandomVector(2 * model().contact_count(), 200.0, &rng_);
    const Eigen::VectorXd qdd =
        ForwardDynamics<double>(model(), q, qd, u, lambda);
    const Eigen::VectorXd residual =
        InverseDynamicsResidual<double>(model(), q, qd, qdd, u, lambda);
    const Eigen::VectorXd forces =
        GeneralizedForces<double>(model(), q, qd, u, lambda);
    worst = std::max(worst, residual.cwiseAbs().maxCoeff() /
                                std::max(1.0, forces.cwiseAbs().maxCoeff()));
  }
  EXPECT_LE(worst, 1e-9);
  RecordProperty("forward_inverse_residual", Sci(worst));
}

// Contact kinematics: J_perp = d(phi)/dq (Jet) and J_par qd = slip velocity;
// the velocity from the forward pass equals J_p qd; J^T lambda does the
// same virtual work as the world forces at the points.
TEST_P(MultibodyPropertiesTest, ContactKinematicsAreConsistent) {
  const int c = model().contact_count();
  if (c == 0) GTEST_SKIP() << "model has no contact points";
  const Eigen::Vector2d normal = FloorNormal(model().floor());
  const Eigen::Vector2d tangent = FloorTangent(model().floor());
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(model(), &rng_);
    const Eigen::VectorXd qd = RandomVector(n(), 2.0, &rng_);
    const Eigen::MatrixXd dphi = JetJacobian(
        [&](const VectorX<Jet1>& qj) { return Gap<Jet1>(model(), qj); }, q);
    EXPECT_LE(RelativeDifference(NormalJacobian<double>(model(), q), dphi),
              1e-12);
    EXPECT_LE(RelativeDifference(TangentJacobian<double>(model(), q) * qd,
                                 SlipVelocity<double>(model(), q, qd)),
              1e-12);
    const Eigen::Matrix2Xd velocities =
        ContactVelocities<double>(model(), q, qd);
    const Eigen::VectorXd lambda = RandomVector(2 * c, 100.0, &rng_);
    double point_power = 0.0;
    for (int k = 0; k < c; ++k) {
      const MultibodyModel::ContactPoint& point = model().contacts()[k];
      const Eigen::Matrix2Xd jp =
          PointJacobian<double>(model(), q, point.body, point.position);
      EXPECT_LE(RelativeDifference(jp * qd, velocities.col(k)), 1e-12);
      point_power +=
          (normal * lambda[k] + tangent * lambda[c + k]).dot(velocities.col(k));
    }
    const double generalized_power =
        ContactGeneralizedForce<double>(model(), q, lambda).dot(qd);
    EXPECT_NEAR(generalized_power, point_power,
                1e-10 * std::max(1.0, std::abs(point_power)));
  }
}

// Jet (ceres::Jet<double, 8>, chunked) derivatives of forward dynamics,
// contact positions and contact velocities against central differences.
TEST_P(MultibodyPropertiesTest, JetDerivativesMatchFiniteDifferences) {
  const int m = model().actuated_count();
  const int c = model().contact_count();
  const int nz = 2 * n() + m + 2 * c;  // z = (q, qd, u, lambda)
  auto split = [&](const auto& z) {
    return std::make_tuple(z.head(n()), z.segment(n(), n()),
                           z.segment(2 * n(), m), z.tail(2 * c));
  };
  auto forward = [&](const auto& z) {
    using T = typename std::decay_t<decltype(z)>::Scalar;
    const auto [q, qd, u, lambda] = split(z);
    return VectorX<T>(ForwardDynamics<T>(model(), q, qd, u, lambda));
  };
  auto positions = [&](const auto& z) {
    using T = typename std::decay_t<decltype(z)>::Scalar;
    const Eigen::Matrix<T, 2, Eigen::Dynamic> p =
        ContactPositions<T>(model(), z.head(n()));
    return VectorX<T>(Eigen::Map<const VectorX<T>>(p.data(), p.size()));
  };
  auto velocities = [&](const auto& z) {
    using T = typename std::decay_t<decltype(z)>::Scalar;
    const Eigen::Matrix<T, 2, Eigen::Dynamic> v =
        ContactVelocities<T>(model(), z.head(n()), z.segment(n(), n()));
    return VectorX<T>(Eigen::Map<const VectorX<T>>(v.data(), v.size()));
  };
  double worst_forward = 0.0, worst_kinematics = 0.0;
  for (int s = 0; s < 5; ++s) {
    Eigen::VectorXd z(nz);
    z << RandomConfiguration(model(), &rng_), RandomVector(n(), 2.0, &rng_),
        RandomVector(m, 20.0, &rng_), RandomVector(2 * c, 100.0, &rng_);
    worst_forward = std::max(
        worst_forward,
        RelativeDifference(JetJacobian(forward, z),
                           CentralDifferenceJacobian(forward, z, 1e-6)));
    if (c > 0) {
      worst_kinematics = std::max(
          {worst_kinematics,
           RelativeDifference(JetJacobian(positions, z),
                              CentralDifferenceJacobian(positions, z, 1e-6)),
           RelativeDifference(JetJacobian(velocities, z),
                              CentralDifferenceJacobian(velocities, z, 1e-6))});
    }
  }
  EXPECT_LE(worst_forward, 1e-6);
  EXPECT_LE(worst_kinematics, 1e-7);
  RecordProperty("forward_dynamics_fd_rel", Sci(worst_forward));
  RecordProperty("contact_kinematics_fd_rel", Sci(worst_kinematics));
}

// Second derivatives by forward over reverse (TapedJet2, the library's
// instantiation, through BlockWeightedHessian): the Hessian of w^T qdd(z) (a
// scalar) against central differences of its Jet1 gradient.
TEST_P(MultibodyPropertiesTest, TapedSecondDerivativesMatchDifferences) {
  const int m = model().actuated_count();
  const int nz = 2 * n() + m;  // z = (q, qd, u), no contact force
  const Eigen::VectorXd weights = RandomVector(n(), 1.0, &rng_);
  auto objective = [&](const auto& z) {
    using T = typename std::decay_t<decltype(z)>::Scalar;
    const VectorX<T> lambda(0);
    const VectorX<T> qdd = ForwardDynamics<T>(
        model(), z.head(n()), z.segment(n(), n()), z.tail(m), lambda);
    T value = FromDouble<T>(0.0);
    for (int i = 0; i < n(); ++i) value += FromDouble<T>(weights[i]) * qdd[i];
    return value;
  };
  Eigen::VectorXd z(nz);
  z << RandomConfiguration(model(), &rng_), RandomVector(n(), 2.0, &rng_),
      RandomVector(m, 20.0, &rng_);
  // The library's forward-over-reverse Hessian of w^T qdd as a block.
  const auto block =
      MakeNlpFunction("weighted_qdd", nz, 1, [&](const auto* zp, auto* c) {
        using T = std::remove_const_t<std::remove_pointer_t<decltype(zp)>>;
        c[0] = objective(Eigen::Map<const VectorX<T>>(zp, nz));
      });
  const Eigen::MatrixXd hessian =
      BlockWeightedHessian(*block, z, Eigen::VectorXd::Ones(1));
  auto gradient = [&](const Eigen::VectorXd& x) {
    const Eigen::MatrixXd g = JetJacobian(
        [&](const VectorX<Jet1>& xj) {
          VectorX<Jet1> v(1);
          v[0] = objective(xj);
          return v;
        },
        x);
    return Eigen::VectorXd(g.transpose());
  };
  const Eigen::MatrixXd fd = CentralDifferenceJacobian(gradient, z, 1e-5);
  EXPECT_LE((hessian - hessian.transpose()).cwiseAbs().maxCoeff(),
            1e-9 * std::max(1.0, hessian.cwiseAbs().maxCoeff()));
  EXPECT_LE(RelativeDifference(hessian, fd), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, MultibodyPropertiesTest,
                         ::testing::Values("walker", "walker_pin_feet",
                                           "pendulum", "monoped",
                                           "all_joint_types"));

// The standing pose of the walker puts heels and toes on the floor, the
// ankles 0.0908 m and the head 1.8 m above it (Table 4.1 lengths).
TEST(WalkerModelTest, StandingPoseGeometry) {
  const auto model = LoadModel("walker");
  ASSERT_EQ(model->dof(), 9);
  ASSERT_EQ(model->contact_count(), 11);
  ASSERT_EQ(model->actuated_count(), 6);
  const MultibodyModel::Pose* standing = model->FindPose("standing");
  ASSERT_NE(standing, nullptr);
  const Eigen::VectorXd gap = Gap<double>(*model, standing->q);
  for (const char* name : {"heel_r", "toe_r", "heel_l", "toe_l"}) {
    EXPECT_NEAR(gap[model->FindContact(name)], 0.0, 1e-12) << name;
  }
  EXPECT_NEAR(gap[model->FindContact("ankle_r")], 0.0908, 1e-12);
  EXPECT_NEAR(gap[model->FindContact("knee_r")], 0.0908 + 0.433, 1e-12);
  EXPECT_NEAR(gap[model->FindContact("hip_l")], 0.0908 + 0.433 + 0.42, 1e-12);
  EXPECT_NEAR(gap[model->FindContact("head")], 0.9438 + 0.8562, 1e-12);
  // Toe ahead of the ankle (+x) by 0.1467 m, heel behind by 0.0583 m.
  const Eigen::Matrix2Xd p = ContactPositions<double>(*model, standing->q);
  const int ankle = model->FindContact("ankle_r");
  EXPECT_NEAR(p(0, model->FindContact("toe_r")) - p(0, ankle), 0.1467, 1e-12);
  EXPECT_NEAR(p(0, model->FindContact("heel_r")) - p(0, ankle), -0.0583, 1e-12);
  EXPECT_NEAR(model->total_mass(), 70.9819 + 2 * (12.11 + 7.0238 + 1.8762),
              1e-9);
  // Effort limits of Table 4.1, in control order hip, knee, ankle (x2).
  const Eigen::VectorXd effort = model->EffortLimit();
  EXPECT_DOUBLE_EQ(effort[0], 100.0);
  EXPECT_DOUBLE_EQ(effort[1], 50.0);
  EXPECT_DOUBLE_EQ(effort[2], 100.0);
  EXPECT_DOUBLE_EQ(model->PositionLower()[model->FindCoordinate("hip_r")],
                   0.8 * M_PI);
  EXPECT_DOUBLE_EQ(model->PositionUpper()[model->FindCoordinate("hip_r")],
                   5.0 / 3.0 * M_PI);
}

// Flexion conventions: hip above pi moves the knee forward, a negative knee
// angle moves the ankle backwards relative to the knee.
TEST(WalkerModelTest, JointAngleConventions) {
  const auto model = LoadModel("walker");
  Eigen::VectorXd q = model->FindPose("standing")->q;
  q[model->FindCoordinate("hip_r")] = M_PI + 0.5;
  q[model->FindCoordinate("knee_r")] = -0.8;
  const Eigen::Matrix2Xd p = ContactPositions<double>(*model, q);
  const double hip_x = p(0, model->FindContact("hip_r"));
  const double knee_x = p(0, model->FindContact("knee_r"));
  EXPECT_NEAR(knee_x - hip_x, 0.42 * std::sin(0.5), 1e-12);
  const double ankle_x = p(0, model->FindContact("ankle_r"));
  EXPECT_NEAR(ankle_x - knee_x, 0.433 * std::sin(0.5 - 0.8), 1e-12);
}

TEST(PinFeetWalkerModelTest, WeldedAnklesAndSevenContacts) {
  const auto model = LoadModel("walker_pin_feet");
  EXPECT_EQ(model->dof(), 7);
  EXPECT_EQ(model->actuated_count(), 4);
  EXPECT_EQ(model->contact_count(), 7);
  const auto walker = LoadModel("walker");
  EXPECT_NEAR(model->total_mass(), walker->total_mass(), 1e-12);
  const Eigen::VectorXd gap =
      Gap<double>(*model, model->FindPose("standing")->q);
  EXPECT_NEAR(gap[model->FindContact("foot_r")], 0.0, 1e-12);
  EXPECT_NEAR(gap[model->FindContact("foot_l")], 0.0, 1e-12);
}

}  // namespace
}  // namespace workbench
