#include "kneesim/KneeModel.h"

#include "kneesim/BodyLoad.h"
#include "kneesim/CartilageContact.h"
#include "kneesim/InputError.h"
#include "kneesim/KinematicKnee.h"
#include "kneesim/LigamentSet.h"
#include "kneesim/MusclePath.h"
#include "kneesim/PatellofemoralJoint.h"
#include "kneesim/ThelenMuscle.h"
#include "kneesim/TibiofemoralJoint.h"
#include "kneesim/TriangleMesh.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace kneesim {
namespace {

SimTK::Body::Rigid rigidBody(const BodySpec& b) {
    // Table 20 gives central principal moments; Simbody wants inertia about the
    // body origin, so shift by the parallel-axis theorem.
    SimTK::Inertia central(b.principalInertia_kg_m2);
    SimTK::Inertia aboutOrigin = central.shiftFromMassCenter(-b.massCenter_m, b.mass_kg);
    return SimTK::Body::Rigid(SimTK::MassProperties(b.mass_kg, b.massCenter_m, aboutOrigin));
}

// Why: a mesh in millimetres read as metres is 1000 times too large, and
// ran "ok" with nonsense laxities. The plateau planes are the size of the
// contact region by construction, so the cartilage mesh (in the mesh body's
// frame, after scale and placement) must be of their size: its bounding-box
// diagonal within a factor kMeshToPlaneSizeRatio of the diagonal of the box
// spanned by all plane rectangles. (A real femoral cartilage is ~1-2x the
// plateaus; mm-for-m is 1000x, m-for-mm 0.001x.)
constexpr double kMeshToPlaneSizeRatio = 10;

void checkMeshAgainstPlanes(const TriangleMesh& mesh, const std::vector<ContactPlane>& planes,
                            const std::string& modelFile) {
    if (planes.empty() || mesh.vertices.empty()) return;  // CartilageContact reports these
    SimTK::Vec3 lo, hi;
    mesh.calcBoundingBox(lo, hi);
    const double meshSize_m = (hi - lo).norm();
    SimTK::Vec3 plo(SimTK::Infinity), phi(-SimTK::Infinity);
    for (const ContactPlane& p : planes) {
        if (p.check()) return;  // CartilageContact reports a bad plane
        const SimTK::UnitVec3 a2(SimTK::cross(p.normal_T, p.axis1_T));
        const SimTK::Vec3 a1 = SimTK::cross(a2, p.normal_T);  // axis1 orthogonalised
        for (int su : {-1, 1})
            for (int sv : {-1, 1}) {
                const SimTK::Vec3 c = p.origin_T + su * p.halfLength1_m * a1 + sv * p.halfLength2_m * a2;
                for (int k = 0; k < 3; ++k) plo[k] = std::min(plo[k], c[k]), phi[k] = std::max(phi[k], c[k]);
            }
    }
    const double planeSize_m = (phi - plo).norm();
    const double ratio = meshSize_m / planeSize_m;
    if (ratio <= kMeshToPlaneSizeRatio && ratio >= 1 / kMeshToPlaneSizeRatio) return;
    const std::string msg = "the cartilage mesh '" + mesh.sourcePath + "' spans " + formatParameter(meshSize_m) +
                            " m (bounding-box diagonal, after mesh_scale_to_m) but the plateau planes span " +
                            formatParameter(planeSize_m) + " m; expected sizes within a factor " +
                            formatParameter(kMeshToPlaneSizeRatio) + " of each other. " +
                            (ratio > 1 ? "Is the mesh in mm? Set mesh_scale_to_m = 0.001."
                                       : "Is the mesh already in m while mesh_scale_to_m scales it down?");
    throw InputError(modelFile, "contact.mesh_file", msg);
}

int quadrantCode(const std::string& q) {
    if (q == "+x") return 1;
    if (q == "-x") return -1;
    if (q == "+y") return 2;
    if (q == "-y") return -2;
    return 0;
}

}  // namespace

