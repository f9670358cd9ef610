#pragma once
// Sphere-cluster templates for ballast stones (002: four shapes, 44/41/41/41 spheres, largest to
// smallest radius 5:1). A template is stored in units of the cluster size: the smallest sphere
// enclosing the cluster has unit diameter and is centred at the origin. Placing a cluster scales
// every sphere by the wanted size, so the sphere count per template never changes.

#include <string>
#include <vector>

#include "engine/core/types.hpp"
#include "engine/generate/packing.hpp"

namespace ballast {

/// A named set of spheres describing one stone shape.
struct ClusterTemplate {
  std::string name;
  std::vector<SphereSeed> spheres;
};

/// Reads a template CSV: `#` comment lines, an optional `x,y,z,r` header, then one sphere a line.
/// The name is the file stem. Throws std::runtime_error naming the file and line on bad input.
ClusterTemplate read_template_csv(const std::string& path);

/// Writes a template CSV with the given comment lines (each gets a leading `# `).
void write_template_csv(const std::string& path, const ClusterTemplate& t,
                        const std::vector<std::string>& comments);

/// Smallest sphere enclosing all spheres (iterative, accurate to ~1e-4 of its radius).
SphereSeed enclosing_sphere(const std::vector<SphereSeed>& spheres);

/// Spheres of a cluster of the given size: `size` is the diameter of the smallest sphere that
/// encloses the cluster (what a cluster "diameter" means in 002's point-load tests). The enclosing
/// sphere's centre goes to `centre` and the template is turned by `orientation` about it.
std::vector<SphereSeed> place_cluster(const ClusterTemplate& t, double size, const Vec3& centre,
                                      const Quat& orientation);

/// Centroid and principal axes of the volume of the union of a template's spheres.
struct PrincipalFrame {
  Vec3 centroid = Vec3::Zero();  ///< template units
  /// Columns: unit principal axes by decreasing variance (long, intermediate, short), a
  /// right-handed frame; the first two point so that their largest component is positive.
  Mat3 axes = Mat3::Identity();
};

/// The frame of the union's volume moments (same quadrature as describe()).
PrincipalFrame principal_frame(const ClusterTemplate& t);

/// Rotation that turns a template's principal axes (long, intermediate, short) onto x, y, z: the
/// pose of a lump lying on its broadest side, gravity along -z (and the pose in which ISRM loads
/// an irregular lump, across its smallest dimension, along z).
Quat rest_orientation(const ClusterTemplate& t);

/// Shape descriptors of the union of a template's spheres. All are scale and rotation invariant.
struct ShapeDescriptors {
  double length = 0.0;  // L, I, S: extents of the union along its principal axes
  double intermediate = 0.0;
  double shortest = 0.0;
  double elongation = 0.0;  // I / L (small = elongated)
  double flatness = 0.0;    // S / I (small = flat)
  double volume = 0.0;      // of the union of the spheres
  double surface = 0.0;     // exposed surface of the union
  double sphericity = 0.0;  // Wadell: surface of the equal-volume sphere / surface
  double angularity = 0.0;  // RMS relative deviation of the outline from the equivalent ellipsoid
};

/// Measures a template deterministically. Surface, volume and moments come from a fixed
/// quadrature over each sphere's exposed surface (divergence theorem, so overlaps are counted
/// once). The principal axes are those of the union's volume moments. Angularity: along fixed
/// rays from the centroid, the outermost radius rho of the union is compared with that of the
/// ellipsoid having the union's principal moments, scaled to the union's volume; the index is
/// the RMS of rho / rho_ellipsoid - 1. An ellipsoid scores 0; corners and edges that stick out of
/// (and faces that fall inside) the ellipsoid raise it.
ShapeDescriptors describe(const ClusterTemplate& t);

/// The body a template generator fills: an ellipsoid with semi-axes `semi_axes`, cut by planes
/// n . (x / semi_axes) <= offset (n unit, in the ellipsoid's unit-sphere frame). Planes give
/// corners and edges (angularity); without planes the body is smooth.
struct TemplateBody {
  std::string name;
  Vec3 semi_axes = Vec3::Ones();
  std::vector<Vec3> plane_normals;
  std::vector<double> plane_offsets;
  int sphere_count = 41;
  double radius_ratio = 5.0;  // largest : smallest sphere radius
  // Pair rules, in units of the smaller radius of a pair, d = overlap depth r1 + r2 - distance:
  // a bonded pair has min_overlap <= d <= max_overlap; any other pair is apart by a gap of at
  // least `clearance` (d <= -clearance), so bonds installed with a small gap are just the
  // overlapping pairs, whatever the cluster size.
  double max_overlap = 0.8;
  double min_overlap = 0.1;
  double clearance = 0.02;
  // Bonds (overlapping pairs) wanted in the whole cluster; 0 = no target. Each sphere is then
  // chosen among the candidates whose new bonds bring the running count closest to
  // target_bonds * (spheres so far - 1) / (sphere_count - 1) (at least one new bond), and by
  // volume gain among those; the last sphere closes the count on target_bonds where it can.
  int target_bonds = 0;
};

/// Fills the body with spheres, deterministically: candidate centres on a grid inside the body
/// get the radius of the largest inscribed sphere there, clamped to [r_max / ratio, r_max] and
/// shrunk (not below r_max / ratio) until every pair with the chosen spheres obeys the pair rules
/// of TemplateBody; spheres are chosen greedily by how much uncovered body volume they add, and
/// each must overlap one already chosen by at least min_overlap, so the cluster is one connected
/// piece (parallel bonds join every sphere). With target_bonds the cluster carries about that
/// many bonds (002's clusters: 115). The last sphere is forced to r_max / ratio if no smaller one
/// was chosen, so the ratio is exact. The result is normalised to a unit enclosing sphere.
ClusterTemplate generate_template(const TemplateBody& body);

}  // namespace ballast
