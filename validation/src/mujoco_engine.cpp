// MuJoCo runner. MuJoCo 2.2.2 has no mjDSBL_AUTORESET flag (it arrived in a
// later release): on a bad qpos/qvel/qacc it raises the warning and resets the
// data itself. We therefore check the warning counters after every step and
// mark the trial invalid on any warning, so a reset can never pass as a
// trial that stayed caged.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "internal.h"

namespace caging::validation::detail {
namespace {

thread_local std::string g_last_warning;
thread_local long g_warning_count = 0;

void on_mujoco_error(const char* msg) {
  // MuJoCo would otherwise exit the process. x86-64 objects carry unwind
  // tables, so the exception propagates through MuJoCo's C frames.
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}

void on_mujoco_warning(const char* msg) {
  g_last_warning = msg;
  ++g_warning_count;
}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

const char* warning_name(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "singular inertia";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos (auto-reset)";
    case mjWARN_BADQVEL: return "bad qvel (auto-reset)";
    case mjWARN_BADQACC: return "bad qacc (auto-reset)";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "warning";
  }
}

}  // namespace

void MjModelDeleter::operator()(void* m) const { mj_deleteModel(static_cast<mjModel*>(m)); }

void* load_mujoco_model(const std::string& mjcf) {
  install_handlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "caging_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory file");
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], mjcf.data(), mjcf.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(name, vfs.get(), error, sizeof error);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo could not load the scene: ") + error);
  return m;
}

struct MujocoRunner::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int dimension = 2;
  int object_body = -1;
  std::vector<int> finger_body;
  std::vector<int> mocap;
  Vec3 body_pos0 = Vec3::Zero();
  Vec3 turning_axis = Vec3::Zero();  ///< non-zero: three slides and a hinge about it (make_mjcf)
};

MujocoRunner::MujocoRunner(const std::string& mjcf, int dimension, const Vec3& turning_axis)
    : impl_(std::make_unique<Impl>()) {
  impl_->turning_axis = turning_axis;
  impl_->m = static_cast<mjModel*>(load_mujoco_model(mjcf));
  impl_->d = mj_makeData(impl_->m);
  if (!impl_->d) {
    mj_deleteModel(impl_->m);
    throw std::runtime_error("MuJoCo: mj_makeData failed");
  }
  impl_->dimension = dimension;
  impl_->object_body = mj_name2id(impl_->m, mjOBJ_BODY, "object");
  for (int f = 0;; ++f) {
    const std::string n = "finger" + std::to_string(f + 1);
    const int b = mj_name2id(impl_->m, mjOBJ_BODY, n.c_str());
    if (b < 0) break;
    impl_->finger_body.push_back(b);
    impl_->mocap.push_back(impl_->m->body_mocapid[b]);
    if (impl_->mocap.back() < 0) throw std::runtime_error("MuJoCo scene: " + n + " is not a mocap body");
  }
  if (impl_->object_body < 0 || impl_->mocap.empty())  // one finger: a hole cage (hole_protocol.cpp)
    throw std::runtime_error("MuJoCo scene lacks the object or the mocap fingers");
  for (int k = 0; k < 3; ++k) impl_->body_pos0[k] = impl_->m->body_pos[3 * impl_->object_body + k];
}

MujocoRunner::~MujocoRunner() {
  if (impl_->d) mj_deleteData(impl_->d);
  if (impl_->m) mj_deleteModel(impl_->m);
}

