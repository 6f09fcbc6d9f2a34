// Bullet runner: the object is a btCompoundShape of btConvexHullShape pieces
// (collision margin set small: the default 0.04 would inflate the object),
// the fingers are kinematic spheres. A fresh world per trial keeps trials
// independent and deterministic.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>

#include "caging/support/cancellation.h"
#include "internal.h"

namespace caging::validation::detail {
namespace {

btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

struct BulletRunner::Impl {
  std::vector<std::unique_ptr<btConvexHullShape>> hulls;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btSphereShape> finger;
  btVector3 local_inertia;
  btMatrix3x3 principal;  // body axes in the object frame
  Vec3 centroid;
  double mass = 0.0;
  double margin = 0.0;
  int dimension = 2;
};

BulletRunner::BulletRunner(const RigidBodyModel& body, const ProtocolSetup& setup) : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  I.dimension = body.dimension;
  I.mass = body.mass;
  I.centroid = body.centroid;
  I.margin = setup.bullet_margin;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vec3 diag = body.inertia.diagonal();
  if (body.dimension == 3) {
    // Bullet wants the body frame on the principal axes.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(body.inertia);
    R = es.eigenvectors();
    if (R.determinant() < 0) R.col(0) = -R.col(0);
    diag = es.eigenvalues();
  }
  // 2D: the tensor is isotropic (see make_rigid_body) and the angular factor
  // keeps only the z rotation, so the object axes are principal enough.
  I.principal.setValue(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  I.local_inertia = bt(diag);
  I.compound = std::make_unique<btCompoundShape>(true, static_cast<int>(body.pieces.size()));
  btTransform identity;
  identity.setIdentity();
  for (const auto& piece : body.pieces) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const auto& v : piece.vertices) hull->addPoint(bt(R.transpose() * v), false);
    hull->recalcLocalAabb();
    hull->setMargin(I.margin);
    I.compound->addChildShape(identity, hull.get());
    I.hulls.push_back(std::move(hull));
  }
  I.compound->setMargin(I.margin);
  I.finger = std::make_unique<btSphereShape>(setup.finger_radius);
}

BulletRunner::~BulletRunner() = default;

