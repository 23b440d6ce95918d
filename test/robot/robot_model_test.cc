#include "ecgrasp/robot/robot_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ecgrasp::robot {
namespace {

const std::string kUrdfDir = std::string(ECGRASP_DATA_DIR) + "/urdf/";

// The WAM's standard-DH table, robot-facts.md 1.1 ([LB] wam7w.conf), typed in again here so
// that the URDF is checked against the table and not against itself.
struct DhRow {
  double a_m;
  double alpha_rad;
  double d_m;
};
constexpr DhRow kWamDh[7] = {
    {0.0, -M_PI / 2, 0.0}, {0.0, M_PI / 2, 0.0}, {0.045, -M_PI / 2, 0.55}, {-0.045, M_PI / 2, 0.0},
    {0.0, -M_PI / 2, 0.3}, {0.0, M_PI / 2, 0.0}, {0.0, 0.0, 0.0609}};
// The DH base frame (J1/J2 intersection) above the mounting plane, robot-facts.md 1.1.
constexpr double kDhBaseHeight_m = 0.346;

// A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha), [LB] kinematics.c.
Eigen::Isometry3d DhTransform(const DhRow& row, double theta_rad) {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
  A.rotate(Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ()));
  A.translate(Eigen::Vector3d(0.0, 0.0, row.d_m));
  A.translate(Eigen::Vector3d(row.a_m, 0.0, 0.0));
  A.rotate(Eigen::AngleAxisd(row.alpha_rad, Eigen::Vector3d::UnitX()));
  return A;
}

// X_WD_i for i = 0..7, W = the mounting plane frame (wam_base).
std::vector<Eigen::Isometry3d> DhFrames(const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X_WD(1, Eigen::Isometry3d::Identity());
  X_WD[0].translation() = Eigen::Vector3d(0.0, 0.0, kDhBaseHeight_m);
  for (int i = 0; i < 7; ++i) X_WD.push_back(X_WD.back() * DhTransform(kWamDh[i], q[i]));
  return X_WD;
}

double AngleBetween(const Eigen::Matrix3d& R_WA, const Eigen::Matrix3d& R_WB) {
  return Eigen::AngleAxisd(R_WA.transpose() * R_WB).angle();
}

Eigen::VectorXd RandomConfiguration(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_joints());
  for (int i = 0; i < model.num_joints(); ++i) {
    std::uniform_real_distribution<double> u(model.joint_limits()[i].lower,
                                             model.joint_limits()[i].upper);
    q[i] = u(rng);
  }
  return q;
}

RobotModel Wam7Bh262() { return RobotModel::FromUrdfFile(kUrdfDir + "wam7_bh262.urdf"); }

std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// In the build tree, the source tree's URDF (the installed layouts are checked by the installed
// consumer and the Python wheel tests).
TEST(RobotModelTest, DefaultUrdfIsTheBundledOne) {
  EXPECT_EQ(std::filesystem::weakly_canonical(DefaultUrdfPath()),
            std::filesystem::weakly_canonical(kUrdfDir + "wam7_bh262.urdf"));
  EXPECT_EQ(RobotModel::FromUrdfFile(DefaultUrdfPath()).num_joints(), 7);
}

