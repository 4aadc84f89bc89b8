#include "dockplan/solver/motion/interception.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using ::testing::HasSubstr;
using testing::motion_chain;
using testing::motion_limits;
using testing::random_q;

// A vehicle whose grasp frame passes the TCP frame of a random configuration at t_dock, drifting
// sideways, reachable in time from a random start.
InterceptionInput drifting_case(std::mt19937_64& rng, double* t_dock) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const JointVector q_dock = random_q(rng, 0.8);
  const TipPose<double> tcp = motion_chain().tip_pose(q_dock.data());
  const GraspAttitude attitude = attitude_of_grasp(tcp.R_RT);
  const ApproachDirection& direction = attitude.direction;
  const Eigen::Vector3d v = (0.05 + 0.25 * unit(rng)) * direction.d() +
                            (0.2 * unit(rng) - 0.1) * direction.h() +
                            (0.2 * unit(rng) - 0.1) * direction.w();
  InterceptionInput in;
  in.q0 = random_q(rng);
  SynchronizedProfile p;
  synchronized_profile(motion_limits(), {in.q0, {}, q_dock, {}}, &p);
  *t_dock = p.duration() + 0.5 + unit(rng);
  in.vehicle = {tcp.p_RT - v * *t_dock, v, direction.R_DG(attitude.roll_rad)};
  in.horizon_s = *t_dock + 5.0;
  return in;
}

TEST(Interception, CatchesDriftingVehiclesOnTheGraspFrame) {
  InterceptionPlanner planner(motion_chain());
  std::mt19937_64 rng(31);
  for (int c = 0; c < 8; ++c) {
    double t_dock = 0.0;
    const InterceptionInput in = drifting_case(rng, &t_dock);
    InterceptionOutput out;
    ASSERT_EQ(planner.plan(in, &out), MotionResult::kOk) << "case " << c << ": " << out.message;
    // Earliest: never later than the docking time the case was built around.
    EXPECT_LE(out.T_s, t_dock + 1e-6) << "case " << c;
    EXPECT_LT(out.position_error_m, 1e-6);
    EXPECT_LT(out.orientation_error_rad, 1e-6);
    EXPECT_TRUE(out.limits.ok) << out.limits.violation;
    // Independently of the planner's own numbers: FK of the trajectory's end against p(T).
    JointVector q(5), v(5);
    out.trajectory.sample(out.T_s, q.data(), v.data(), nullptr);
    const TipPose<double> tcp = motion_chain().tip_pose(q.data());
    const Eigen::Vector3d p_T = in.vehicle.p0_m + in.vehicle.v_mps * out.T_s;
    EXPECT_LT((tcp.p_RT - p_T).norm(), 1e-6);
    EXPECT_LT((tcp.R_RT - in.vehicle.R_DG).norm(), 1e-5);
    EXPECT_LT(v.cwiseAbs().maxCoeff(), 1e-7);  // arrives at rest (default)
    out.trajectory.sample(0.0, q.data(), nullptr, nullptr);
    EXPECT_EQ(q, in.q0);
  }
}

// Joint speeds (as fractions of the limits) of the velocity-limit-weighted least-norm q̇ with
// J_v(q) q̇ = v: at most 1 means some q̇ within the limits moves the TCP with the vehicle.
double least_norm_speed_ratio(const JointVector& q, const Eigen::Vector3d& v) {
  Jacobian J;
  motion_chain().jacobian(q.data(), &J);
  const Eigen::MatrixXd A = J.topRows<3>() * motion_limits().velocity().asDiagonal();
  const Eigen::VectorXd y = A.transpose() * (A * A.transpose()).ldlt().solve(v);
  return y.cwiseAbs().maxCoeff();
}