void BulletRunner::run(const TrialPlan& plan, const ProtocolSetup& setup, const Object& shape, TrialResult& result,
                       FingerSource* source, const FormationRules* formation) {
  auto& I = *impl_;
  TrialMonitor monitor{&setup, &plan, &result, &shape, formation};
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, 0));  // gravity is applied as a force, as in MuJoCo
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 30;
  info.m_splitImpulse = 1;
  // Default -0.04 (absolute units): use split impulses from a tiny depth on.
  info.m_splitImpulsePenetrationThreshold = static_cast<btScalar>(-0.01 * setup.finger_radius);

  btTransform start;
  start.setIdentity();
  start.setBasis(I.principal);
  start.setOrigin(bt(I.centroid));
  btDefaultMotionState object_state(start);
  btRigidBody::btRigidBodyConstructionInfo ci(I.mass, &object_state, I.compound.get(), I.local_inertia);
  ci.m_friction = static_cast<btScalar>(kFriction);
  ci.m_restitution = 0.0;
  ci.m_linearDamping = 0.0;
  ci.m_angularDamping = 0.0;
  btRigidBody object(ci);
  object.setActivationState(DISABLE_DEACTIVATION);
  if (I.dimension == 2) {
    object.setLinearFactor(btVector3(1, 1, 0));
    object.setAngularFactor(btVector3(0, 0, 1));
  }
  world.addRigidBody(&object);

  std::unique_ptr<FingerSource> own;
  if (!source) {
    own = std::make_unique<TwoFingerSource>(plan, shape, setup);
    source = own.get();
  }
  FingerSource& driver = *source;
  const Eigen::Matrix3d principal_T = [&] {
    Eigen::Matrix3d P;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) P(i, j) = I.principal[i][j];
    return Eigen::Matrix3d(P.transpose());
  }();
  auto pose = [&](Vec3& x, Eigen::Matrix3d& R) {
    const btTransform& tr = object.getWorldTransform();
    x = eig(tr.getOrigin());
    Eigen::Matrix3d B;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) B(i, j) = tr.getBasis()[i][j];
    R = B * principal_T;  // body basis = R_object * principal
  };
  std::vector<Vec3> p;
  {
    Vec3 x;
    Eigen::Matrix3d R;
    pose(x, R);
    driver.at(0.0, x, R, p);
  }
  const std::size_t nf = p.size();
  std::vector<btTransform> ft(nf);
  std::vector<std::unique_ptr<btDefaultMotionState>> fs;
  std::vector<std::unique_ptr<btRigidBody>> fingers;
  for (std::size_t f = 0; f < nf; ++f) {
    ft[f].setIdentity();
    ft[f].setOrigin(bt(p[f]));
    fs.push_back(std::make_unique<btDefaultMotionState>(ft[f]));
    btRigidBody::btRigidBodyConstructionInfo fci(0.0, fs.back().get(), I.finger.get());
    fci.m_friction = static_cast<btScalar>(kBulletFingerFriction);  // product: kFriction
    fingers.push_back(std::make_unique<btRigidBody>(fci));
    btRigidBody* b = fingers.back().get();
    b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    b->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(b);
  }

  try {
    const long steps = std::lround(plan.seconds / plan.timestep);
    for (long k = 0; k < steps; ++k) {
      if (cancellation_requested()) break;  // Validation::run throws Cancelled after the trial
      const double t = static_cast<double>(k) * plan.timestep;
      const double t1 = static_cast<double>(k + 1) * plan.timestep;
      {
        Vec3 x;
        Eigen::Matrix3d R;
        pose(x, R);
        driver.at(t1, x, R, p);
      }
      if (p.size() != nf) throw std::runtime_error("Bullet: the finger count changed during the trial");
      for (std::size_t f = 0; f < nf; ++f) {
        ft[f].setOrigin(bt(p[f]));
        fs[f]->setWorldTransform(ft[f]);
      }
      object.applyCentralForce(bt(plan.force_at(t)));
      object.applyTorque(bt(plan.torque_at(t)));
      world.stepSimulation(static_cast<btScalar>(plan.timestep), 0);
      int touching = 0;
      const int nm = dispatcher.getNumManifolds();
      for (int i = 0; i < nm; ++i) {
        const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(i);
        const bool object_pair = man->getBody0() == &object || man->getBody1() == &object;
        if (!object_pair) continue;
        for (int c = 0; c < man->getNumContacts(); ++c) {
          const double dist = man->getContactPoint(c).getDistance();
          if (dist > I.margin) continue;  // a cached point not (yet) in contact
          ++touching;
          // Bullet measures to the hull inflated by its margin: its depth into the true hull is -(dist + margin).
          monitor.engine_depth(-(dist + I.margin));
        }
      }
      result.contacts += touching;
      driver.contact(touching > 0);
      if (touching) ++result.contact_steps;
      Vec3 x;
      Eigen::Matrix3d R;
      pose(x, R);
      if (touching) monitor.measure_penetration(x, R, p);
      const Vec3 v = eig(object.getLinearVelocity()), w = eig(object.getAngularVelocity());
      if (!v.allFinite() || !w.allFinite()) {
        monitor.fail("non-finite Bullet state");
        break;
      }
      if (!monitor.after_step(t1, x, p)) break;
    }
  } catch (const std::exception& e) {
    monitor.fail(e.what());
  }
  result.yield_steps = driver.yield_steps();
  for (std::size_t f = nf; f-- > 0;) world.removeRigidBody(fingers[f].get());
  world.removeRigidBody(&object);
}

double BulletRunner::contact_friction(const Vec3& p) {
  // The object and a finger as run() builds them, one collision pass.
  auto& I = *impl_;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  btTransform start;
  start.setIdentity();
  start.setBasis(I.principal);
  start.setOrigin(bt(I.centroid));
  btDefaultMotionState object_state(start);
  btRigidBody::btRigidBodyConstructionInfo ci(I.mass, &object_state, I.compound.get(), I.local_inertia);
  ci.m_friction = static_cast<btScalar>(kFriction);
  btRigidBody object(ci);
  btTransform f;
  f.setIdentity();
  f.setOrigin(bt(p));
  btDefaultMotionState fs(f);
  btRigidBody::btRigidBodyConstructionInfo fci(0.0, &fs, I.finger.get());
  fci.m_friction = static_cast<btScalar>(kBulletFingerFriction);
  btRigidBody finger(fci);
  finger.setCollisionFlags(finger.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  world.addRigidBody(&object);
  world.addRigidBody(&finger);
  world.performDiscreteCollisionDetection();
  double friction = std::nan("");
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(i);
    if (man->getNumContacts() > 0) friction = man->getContactPoint(0).m_combinedFriction;
  }
  world.removeRigidBody(&finger);
  world.removeRigidBody(&object);
  return friction;
}

}  // namespace caging::validation::detail