KneeModel::KneeModel(const ModelSpec& spec) : spec_(spec), matter_(system_), forces_(system_) {
    bodies_.emplace("ground", matter_.Ground());
    SimTK::Force::UniformGravity(forces_, matter_, spec_.gravity_m_per_s2);
    buildJoints();
    buildLigaments();
    buildContact();
    buildMuscles();
    coordinates();  // checks the coordinate ranges' names now, not at first use
    system_.realizeTopology();
    if (ligaments_) {
        // Slack lengths from reference strains at the reference configuration.
        SimTK::State ref = system_.getDefaultState();
        system_.realize(ref, SimTK::Stage::Position);
        ligaments_->calibrateSlackLengths(ref);
        system_.realizeTopology();
    }
}

SimTK::MobilizedBodyIndex KneeModel::bodyIndex(const std::string& name) const {
    return body(name).getMobilizedBodyIndex();
}

SimTK::MobilizedBody KneeModel::buildJoint(const JointSpec& j, SimTK::MobilizedBody& parent,
                                           std::optional<KinematicKneeTable>& kinematicTable) {
    SimTK::Body::Rigid child = rigidBody(*spec_.findBody(j.child));
    const SimTK::Rotation& zxy = rotationToZXYAxes();
    const double deg = SimTK::Pi / 180;
    if (j.type == "weld")
        return SimTK::MobilizedBody::Weld(parent, SimTK::Transform(j.locationInParent_m), child, SimTK::Transform());
    if (j.type == "bushing_312") {
        SimTK::MobilizedBody::Bushing b(parent, SimTK::Transform(zxy, j.locationInParent_m), child,
                                        SimTK::Transform(zxy, SimTK::Vec3(0)));
        // Bushing q: rotations about (z, x, y), then translations along (z, x, y).
        const SimTK::Vec3& r = j.defaultRotations_deg;
        const SimTK::Vec3& p = j.defaultTranslation_m;
        b.setDefaultQ(SimTK::Vec6(r[0] * deg, r[1] * deg, r[2] * deg, p[2], p[0], p[1]));
        return b;
    }
    if (j.type == "gimbal_312") {
        SimTK::MobilizedBody::Gimbal g(parent, SimTK::Transform(zxy, j.locationInParent_m), child,
                                       SimTK::Transform(zxy, SimTK::Vec3(0)));
        const SimTK::Vec3& r = j.defaultRotations_deg;
        g.setDefaultQ(SimTK::Vec3(r[0] * deg, r[1] * deg, r[2] * deg));
        return g;
    }
    if (j.type == "pin") {
        // Pin rotates about its frames' z axis: align z with the given axis.
        SimTK::Rotation R(SimTK::UnitVec3(j.axis), SimTK::ZAxis);
        return SimTK::MobilizedBody::Pin(parent, SimTK::Transform(R, j.locationInParent_m), child,
                                         SimTK::Transform(R, SimTK::Vec3(0)));
    }
    if (j.type == "tibiofemoral_6dof") {
        if (j.locationInParent_m.norm() > 0)
            throw InputError(j.sourceFile, "joints." + j.name + ".location_in_parent_m",
                             "the tibiofemoral joint is defined at the femur origin (seed Chapter 3); "
                             "put the offset in default_translation_m");
        tibiofemoral_ = TibiofemoralJoint::create(parent, child, j.defaultTranslation_m);
        // The secondary coordinates' viscous damping (JointSpec; a force on each
        // mobility's own rate, so it never changes a static equilibrium).
        for (int u :
             {TibiofemoralJoint::TranslationX, TibiofemoralJoint::TranslationY, TibiofemoralJoint::TranslationZ})
            if (j.secondaryTranslationDamping_Ns_per_m > 0)
                SimTK::Force::MobilityLinearDamper(forces_, tibiofemoral_, SimTK::MobilizerUIndex(u),
                                                   j.secondaryTranslationDamping_Ns_per_m);
        for (int u : {TibiofemoralJoint::Adduction, TibiofemoralJoint::InternalRotation})
            if (j.secondaryRotationDamping_Nms_per_rad > 0)
                SimTK::Force::MobilityLinearDamper(forces_, tibiofemoral_, SimTK::MobilizerUIndex(u),
                                                   j.secondaryRotationDamping_Nms_per_rad);
        femurBodyName_ = j.parent;
        tibiaBodyName_ = j.child;
        return tibiofemoral_;
    }
    if (j.type == "kinematic_tibiofemoral") {
        kinematicTable = loadKinematicKneeTable(j.couplingFile);
        kinematicKnee_ = KinematicKnee::create(parent, child, *kinematicTable);
        femurBodyName_ = j.parent;
        tibiaBodyName_ = j.child;
        return kinematicKnee_;
    }
    if (j.type == "patellofemoral_path") {
        PatellarPath path = loadPatellarPath(j.pathFile);
        patellaTy0_m_ = j.defaultPathCoordinate_m;
        patellofemoral_ = PatellofemoralJoint::create(parent, child, path, patellaTy0_m_);
        patellaBodyName_ = j.child;
        patellarTendonBundles_ = j.patellarTendon;
        return patellofemoral_;
    }
    throw InputError(j.sourceFile, "joints." + j.name + ".type", "unknown joint type '" + j.type + "'");
}

