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

#include "internal.h"

namespace caging::validation::detail {
namespace {

btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

// A dynamics world with its own collision pipeline (members in construction order).
struct BulletWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
};

// A rigid body with the motion state it moves (the body keeps a pointer to it).
struct BulletBody {
  btDefaultMotionState state;
  btRigidBody body;
  BulletBody(const btTransform& start, double mass, btCollisionShape* shape, const btVector3& inertia, double friction)
      : state(start), body(info(mass, &state, shape, inertia, friction)) {}

 private:
  static btRigidBody::btRigidBodyConstructionInfo info(double mass, btMotionState* state, btCollisionShape* shape,
                                                       const btVector3& inertia, double friction) {
    btRigidBody::btRigidBodyConstructionInfo ci(mass, state, shape, inertia);
    ci.m_friction = static_cast<btScalar>(friction);
    ci.m_restitution = 0.0;
    ci.m_linearDamping = 0.0;
    ci.m_angularDamping = 0.0;
    return ci;
  }
};

btTransform at_point(const Vec3& p) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(bt(p));
  return t;
}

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

  // The object in its start pose (body axes on the principal axes, at the centroid).
  [[nodiscard]] std::unique_ptr<BulletBody> object_body() const {
    btTransform start = at_point(centroid);
    start.setBasis(principal);
    return std::make_unique<BulletBody>(start, mass, compound.get(), local_inertia, kFriction);
  }
  // A kinematic finger sphere at p.
  [[nodiscard]] std::unique_ptr<BulletBody> finger_body(const Vec3& p) const {
    auto f = std::make_unique<BulletBody>(at_point(p), 0.0, finger.get(), btVector3(0, 0, 0), kBulletFingerFriction);
    f->body.setCollisionFlags(f->body.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    f->body.setActivationState(DISABLE_DEACTIVATION);
    return f;
  }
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
  BulletWorld w;
  btDiscreteDynamicsWorld& world = w.world;
  world.setGravity(btVector3(0, 0, 0));  // gravity is applied as a force, as in MuJoCo
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 30;
  info.m_splitImpulse = 1;
  // Default -0.04 (absolute units): use split impulses from a tiny depth on.
  info.m_splitImpulsePenetrationThreshold = static_cast<btScalar>(-0.01 * setup.finger_radius);

  const std::unique_ptr<BulletBody> body = I.object_body();
  btRigidBody& object = body->body;
  object.setActivationState(DISABLE_DEACTIVATION);
  if (I.dimension == 2) {
    object.setLinearFactor(btVector3(1, 1, 0));
    object.setAngularFactor(btVector3(0, 0, 1));
  }
  // 3D robust cages: the object turns about the claim's axis only. About a
  // coordinate axis the angular factor does it exactly; about another, each
  // step keeps the twist of the orientation about the axis (and the
  // angular velocity along it): a stiff hinge.
  const Vec3 hinge = setup.turning_axis;
  const bool hinged = I.dimension == 3 && hinge.squaredNorm() > 0;
  const bool coordinate_hinge = hinged && hinge.cwiseAbs().maxCoeff() > 1.0 - 1e-12;
  if (coordinate_hinge) object.setAngularFactor(bt(hinge.cwiseAbs()));
  const btQuaternion rest = object.getWorldTransform().getRotation();
  auto keep_hinge = [&] {
    if (!hinged || coordinate_hinge) return;
    btTransform tr = object.getWorldTransform();
    const btQuaternion turned = tr.getRotation() * rest.inverse();  // world rotation since the start
    const Eigen::Vector3d v(turned.x(), turned.y(), turned.z());
    Eigen::Quaterniond twist(turned.w(), 0, 0, 0);
    twist.vec() = v.dot(hinge) * hinge;
    if (twist.norm() < 1e-12) twist = Eigen::Quaterniond::Identity();
    twist.normalize();
    tr.setRotation(btQuaternion(twist.x(), twist.y(), twist.z(), twist.w()) * rest);
    object.setWorldTransform(tr);
    const Vec3 omega = eig(object.getAngularVelocity());
    object.setAngularVelocity(bt(omega.dot(hinge) * hinge));
  };
  world.addRigidBody(&object);

  std::unique_ptr<FingerSource> own;
  FingerSource& driver = source_or_two_fingers(source, own, plan, shape, setup);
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
  auto command_fingers = [&](double t) {
    Vec3 x;
    Eigen::Matrix3d R;
    pose(x, R);
    driver.at(t, x, R, p);
  };
  command_fingers(0.0);
  const std::size_t nf = p.size();
  std::vector<std::unique_ptr<BulletBody>> fingers;
  for (std::size_t f = 0; f < nf; ++f) {
    fingers.push_back(I.finger_body(p[f]));
    world.addRigidBody(&fingers.back()->body);
  }

  try {
    for_each_step(plan, [&](double t, double t1) {
      command_fingers(t1);
      if (p.size() != nf) throw std::runtime_error("Bullet: the finger count changed during the trial");
      for (std::size_t f = 0; f < nf; ++f) fingers[f]->state.setWorldTransform(at_point(p[f]));
      object.applyCentralForce(bt(plan.force_at(t)));
      object.applyTorque(bt(plan.torque_at(t)));
      world.stepSimulation(static_cast<btScalar>(plan.timestep), 0);
      keep_hinge();
      int touching = 0;
      const int nm = w.dispatcher.getNumManifolds();
      for (int i = 0; i < nm; ++i) {
        const btPersistentManifold* man = w.dispatcher.getManifoldByIndexInternal(i);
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
      monitor.count_contacts(touching, driver);
      Vec3 x;
      Eigen::Matrix3d R;
      pose(x, R);
      if (touching) monitor.measure_penetration(x, R, p);
      const Vec3 v = eig(object.getLinearVelocity()), omega = eig(object.getAngularVelocity());
      if (!v.allFinite() || !omega.allFinite()) {
        monitor.fail("non-finite Bullet state");
        return false;
      }
      return monitor.after_step(t1, x, R, p);
    });
  } catch (const std::exception& e) {
    monitor.fail(e.what());
  }
  result.yield_steps = driver.yield_steps();
  for (std::size_t f = nf; f-- > 0;) world.removeRigidBody(&fingers[f]->body);
  world.removeRigidBody(&object);
}

double BulletRunner::contact_friction(const Vec3& p) {
  // The object and a finger as run() builds them, one collision pass.
  auto& I = *impl_;
  BulletWorld w;
  const std::unique_ptr<BulletBody> object = I.object_body();
  const std::unique_ptr<BulletBody> finger = I.finger_body(p);
  w.world.addRigidBody(&object->body);
  w.world.addRigidBody(&finger->body);
  w.world.performDiscreteCollisionDetection();
  double friction = std::nan("");
  for (int i = 0; i < w.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* man = w.dispatcher.getManifoldByIndexInternal(i);
    if (man->getNumContacts() > 0) friction = man->getContactPoint(0).m_combinedFriction;
  }
  w.world.removeRigidBody(&finger->body);
  w.world.removeRigidBody(&object->body);
  return friction;
}

}  // namespace caging::validation::detail
