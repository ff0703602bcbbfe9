#pragma once
// ModelSpec: the immutable, validated description of a model as read from its
// data files (models/*.toml). Plain data, SI units throughout; no Simbody
// objects. KneeModel builds a Simbody system from it. Everything a user may
// change lives here, so a variant (ACL-deficient, a stiffer LCL, another mesh)
// is a data edit, never a code change.
#include <SimTKcommon.h>

#include <string>
#include <vector>

namespace kneesim {

/// A point fixed in a named body (its frame), metres.
struct BodyPointSpec {
    std::string body;
    SimTK::Vec3 point_m{0};
};

/// A rigid body. Inertia is about the mass centre, along the body axes
/// (the seed's Table 20 gives principal moments aligned with the frame).
struct BodySpec {
    std::string name;
    double mass_kg = 0;
    SimTK::Vec3 massCenter_m{0};          ///< in the body frame
    SimTK::Vec3 principalInertia_kg_m2{0};
};

/// A joint (mobilizer) connecting child to parent.
///  - "weld": child rigidly fixed to parent (femur to ground in the knee rig).
///  - "tibiofemoral_6dof": translations of the child origin in the parent frame,
///    then a body-fixed 3-1-2 (z, x, y) rotation; +z extension, +x adduction,
///    +y internal rotation (seed Chapter 3, "Generalized Coordinates").
///  - "patellofemoral_path": 1 dof, the child origin's y in the parent frame;
///    x translation and z rotation follow splines of it (seed Figure 10).
///  - "kinematic_tibiofemoral": 1 dof (flexion); the other five tibiofemoral
///    coordinates and the patella follow spline tables of flexion (KinematicKnee).
///  - "bushing_312": 6 dof, translations then a body-fixed 3-1-2 rotation
///    (pelvis to ground, Appendix B); "gimbal_312": the 3-1-2 rotations only
///    (hip); "pin": 1 rotation about `axis` (ankle, subtalar, MTP).
/// The joint frame sits at locationInParent_m in the parent and at the child's
/// origin (Appendix B: joints at segment origins).
struct JointSpec {
    std::string name;
    std::string type;
    std::string parent, child;
    SimTK::Vec3 locationInParent_m{0};    ///< joint frame origin in the parent
    SimTK::Vec3 axis{0, 0, 1};            ///< pin: rotation axis in the parent frame
    SimTK::Vec3 defaultRotations_deg{0};  ///< bushing/gimbal: about z, x, y
    std::vector<std::string> coordinateNames;
    SimTK::Vec3 defaultTranslation_m{0};  ///< tibiofemoral: reference translation
    double defaultPathCoordinate_m = 0;   ///< patellofemoral: y at full extension
    std::string pathFile;                 ///< patellofemoral: CSV ty_m,tx_m,rz_rad
    std::string couplingFile;             ///< kinematic_tibiofemoral: CSV of coordinates vs flexion
    std::string sourceFile;               ///< where this joint was declared
};

struct WrapSphereSpec {
    std::string name;
    std::string body;
    SimTK::Vec3 center_m{0};
    double radius_m = 0;
};

/// A Blankevoort ligament bundle (seed Eqs 5-7, Tables 2, 3, 7).
struct LigamentSpec {
    std::string name;
    BodyPointSpec origin, insertion;
    double stiffness_N = 0;             ///< k, N per unit strain
    double referenceStrain = 0;         ///< strain at the reference configuration
    double transitionStrain = 0.03;     ///< eps1
    double damping_Ns_per_m = 10;       ///< c
    std::string wrapSphere;             ///< empty: straight line
};

/// One bounded tibial plateau plane, in the plane body's frame.
struct ContactPlaneSpec {
    std::string name;
    SimTK::Vec3 origin_m{0};
    SimTK::Vec3 normal{0, 1, 0};        ///< out of the tibia, toward the femur
    SimTK::Vec3 anteriorAxis{1, 0, 0};  ///< in-plane axis 1 (orthogonalised)
    double halfLengthAP_m = 0;          ///< along axis 1
    double halfLengthML_m = 0;          ///< along normal x axis 1
    double maxDepth_m = 0.01;
    double edgeBand_m = 0.0;            ///< smooth stiffness taper at the edges (0: hard edge)
    double onsetDepth_m = 0.0;          ///< quadratic onset of each triangle's force (0: Eq 4 exactly)
};

/// Elastic-foundation cartilage contact (seed Eq 4).
struct ContactSpec {
    bool present = false;
    std::string meshFile;               ///< absolute path after loading
    std::string meshBody, planeBody;
    SimTK::Vec3 meshTranslation_m{0};
    SimTK::Vec3 meshRotationXYZ_deg{0}; ///< body-fixed X, then Y, then Z
    double meshScaleToMetres = 1.0;
    double youngsModulus_Pa = 5e6;
    double poissonRatio = 0.45;
    double combinedThickness_m = 0.006;
    std::vector<ContactPlaneSpec> planes;
};

struct WrapCylinderSpec {
    std::string name, body;
    SimTK::Vec3 rotationXYZ_deg{0}, translation_m{0};
    double radius_m = 0;
    std::string quadrant;               ///< "", "+x", "-x", "+y", "-y"
};

struct WrapEllipsoidSpec {
    std::string name, body;
    SimTK::Vec3 rotationXYZ_deg{0}, translation_m{0};
    SimTK::Vec3 radii_m{0};
};

/// Which wrap surface a muscle path uses, between which of its points.
struct MuscleWrapSpec {
    std::string surface;
    int fromPoint = 0, toPoint = -1;    ///< -1: the last point
};

/// A Thelen 2003 musculotendon (seed Appendix B, Eqs 9-15).
struct MuscleSpec {
    std::string name;
    double maxIsometricForce_N = 0, optimalFiberLength_m = 0, tendonSlackLength_m = 0;
    double pennationAtOptimal_deg = 0;
    double passiveStrainAtOneNormForce = 0.6;  ///< eps0M
    double passiveShape = 4;                   ///< kPE
    double activeShape = 0.35;                 ///< gamma
    double tendonStrainAtOneNormForce = 0.05;  ///< eps0T
    double activationTimeConstant_s = 0.015, deactivationTimeConstant_s = 0.05;
    double maxContractionVelocity_optPerS = 10;
    double maxLengtheningForce = 1.5, forceVelocityShape = 0.3;
    double minimumActivation = 0.01;
    double defaultActivation = 0.01;
    std::vector<BodyPointSpec> path;
    std::vector<MuscleWrapSpec> wraps;
};

struct ModelSpec {
    std::string name;
    std::string sourceFile;             ///< the top-level file that was loaded
    SimTK::Vec3 gravity_m_per_s2{0, -9.80665, 0};
    std::vector<BodySpec> bodies;
    std::vector<JointSpec> joints;
    std::vector<WrapSphereSpec> wrapSpheres;
    std::vector<LigamentSpec> ligaments;
    ContactSpec contact;
    std::vector<WrapCylinderSpec> wrapCylinders;
    std::vector<WrapEllipsoidSpec> wrapEllipsoids;
    std::vector<MuscleSpec> muscles;

    const LigamentSpec* findLigament(const std::string& name) const;
    LigamentSpec* findLigament(const std::string& name);
    const BodySpec* findBody(const std::string& name) const;
};

}  // namespace kneesim