void KneeModel::buildJoints() {
    std::optional<KinematicKneeTable> kinematicTable;  // read once, used by the knee and the patella coupling
    // Joints in the order that makes every parent exist before its child.
    std::vector<bool> built(spec_.joints.size(), false);
    for (size_t pass = 0, done = 0; done < spec_.joints.size(); ++pass) {
        if (pass > spec_.joints.size())
            throw InputError(spec_.sourceFile, "joints", "joints do not form a tree rooted at ground");
        for (size_t i = 0; i < spec_.joints.size(); ++i) {
            if (built[i]) continue;
            const JointSpec& j = spec_.joints[i];
            auto parentIt = bodies_.find(j.parent);
            if (parentIt == bodies_.end()) continue;
            bodies_.emplace(j.child, buildJoint(j, parentIt->second, kinematicTable));
            built[i] = true;
            ++done;
        }
    }
    if (kinematicTable && hasPatellofemoralJoint())
        KinematicKnee::couplePatella(matter_, kinematicKnee_, patellofemoral_, *kinematicTable, patellaTy0_m_);
}

void KneeModel::buildLigaments() {
    if (spec_.ligaments.empty()) return;
    std::vector<WrapSphere> spheres;
    for (const auto& w : spec_.wrapSpheres) spheres.push_back({w.name, bodyIndex(w.body), w.center_m, w.radius_m});
    std::vector<LigamentBundle> bundles;
    for (const auto& l : spec_.ligaments) {
        LigamentBundle b;
        b.name = l.name;
        b.originBody = bodyIndex(l.origin.body);
        b.origin_B = l.origin.point_m;
        b.insertionBody = bodyIndex(l.insertion.body);
        b.insertion_B = l.insertion.point_m;
        b.params = l.params;
        for (size_t k = 0; k < spec_.wrapSpheres.size(); ++k)
            if (spec_.wrapSpheres[k].name == l.wrapSphere) b.wrapSphere = int(k);
        bundles.push_back(b);
    }
    ligaments_ = std::make_unique<LigamentSet>(forces_, matter_, bundles, spheres);
}

void KneeModel::buildContact() {
    if (!spec_.contact.present) return;
    const ContactSpec& c = spec_.contact;
    TriangleMesh mesh = loadTriangleMesh(
        c.meshFile, transformFromXYZBodyRotation(c.meshRotationXYZ_deg, c.meshTranslation_m), c.meshScaleToMetres);
    checkMeshAgainstPlanes(mesh, c.planes, spec_.sourceFile);
    contact_ = std::make_unique<CartilageContact>(forces_, matter_, bodyIndex(c.meshBody), mesh, bodyIndex(c.planeBody),
                                                  c.planes, c.foundation);
}