TEST(Interception, MatchesTheVehiclesVelocityWhenAsked) {
  InterceptionOptions options;
  options.arrival = ArrivalVelocity::kMatchVehicle;
  InterceptionPlanner planner(motion_chain(), options), at_rest(motion_chain());
  std::mt19937_64 rng(33);
  int matched = 0;
  for (int c = 0; c < 12; ++c) {
    double t_dock = 0.0;
    const InterceptionInput in = drifting_case(rng, &t_dock);
    // Near a singularity no joint velocity within the limits moves the TCP with the vehicle
    // (Ipopt then reports local infeasibility): only ask where one exists.
    InterceptionOutput rest;
    ASSERT_EQ(at_rest.plan(in, &rest), MotionResult::kOk) << rest.message;
    if (least_norm_speed_ratio(rest.q_dock, in.vehicle.v_mps) > 0.9) continue;
    InterceptionOutput out;
    ASSERT_EQ(planner.plan(in, &out), MotionResult::kOk) << "case " << c << ": " << out.message;
    ++matched;
    EXPECT_LT(out.position_error_m, 1e-6);
    EXPECT_LT(out.orientation_error_rad, 1e-6);
    EXPECT_LT(out.velocity_error_mps, 1e-6);
    EXPECT_TRUE(out.limits.ok) << out.limits.violation;
    // Independently of the Jacobian: the TCP's motion over the last millisecond, by FK.
    constexpr double kDt = 1e-3;
    JointVector q_end(5), q_before(5);
    out.trajectory.sample(out.T_s, q_end.data(), nullptr, nullptr);
    out.trajectory.sample(out.T_s - kDt, q_before.data(), nullptr, nullptr);
    const Eigen::Vector3d v_fk = (motion_chain().tip_pose(q_end.data()).p_RT -
                                  motion_chain().tip_pose(q_before.data()).p_RT) / kDt;
    // Backward difference: O(kDt · |TCP acceleration|) from the true velocity.
    EXPECT_LT((v_fk - in.vehicle.v_mps).norm(), 5e-3) << "case " << c;
  }
  EXPECT_GE(matched, 6);
}

TEST(Interception, SaysSoWhenThePathHasNoDockingPose) {
  InterceptionPlanner planner(motion_chain());
  InterceptionInput in;
  in.q0 = JointVector::Zero(5);
  in.vehicle = {Eigen::Vector3d(5.0, 5.0, 3.0), Eigen::Vector3d(0.0, 0.2, 0.0),
                ApproachDirection(std::numbers::pi / 2, 0.0).R_DG()};
  in.horizon_s = 10.0;
  InterceptionOutput out;
  EXPECT_EQ(planner.plan(in, &out), MotionResult::kNoInterception);
  EXPECT_THAT(out.message, HasSubstr("no interception within the horizon of 10 s"));
  EXPECT_EQ(out.candidates, 0);
}

TEST(Interception, SaysSoWhenTheArmCannotArriveInTime) {
  InterceptionPlanner planner(motion_chain());
  std::mt19937_64 rng(32);
  double t_dock = 0.0;
  InterceptionInput in = drifting_case(rng, &t_dock);
  // The same path, but the grasp point is at the docking pose almost immediately: from a start
  // far away in joint space the arm cannot be there in time, and the horizon ends before any
  // other pose of the path.
  in.q0 = -0.9 * in.q0;
  in.vehicle.p0_m += in.vehicle.v_mps * (t_dock - 0.05);
  in.horizon_s = 0.5;
  InterceptionOutput out;
  EXPECT_EQ(planner.plan(in, &out), MotionResult::kNoInterception) << out.message;
  EXPECT_THAT(out.message, HasSubstr("no interception within the horizon of 0.5 s"));
}

TEST(Interception, RejectsBadVehicleStates) {
  InterceptionPlanner planner(motion_chain());
  InterceptionInput in;
  in.q0 = JointVector::Zero(5);
  in.vehicle.v_mps = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  InterceptionOutput out;
  EXPECT_EQ(planner.plan(in, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, HasSubstr("vehicle.v_mps"));
  in.vehicle.v_mps = Eigen::Vector3d::Zero();
  EXPECT_EQ(planner.plan(in, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, HasSubstr("speed 0 m/s"));
  in.vehicle.v_mps = Eigen::Vector3d::UnitX();
  in.q0[3] = 4.0;
  EXPECT_EQ(planner.plan(in, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, HasSubstr("q0[3] (wrist_yaw) = 4 rad"));
}

}  // namespace
}  // namespace dockplan::solver
