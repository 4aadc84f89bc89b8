// The docking-pose target stays on one IK branch: the HITL 4-DOF arm with its collision model
// and the lab study (axis mode), ideal actuators, a vehicle drifting slowly across a corner of Q
// with exact DVL-INS-like states at 10 Hz, 0.05 s late. No DDS.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/planner/docking/path_prediction.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner::docking {
namespace {

const std::string kModels = std::string(DOCKPLAN_SOURCE_DIR) + "/models/";

struct Lab {
  solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(kModels + "hitl_4dof.urdf");
  solver::ClearanceModel clearance = solver::ClearanceModel::Load(chain, kModels + "hitl_4dof.urdf");
  Study study = load_study(kModels + "studies/hitl.yaml");
  Analysis analysis = [this] {
    AnalysisOptions options;
    options.threads = 1;
    return analyze(chain, &clearance, study, options);
  }();
};

const Lab& lab() {
  static const Lab lab;
  return lab;
}

// A vehicle on heading 180° (straight at the arm) whose grasp point crosses path (u, v) at
// crossing_s while drifting along h at lateral_mps, approaching at 0.1 m/s from 1.8 m before the
// reference point (models/scenarios/hitl_short.yaml).
struct CornerVehicle {
  double u_m = 0.0, v_m = 0.0, lateral_mps = 0.0, crossing_s = 0.0;
  unsigned seed = 0;  // of the DVL-INS noise (1 cm, 1 cm/s per axis); 0: exact states
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  solver::ApproachDirection d = solver::ApproachDirection::FromDegrees(180.0, 0.0);

  Eigen::Vector3d position(double t) const {
    const double u = u_m + lateral_mps * (t - crossing_s);
    return ref + u * d.h() + v_m * d.w() + (-1.8 + 0.1 * t) * d.d();
  }
  Eigen::Vector3d velocity() const { return lateral_mps * d.h() + 0.1 * d.d(); }
};

struct BranchRecord {
  Phase final_phase = Phase::kIdle;
  std::string reason;
  double max_tracking_error_m = 0.0;  // once the tracking-error bound applies
  int limit_violations = 0;
};

BranchRecord run(const CornerVehicle& vehicle) {
  std::mt19937_64 rng(vehicle.seed);
  std::normal_distribution<double> gauss(0.0, vehicle.seed == 0 ? 0.0 : 0.01);
  const auto noise = [&] { return Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)); };
  const Lab& l = lab();
  DockingController controller(l.chain, l.analysis, &l.clearance, ControllerOptions{});
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(l.chain);
  const double deg = std::numbers::pi / 180.0;
  JointStateSample joints;
  joints.q = solver::JointVector(4);
  joints.q << 0.0, 60.0 * deg, -110.0 * deg, 0.0;  // hitl_short's arm_start_deg
  joints.qd = solver::JointVector::Zero(4);
  EXPECT_TRUE(controller.offer_joint_state(joints, 0.0));
  BranchRecord record;
  double servo_start = std::numeric_limits<double>::infinity();
  bool started = false;
  const double dt = 0.01, latency = 0.05;
  for (int k = 0; k * dt <= 20.0; ++k) {
    const double now = k * dt;
    if (k % 10 == 0 && now >= latency) {
      VehicleStateSample s;
      s.stamp_s = now - latency;
      s.source = "dvl-ins";
      s.p_DV = vehicle.position(s.stamp_s) + noise();
      s.q_DV = Eigen::Quaterniond(vehicle.d.R_DB());
      s.v_DV_mps = vehicle.velocity() + noise();
      s.has_velocity = true;
      for (int i = 0; i < 6; ++i) s.covariance[static_cast<std::size_t>(i * 7)] = 0.01 * 0.01;
      EXPECT_TRUE(controller.offer_vehicle_state(s, now).accepted());
    }
    if (k > 0) {
      joints.stamp_s = now;
      EXPECT_TRUE(controller.offer_joint_state(joints, now));
    }
    if (!started && now >= 0.2) {
      EXPECT_TRUE(controller.start(vehicle.d, now).accepted);
      while (controller.preparation_solving()) std::this_thread::yield();
      started = true;
    }
    Setpoint sp;
    const TickResult result = controller.tick(now, &sp);
    while (controller.replan_solving()) std::this_thread::yield();
    if (!started) continue;
    for (int i = 0; i < 4; ++i) {
      const bool ok = sp.q[i] >= limits.lower()[i] && sp.q[i] <= limits.upper()[i] &&
                      std::abs(sp.qd[i]) <= limits.velocity()[i] * (1 + 1e-12) &&
                      std::abs(sp.qdd[i]) <= limits.acceleration()[i] * (1 + 1e-12);
      record.limit_violations += ok ? 0 : 1;
    }
    joints.q = sp.q;
    joints.qd = sp.qd;
    const StatusSnapshot status = controller.status();
    if (result.phase == Phase::kServoing && servo_start == std::numeric_limits<double>::infinity()) {
      servo_start = now;
    }
    if (std::getenv("DOCKPLAN_TRACE") && k % 10 == 0) {
      std::cout << now << " " << to_string(result.phase) << " e " << status.tracking_error_m
                << " q " << sp.q.transpose() << "\n";
    }
    if (now >= servo_start + ControllerOptions{}.tracking_error_grace_s) {
      record.max_tracking_error_m = std::max(record.max_tracking_error_m, status.tracking_error_m);
    }
    record.final_phase = result.phase;
    record.reason = status.reason;
    if (result.phase == Phase::kDocked || result.phase == Phase::kFallback) break;
  }
  std::cout << to_string(record.final_phase) << " (" << record.reason << "); largest tracking error "
            << record.max_tracking_error_m << " m\n";
  return record;
}

// The Monte Carlo draw that used to fail: P = (0.40, -0.35) m, a corner of Q, crossed at 9.76 s
// drifting at -0.0094 m/s, over 30 noise seeds. Two failure modes showed there before the target
// was kept continuous: the warm IK from the last target failed and the next start (the analysed
// pose of the nearest grid path) landed on another point of the docking-pose curve, 0.2 m along
// the path, and the tracking-error bound tripped at once (seed 28); and the convergence from the
// nominal pose to the corner took longer than the 2 s grace (seed 23). Both now dock.
TEST(DockingBranch, ACornerOfQIsServoedWithoutJumpsAndDocks) {
  int docked = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    CornerVehicle v;
    v.u_m = 0.40;
    v.v_m = -0.35;
    v.lateral_mps = -0.0094;
    v.crossing_s = 9.76;
    v.seed = seed;
    v.ref = lab().chain.X_R_fixed(lab().study.reference_link).translation();
    ASSERT_TRUE(assess_grid_path(lab().analysis.directions.front(), v.u_m, v.v_m).in_guaranteed_region);
    const BranchRecord r = run(v);
    EXPECT_EQ(r.final_phase, Phase::kDocked) << "seed " << seed << ": " << r.reason;
    EXPECT_EQ(r.limit_violations, 0) << "seed " << seed;
    docked += r.final_phase == Phase::kDocked ? 1 : 0;
  }
  std::cout << docked << " of 30 noise seeds docked\n";
}

}  // namespace
}  // namespace dockplan::planner::docking