void KneeModel::buildMuscles() {
    for (const auto& m : spec_.muscles) {
        std::vector<PathPoint> points;
        for (const auto& p : m.path) points.push_back({bodyIndex(p.body), p.point_m});
        std::vector<WrapCylinder> cylinders;
        std::vector<WrapEllipsoid> ellipsoids;
        std::vector<PathWrap> wraps;
        for (const auto& w : m.wraps) {
            PathWrap pw;
            pw.fromPoint = w.fromPoint;
            pw.toPoint = w.toPoint;
            for (const auto& c : spec_.wrapCylinders)
                if (c.name == w.surface) {
                    pw.kind = PathWrap::Cylinder;
                    pw.index = int(cylinders.size());
                    cylinders.push_back({c.name, bodyIndex(c.body),
                                         transformFromXYZBodyRotation(c.rotationXYZ_deg, c.translation_m), c.radius_m,
                                         quadrantCode(c.quadrant)});
                }
            for (const auto& e : spec_.wrapEllipsoids)
                if (e.name == w.surface) {
                    pw.kind = PathWrap::Ellipsoid;
                    pw.index = int(ellipsoids.size());
                    ellipsoids.push_back({e.name, bodyIndex(e.body),
                                          transformFromXYZBodyRotation(e.rotationXYZ_deg, e.translation_m), e.radii_m});
                }
            wraps.push_back(pw);
        }
        muscles_.push_back(std::make_unique<ThelenMuscle>(forces_, matter_, m.params,
                                                          MusclePath(points, cylinders, ellipsoids, wraps)));
    }
}

KneeModel::~KneeModel() = default;

const BodyLoad& KneeModel::addBodyLoad(const std::string& loadedBody, const std::string& referenceBody) {
    loads_.push_back(std::make_unique<BodyLoad>(forces_, body(loadedBody), body(referenceBody)));
    system_.realizeTopology();
    return *loads_.back();
}

void KneeModel::addPrescribedCoordinate(const SimTK::MobilizedBody& b, int mobilizerQ, const SimTK::Function* qOfTime) {
    SimTK::Constraint::PrescribedMotion(matter_, qOfTime, b.getMobilizedBodyIndex(),
                                        SimTK::MobilizerQIndex(mobilizerQ));
    system_.realizeTopology();
}

void KneeModel::addCoordinateDamper(const SimTK::MobilizedBody& b, int mobilizerU, double damping) {
    SimTK::Force::MobilityLinearDamper(forces_, b, SimTK::MobilizerUIndex(mobilizerU), damping);
    system_.realizeTopology();
}

void KneeModel::holdMobilizer(const std::string& bodyName) {
    // A default acceleration-level lock prescribes udot = 0 for every u of the
    // mobilizer. Prescribed motion costs nothing in the forward dynamics, while
    // the same hold as ConstantSpeed constraints added one Lagrange multiplier
    // per u to every realization (G M^-1 G^T formed and factored each time) and
    // to every calcAcceleration() of the acceleration capacities.
    bodies_.at(bodyName).lockByDefault(SimTK::Motion::Acceleration);
    system_.realizeTopology();
}

bool KneeModel::addKinematicKneeConstraints() {
    if (!hasTibiofemoralJoint()) return false;
    if (hasKinematicKneeConstraints()) return true;  // one set per model (e.g. two AccelerationCapacity objects)
    // Rod length from the reference configuration (the tendon's reference
    // length); only its acceleration-level equation is ever used. Measured
    // before any constraint is added (that changes the topology). The tendon is
    // the first of the model file's patellar_tendon bundles (its central one).
    const LigamentSpec* pt =
        patellarTendonBundles_.empty() ? nullptr : spec_.findLigament(patellarTendonBundles_.front());
    const bool rod = pt && hasBody(pt->origin.body) && hasBody(pt->insertion.body);
    double L = 0;
    if (rod) {
        SimTK::State ref = system_.getDefaultState();
        system_.realize(ref, SimTK::Stage::Position);
        L = (body(pt->origin.body).findStationLocationInGround(ref, pt->origin.point_m) -
             body(pt->insertion.body).findStationLocationInGround(ref, pt->insertion.point_m))
                .norm();
    }
    SimTK::MobilizedBody& tib = bodies_.at(tibiaBodyName_);
    for (int u : {TibiofemoralJoint::Adduction, TibiofemoralJoint::InternalRotation, TibiofemoralJoint::TranslationZ,
                  TibiofemoralJoint::TranslationX, TibiofemoralJoint::TranslationY}) {
        SimTK::Constraint::ConstantSpeed c(tib, SimTK::MobilizerUIndex(u), 0.0);
        c.setDisabledByDefault(true);
        kneeConstraints_.push_back(c);
    }
    if (rod) {
        SimTK::Constraint::Rod r(bodies_.at(pt->origin.body), pt->origin.point_m, bodies_.at(pt->insertion.body),
                                 pt->insertion.point_m, L);
        r.setDisabledByDefault(true);
        kneeConstraints_.push_back(r);
    }
    system_.realizeTopology();
    return true;
}