TEST(RobotModelTest, LoadsTheArmChain) {
  const RobotModel model = Wam7Bh262();
  ASSERT_EQ(model.num_joints(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(model.joint_names()[i], "wam_j" + std::to_string(i + 1));
  const std::vector<std::string> links = {"wam_base",  "wam_link1", "wam_link2", "wam_link3",
                                          "wam_link4", "wam_link5", "wam_link6", "wam_link7",
                                          "ft_sensor", "bh_palm"};
  EXPECT_EQ(model.link_names(), links);
  EXPECT_EQ(model.LinkIndex("ft_sensor"), 8);
  // [JHU] limits, robot-facts.md 1.3.
  EXPECT_DOUBLE_EQ(model.joint_limits()[3].lower, -0.9);
  EXPECT_NEAR(model.joint_limits()[3].upper, M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(model.joint_limits()[4].lower, -4.8);
  EXPECT_DOUBLE_EQ(model.joint_limits()[6].upper, 2.95);
  EXPECT_DOUBLE_EQ(model.joint_limits()[0].velocity, 1.5708);
  EXPECT_THROW(model.LinkIndex("bh_f3_tip"), std::invalid_argument);
}

TEST(RobotModelTest, ForwardKinematicsMatchesTheDhTable) {
  const RobotModel arm_and_hand = Wam7Bh262();
  const RobotModel arm = RobotModel::FromUrdfFile(kUrdfDir + "wam7.urdf", "wam_base", "wam_link7");
  ASSERT_EQ(arm.num_joints(), 7);
  Eigen::Isometry3d X_L7Flange = Eigen::Isometry3d::Identity();
  X_L7Flange.translation().z() = kWamDh[6].d_m;
  std::mt19937_64 rng(20150526);
  double max_position_error_m = 0.0;
  double max_angle_error_rad = 0.0;
  double max_axis_error = 0.0;
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(arm_and_hand, rng);
    const std::vector<Eigen::Isometry3d> X_WD = DhFrames(q);
    const std::vector<Eigen::Isometry3d> X_WL = arm_and_hand.ForwardKinematics(q);
    // The flange frame, three ways: wam7.urdf's link 7 + d7, ft_sensor, and the palm (the hand
    // mounts directly on the flange with the axes of DH frame 7).
    const std::vector<Eigen::Isometry3d> flanges = {arm.EndPose(q) * X_L7Flange,
                                                    X_WL[arm_and_hand.LinkIndex("ft_sensor")],
                                                    X_WL[arm_and_hand.LinkIndex("bh_palm")]};
    for (const Eigen::Isometry3d& X_WF : flanges) {
      max_position_error_m =
          std::max(max_position_error_m, (X_WF.translation() - X_WD[7].translation()).norm());
      max_angle_error_rad =
          std::max(max_angle_error_rad, AngleBetween(X_WF.linear(), X_WD[7].linear()));
    }
    // Joint i of the URDF turns about z of wam_link<i>, which must be DH axis z_{i-1}, and
    // its origin must lie on that axis.
    for (int i = 1; i <= 7; ++i) {
      const Eigen::Vector3d z_WL = X_WL[i].linear().col(2);
      const Eigen::Vector3d z_WD = X_WD[i - 1].linear().col(2);
      const Eigen::Vector3d offset = X_WL[i].translation() - X_WD[i - 1].translation();
      max_axis_error = std::max(max_axis_error, (z_WL - z_WD).norm());
      max_axis_error = std::max(max_axis_error, (offset - offset.dot(z_WD) * z_WD).norm());
    }
  }
  std::cout << "FK vs DH over 50 configurations: max position error " << max_position_error_m
            << " m, max angle error " << max_angle_error_rad << " rad, max joint-axis error "
            << max_axis_error << "\n";
  EXPECT_LT(max_position_error_m, 1e-3);
  EXPECT_LT(max_angle_error_rad, 0.1 * M_PI / 180.0);
  EXPECT_LT(max_axis_error, 1e-6);
}

TEST(RobotModelTest, ArmPointsStraightUpAtZero) {
  // robot-facts.md 1.1: flange at (0, 0, 0.9109) above the DH base at q = 0.
  const Eigen::Isometry3d X_WP = Wam7Bh262().EndPose(Eigen::VectorXd::Zero(7));
  EXPECT_LT((X_WP.translation() - Eigen::Vector3d(0.0, 0.0, 0.346 + 0.9109)).norm(), 1e-9);
  EXPECT_LT(AngleBetween(X_WP.linear(), Eigen::Matrix3d::Identity()), 1e-9);
}

TEST(RobotModelTest, HandGeometryMatchesTheLinkConstants) {
  const std::string bh262 = kUrdfDir + "bh262.urdf";
  // F3 at q = 0: flexion axis at (0, A1, Dw), proximal link A2 along +y, distal link A3
  // pre-bent by Phi3 = 42 deg towards the approach direction +z.
  const RobotModel f3 = RobotModel::FromUrdfFile(bh262, "bh_palm", "bh_f3_proximal");
  EXPECT_LT((f3.EndPose(Eigen::VectorXd::Zero(1)).translation() - Eigen::Vector3d(0, 0.05, 0.0754))
                .norm(),
            1e-9);
  // Closing F3 by 90 deg turns its proximal link to +z.
  const Eigen::Isometry3d X_PF3 = f3.EndPose(Eigen::VectorXd::Constant(1, M_PI / 2));
  EXPECT_LT((X_PF3.linear().col(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  // The F3 tip: the distal joint follows the proximal one at 0.3333 on top of the pre-bend.
  const RobotModel f3_tip = RobotModel::FromUrdfFile(bh262, "bh_palm", "bh_f3_tip");
  ASSERT_EQ(f3_tip.joint_names(), std::vector<std::string>{"bh_f3_prox"});
  const double phi3 = 42.0 * M_PI / 180.0;
  for (const double theta : {0.0, 0.7, 2.4}) {
    const double distal = theta + 0.3333 * theta + phi3;
    const Eigen::Vector3d p_PTip(0.0, 0.05 + 0.07 * std::cos(theta) + 0.05 * std::cos(distal),
                                 0.0754 + 0.07 * std::sin(theta) + 0.05 * std::sin(distal));
    EXPECT_LT((f3_tip.EndPose(Eigen::VectorXd::Constant(1, theta)).translation() - p_PTip).norm(),
              1e-7)
        << "theta " << theta;
  }
  // F1 spread by pi/2 points along -x from its spread axis at (-Aw, 0).
  const RobotModel f1 = RobotModel::FromUrdfFile(bh262, "bh_palm", "bh_f1_proximal");
  ASSERT_EQ(f1.joint_names(), (std::vector<std::string>{"bh_spread_1", "bh_f1_prox"}));
  const Eigen::Isometry3d X_PF1 = f1.EndPose(Eigen::Vector2d(M_PI / 2, 0.0));
  EXPECT_LT((X_PF1.translation() - Eigen::Vector3d(-0.075, 0.0, 0.0754)).norm(), 1e-9);
  // The grasp reference point, 0.120 in front of the mount face ([JHU]).
  const RobotModel grasp = RobotModel::FromUrdfFile(bh262, "bh_palm", "bh_grasp_frame");
  EXPECT_EQ(grasp.num_joints(), 0);
  EXPECT_LT((grasp.EndPose(Eigen::VectorXd(0)).translation() - Eigen::Vector3d(0, 0, 0.12)).norm(),
            1e-12);
}

// The arm to the palm, and a finger to its tip through the mimic distal joint.
class JacobianTest : public ::testing::TestWithParam<std::array<const char*, 3>> {};

TEST_P(JacobianTest, MatchesFiniteDifferences) {
  const RobotModel model =
      RobotModel::FromUrdfFile(kUrdfDir + GetParam()[0], GetParam()[1], GetParam()[2]);
  const int n = model.num_joints();
  std::mt19937_64 rng(7);
  constexpr double h = 1e-6;
  double max_error = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(model, rng);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = model.PalmJacobian(q);
    ASSERT_EQ(J.cols(), n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd q_plus = q;
      Eigen::VectorXd q_minus = q;
      q_plus[j] += h;
      q_minus[j] -= h;
      const Eigen::Isometry3d X_plus = model.EndPose(q_plus);
      const Eigen::Isometry3d X_minus = model.EndPose(q_minus);
      const Eigen::AngleAxisd dR(X_plus.linear() * X_minus.linear().transpose());
      Eigen::Matrix<double, 6, 1> column;
      column.head<3>() = dR.angle() * dR.axis() / (2.0 * h);
      column.tail<3>() = (X_plus.translation() - X_minus.translation()) / (2.0 * h);
      max_error = std::max(max_error, (column - J.col(j)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(max_error, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Chains, JacobianTest,
    ::testing::Values(std::array<const char*, 3>{"wam7_bh262.urdf", "wam_base", "bh_palm"},
                      std::array<const char*, 3>{"wam7_bh262.urdf", "wam_base", "bh_f1_tip"},
                      std::array<const char*, 3>{"bh262.urdf", "bh_palm", "bh_f2_tip"}));

TEST(RobotModelTest, IkReachesTargetsFromForwardKinematics) {
  const RobotModel model = Wam7Bh262();
  std::mt19937_64 rng(2015);
  const Eigen::VectorXd q_seed = Eigen::VectorXd::Zero(7);
  int successes = 0;
  int total_iterations = 0;
  double max_position_error_m = 0.0;
  double max_angle_error_rad = 0.0;
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::Isometry3d X_WTarget = model.EndPose(RandomConfiguration(model, rng));
    const IkResult result = model.SolveIk(X_WTarget, q_seed);
    total_iterations += result.iterations;
    ASSERT_TRUE(model.IsWithinLimits(result.q));
    // Independent check of the reported result.
    const Eigen::Isometry3d X_WE = model.EndPose(result.q);
    const double position_error_m = (X_WE.translation() - X_WTarget.translation()).norm();
    const double angle_error_rad = AngleBetween(X_WE.linear(), X_WTarget.linear());
    EXPECT_NEAR(result.position_error_m, position_error_m, 1e-9);
    EXPECT_NEAR(result.angle_error_rad, angle_error_rad, 1e-9);
    if (result.success && position_error_m < 1e-3 && angle_error_rad < 0.5 * M_PI / 180.0) {
      ++successes;
    }
    max_position_error_m = std::max(max_position_error_m, position_error_m);
    max_angle_error_rad = std::max(max_angle_error_rad, angle_error_rad);
  }
  std::cout << "IK: " << successes << "/50 reached, max position error " << max_position_error_m
            << " m, max angle error " << max_angle_error_rad << " rad, " << total_iterations
            << " iterations in all\n";
  EXPECT_EQ(successes, 50);
}

TEST(RobotModelTest, IkIsDeterministic) {
  const RobotModel model = Wam7Bh262();
  std::mt19937_64 rng(3);
  const Eigen::Isometry3d X_WTarget = model.EndPose(RandomConfiguration(model, rng));
  const IkResult a = model.SolveIk(X_WTarget, Eigen::VectorXd::Zero(7));
  const IkResult b = model.SolveIk(X_WTarget, Eigen::VectorXd::Zero(7));
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RobotModelTest, IkReportsUnreachableTargets) {
  const RobotModel model = Wam7Bh262();
  Eigen::Isometry3d X_WTarget = Eigen::Isometry3d::Identity();
  X_WTarget.translation() = Eigen::Vector3d(3.0, 0.0, 0.5);
  const IkResult result = model.SolveIk(X_WTarget, Eigen::VectorXd::Zero(7));
  EXPECT_FALSE(result.success);
  EXPECT_GT(result.position_error_m, 1.0);
  EXPECT_TRUE(model.IsWithinLimits(result.q));
  EXPECT_GT(result.iterations, 0);
}

TEST(RobotModelTest, MassesAreThoseOfTheUrdf) {
  // robot-facts.md: [LB] link masses 1..7, [JHU] palm, 2 knuckles, 3 proximal, 3 distal.
  const double arm_kg =
      10.7677 + 3.8749 + 1.8023 + 2.17266212 + 0.35655692 + 0.40915886 + 0.07548270;
  const double hand_kg = 0.50573 + 2 * 0.14109 + 3 * 0.062139 + 3 * 0.041377;
  const RobotModel model = Wam7Bh262();
  double total_kg = 0.0;
  for (const LinkMass& link_mass : model.link_masses()) total_kg += link_mass.mass_kg;
  EXPECT_NEAR(total_kg, arm_kg + hand_kg, 1e-9);
  // Everything beyond the palm is lumped into it.
  EXPECT_NEAR(model.link_masses()[model.LinkIndex("bh_palm")].mass_kg, hand_kg, 1e-9);
  EXPECT_DOUBLE_EQ(model.link_masses()[model.LinkIndex("ft_sensor")].mass_kg, 0.0);
}

TEST(RobotModelTest, GravityTorquesAreTheGradientOfPotentialEnergy) {
  const RobotModel model = Wam7Bh262();
  const Eigen::Vector3d g_W(0.0, 0.0, -9.81);
  auto potential_energy = [&model, &g_W](const Eigen::VectorXd& q) {
    const std::vector<Eigen::Isometry3d> X_WL = model.ForwardKinematics(q);
    double energy = 0.0;
    for (std::size_t k = 0; k < X_WL.size(); ++k) {
      const LinkMass& link_mass = model.link_masses()[k];
      energy -= link_mass.mass_kg * g_W.dot(X_WL[k] * link_mass.p_LCm);
    }
    return energy;
  };
  std::mt19937_64 rng(11);
  constexpr double h = 1e-6;
  double max_error_N_m = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(model, rng);
    EXPECT_EQ(model.GravityTorques(q, Eigen::Vector3d::Zero()), Eigen::VectorXd::Zero(7));
    const Eigen::VectorXd tau = model.GravityTorques(q, g_W);
    // J1 turns about the vertical: gravity never loads it.
    EXPECT_NEAR(tau[0], 0.0, 1e-9);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd q_plus = q;
      Eigen::VectorXd q_minus = q;
      q_plus[j] += h;
      q_minus[j] -= h;
      const double dV_dq = (potential_energy(q_plus) - potential_energy(q_minus)) / (2.0 * h);
      max_error_N_m = std::max(max_error_N_m, std::abs(dV_dq - tau[j]));
    }
  }
  EXPECT_LT(max_error_N_m, 1e-5);
}

TEST(RobotModelTest, RejectsBadConfigurations) {
  const RobotModel model = Wam7Bh262();
  EXPECT_THROW(model.ForwardKinematics(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(model.PalmJacobian(Eigen::VectorXd::Constant(7, NAN)), std::invalid_argument);
  EXPECT_THROW(model.GravityTorques(Eigen::VectorXd::Zero(8), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(model.SolveIk(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  IkOptions options;
  options.max_iterations_per_attempt = 0;
  EXPECT_THROW(model.SolveIk(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(7), options),
               std::invalid_argument);
  EXPECT_THROW(model.Clamp(Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

// Runs `f`, expects an exception of type E whose message contains `needle`.
template <typename E, typename F>
void ExpectThrowMentioning(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(RobotModelTest, BadFilesThrowNamingTheFile) {
  const std::string missing = kUrdfDir + "no_such_robot.urdf";
  ExpectThrowMentioning<std::runtime_error>([&] { RobotModel::FromUrdfFile(missing); }, missing);

  const std::string malformed = WriteTempFile("robot_model_test_malformed.urdf",
                                              "<robot name='x'><link name='a'/><joint name='j' "
                                              "type='revolute'><parent link='a'/>");
  ExpectThrowMentioning<std::runtime_error>([&] { RobotModel::FromUrdfFile(malformed, "a", "a"); },
                                            malformed);
  // A revolute joint without limits: well-formed XML, invalid URDF; urdfdom's reason is kept.
  const std::string no_limits =
      WriteTempFile("robot_model_test_no_limits.urdf",
                    "<robot name='x'><link name='a'/><link name='b'/><joint name='j' "
                    "type='revolute'><parent link='a'/><child link='b'/></joint></robot>");
  ExpectThrowMentioning<std::runtime_error>([&] { RobotModel::FromUrdfFile(no_limits, "a", "b"); },
                                            "does not specify limits");
  // urdfdom quotes the file in its reasons: a newline there is escaped (found by fuzzing).
  try {
    RobotModel::FromUrdfString(
        "<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='revolute'>"
        "<parent link='a'/><child link='b'/><axis xyz='0 1\nx 0'/>"
        "<limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>",
        "a", "b", "axis.urdf");
    ADD_FAILURE() << "a malformed axis accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find("Malformed axis element"), std::string::npos) << what;
  }
  // Joints that form a cycle (urdfdom would leak its link tree; found by fuzzing), or a link
  // with two parents, are refused before urdfdom builds the tree.
  auto joint = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name='") + name + "' type='fixed'><parent link='" + parent +
           "'/><child link='" + child + "'/></joint>";
  };
  const std::string links = "<robot name='x'><link name='a'/><link name='b'/><link name='c'/>";
  ExpectThrowMentioning<std::runtime_error>(
      [&] {
        RobotModel::FromUrdfString(links + joint("j1", "a", "b") + joint("j2", "b", "c") +
                                       joint("j3", "c", "b") + "</robot>",
                                   "a", "c", "cycle.urdf");
      },
      "'cycle.urdf' is not a valid URDF: link 'b' is the child of joints 'j1' and 'j3'");
  ExpectThrowMentioning<std::runtime_error>(
      [&] {
        RobotModel::FromUrdfString(
            links + joint("j1", "b", "c") + joint("j2", "c", "b") + "</robot>", "a", "c",
            "loop.urdf");
      },
      "'loop.urdf' is not a valid URDF: the joints form a cycle through link 'b'");
  // The same cycle behind a broken tag, which urdfdom's parser reads past (it leaked; found by
  // fuzzing): XML that is not well-formed is refused first.
  ExpectThrowMentioning<std::runtime_error>(
      [&] {
        RobotModel::FromUrdfString(
            links + "<=ylinder/>" + joint("j1", "b", "c") + joint("j2", "c", "b") + "</robot>", "a",
            "c", "broken.urdf");
      },
      "'broken.urdf' is not a valid URDF: not well-formed XML (XML_ERROR_PARSING at line 1)");
}

TEST(RobotModelTest, BadChainsThrowNamingTheLink) {
  const std::string path = kUrdfDir + "wam7_bh262.urdf";
  ExpectThrowMentioning<std::invalid_argument>(
      [&] { RobotModel::FromUrdfFile(path, "wam_base", "wam_link8"); }, "wam_link8");
  ExpectThrowMentioning<std::invalid_argument>(
      [&] { RobotModel::FromUrdfFile(path, "shoulder", "bh_palm"); }, "shoulder");
  ExpectThrowMentioning<std::invalid_argument>(
      [&] { RobotModel::FromUrdfFile(path, "bh_palm", "wam_link1"); }, "not a descendant");
  // bh_spread_2 mimics bh_spread_1, which is not in this chain: an ordinary joint here.
  EXPECT_EQ(RobotModel::FromUrdfFile(path, "bh_palm", "bh_f2_tip").joint_names(),
            (std::vector<std::string>{"bh_spread_2", "bh_f2_prox"}));
  const std::string mimic_of_mimic =
      "<robot name='x'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j1' type='revolute'><parent link='a'/><child link='b'/>"
      "<limit lower='0' upper='1' effort='1' velocity='1'/><mimic joint='j2'/></joint>"
      "<joint name='j2' type='revolute'><parent link='b'/><child link='c'/>"
      "<limit lower='0' upper='1' effort='1' velocity='1'/><mimic joint='j1'/></joint></robot>";
  ExpectThrowMentioning<std::invalid_argument>(
      [&] { RobotModel::FromUrdfString(mimic_of_mimic, "a", "c", "loop.urdf"); }, "loop.urdf");
}

}  // namespace
}  // namespace ecgrasp::robot