void MujocoRunner::run(const TrialPlan& plan, const ProtocolSetup& setup, const Object& object, TrialResult& result,
                       const StepObserver& observer, FingerSource* source, const FormationRules* formation) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  mj_resetData(m, d);
  g_warning_count = 0;
  TrialMonitor monitor{&setup, &plan, &result, &object, formation};
  std::unique_ptr<FingerSource> own;
  FingerSource& driver = source_or_two_fingers(source, own, plan, object, setup);
  const std::size_t nf = impl_->mocap.size();
  std::vector<Vec3> p(nf, Vec3::Zero());
  auto pose = [&](Vec3& x, Eigen::Matrix3d& R) {
    if (impl_->dimension == 2) {
      x = impl_->body_pos0 + Vec3(d->qpos[0], d->qpos[1], 0.0);
      R = Eigen::AngleAxisd(d->qpos[2], Vec3::UnitZ()).toRotationMatrix();
    } else if (impl_->turning_axis.squaredNorm() > 0) {
      x = impl_->body_pos0 + Vec3(d->qpos[0], d->qpos[1], d->qpos[2]);
      R = Eigen::AngleAxisd(d->qpos[3], impl_->turning_axis).toRotationMatrix();
    } else {
      x = Vec3(d->qpos[0], d->qpos[1], d->qpos[2]);
      R = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized().toRotationMatrix();
    }
  };
  auto set_fingers = [&](double t) {
    Vec3 x;
    Eigen::Matrix3d R;
    pose(x, R);
    driver.at(t, x, R, p);
    if (p.size() != nf) throw std::runtime_error("MuJoCo scene: finger count differs from the trajectory's");
    for (std::size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) d->mocap_pos[3 * impl_->mocap[f] + k] = p[f][k];
  };
  auto observe = [&](double t) {
    if (!observer) return;
    TrialFrame f;
    f.time = t;
    pose(f.position, f.rotation);
    f.finger1 = p[0];
    f.finger2 = p[1];
    f.fingers = p;
    observer(f);
  };
  try {
    set_fingers(0.0);
    mj_forward(m, d);
    observe(0.0);
    const int ob = impl_->object_body;
    for_each_step(plan, [&](double t, double t1) {
      Vec3 x_before;
      Eigen::Matrix3d R_before;
      pose(x_before, R_before);
      const std::vector<Vec3> p_before = p;  // mocap positions used in this step's collision
      set_fingers(t1);
      const Vec3 F = plan.force_at(t), T = plan.torque_at(t);
      for (int i = 0; i < 3; ++i) {
        d->xfrc_applied[6 * ob + i] = F[i];
        d->xfrc_applied[6 * ob + 3 + i] = T[i];
      }
      mj_step(m, d);
      for (int w = 0; w < mjNWARNING; ++w)
        if (d->warning[w].number > 0) monitor.fail(std::string("MuJoCo warning: ") + warning_name(w));
      if (g_warning_count > 0 && !result.invalid) monitor.fail("MuJoCo warning: " + g_last_warning);
      if (result.invalid) return false;
      int touching = 0;
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
        const auto& fb = impl_->finger_body;
        const bool finger_object = (b1 == ob || b2 == ob) && (std::find(fb.begin(), fb.end(), b1) != fb.end() ||
                                                              std::find(fb.begin(), fb.end(), b2) != fb.end());
        if (!finger_object) continue;
        ++touching;
        monitor.engine_depth(-con.dist);
      }
      monitor.count_contacts(touching, driver);
      bool finite = true;
      for (int i = 0; i < m->nq; ++i) finite = finite && std::isfinite(d->qpos[i]);
      for (int i = 0; i < m->nv; ++i) finite = finite && std::isfinite(d->qvel[i]);
      if (!finite) {
        monitor.fail("non-finite MuJoCo state");
        return false;
      }
      Vec3 x;
      Eigen::Matrix3d R;
      pose(x, R);
      // The contacts were found at the start of the step (pose before this
      // integration): measure the penetration there.
      if (touching) monitor.measure_penetration(x_before, R_before, p_before);
      const bool going = monitor.after_step(t1, x, R, p);
      observe(t1);
      return going;
    });
  } catch (const std::exception& e) {
    monitor.fail(e.what());
  }
  result.yield_steps = driver.yield_steps();
}

double MujocoRunner::contact_friction(const Vec3& p) {
  mjModel* m = impl_->m;
  mjData* d = impl_->d;
  mj_resetData(m, d);
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * impl_->mocap[0] + k] = p[k];
  mj_forward(m, d);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    if ((b1 == impl_->object_body && b2 == impl_->finger_body[0]) ||
        (b2 == impl_->object_body && b1 == impl_->finger_body[0]))
      return con.friction[0];
  }
  return std::nan("");
}

}  // namespace caging::validation::detail