void KneeModel::setKinematicKneeConstraintsEnabled(SimTK::State& s, bool enabled) const {
    for (const auto& c : kneeConstraints_) {
        if (enabled)
            c.enable(s);
        else
            c.disable(s);
    }
}

SimTK::QIndex KneeModel::extensionQ(const SimTK::State& s) const {
    if (hasKinematicKnee()) return kinematicKnee_.getFirstQIndex(s);
    return SimTK::QIndex(tibiofemoral_.getFirstQIndex(s) + TibiofemoralJoint::Extension);
}

std::vector<double> KneeModel::secondaryKneeMaxSteps() const {
    std::vector<double> m;
    if (hasTibiofemoralJoint())
        for (int i = 0; i < 6; ++i)
            if (i != TibiofemoralJoint::Extension)
                m.push_back(i == TibiofemoralJoint::Adduction || i == TibiofemoralJoint::InternalRotation ? 0.05
                                                                                                          : 0.002);
    if (hasPatellofemoralJoint() && !hasKinematicKnee()) m.push_back(0.002);
    return m;
}

std::vector<SimTK::QIndex> KneeModel::secondaryKneeQs(const SimTK::State& s) const {
    std::vector<SimTK::QIndex> q;
    if (hasTibiofemoralJoint()) {
        const int first = tibiofemoral_.getFirstQIndex(s);
        for (int i = 0; i < 6; ++i)
            if (i != TibiofemoralJoint::Extension) q.push_back(SimTK::QIndex(first + i));
    }
    if (hasPatellofemoralJoint() && !hasKinematicKnee()) q.push_back(patellofemoral_.getFirstQIndex(s));
    return q;
}

const SimTK::MobilizedBody& KneeModel::body(const std::string& name) const {
    auto it = bodies_.find(name);
    if (it == bodies_.end()) throw std::out_of_range("KneeModel: no body named '" + name + "'");
    return it->second;
}

double KneeModel::patellaTy(const SimTK::State& s) const {
    return patellaTy0_m_ + patellofemoral_.getOneQ(s, SimTK::MobilizerQIndex(0));
}

int KneeModel::findMuscle(const std::string& name) const {
    for (size_t i = 0; i < muscles_.size(); ++i)
        if (muscles_[i]->getParams().name == name) return int(i);
    return -1;
}

void KneeModel::equilibrateMuscles(SimTK::State& s) const {
    system_.realize(s, SimTK::Stage::Position);
    for (const auto& m : muscles_) m->equilibrate(s);
}

SimTK::State KneeModel::initialState() const {
    // Activations and excitations start at each muscle's defaultActivation in
    // the default State itself (ThelenMuscleParams): nothing to set here.
    SimTK::State s = system_.getDefaultState();
    if (hasKinematicKnee()) {  // the patella coupling holds at q = 0 only if the table says ty0
        system_.realize(s, SimTK::Stage::Position);
        system_.project(s, 1e-10);
    }
    equilibrateMuscles(s);
    system_.realize(s, SimTK::Stage::Position);
    return s;
}

}  // namespace kneesim
