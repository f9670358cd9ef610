#include "engine/generate/specimen_region.hpp"

#include "engine/walls/stl_reader.hpp"

#include <cmath>
#include <stdexcept>

namespace ballast {
namespace {

/// Whether the ray x + t d (t > 0) crosses triangle abc (Moller-Trumbore).
bool ray_crosses(const Vec3& x, const Vec3& d, const std::array<Vec3, 3>& tri) {
  const Vec3 e1 = tri[1] - tri[0];
  const Vec3 e2 = tri[2] - tri[0];
  const Vec3 p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Vec3 s = x - tri[0];
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(q) * inv > 0.0;
}

}  // namespace

SpecimenRegion SpecimenRegion::box(const Vec3& lo, const Vec3& hi) {
  if ((hi - lo).minCoeff() <= 0.0) throw std::invalid_argument("specimen region: box needs hi > lo on every axis");
  SpecimenRegion r;
  r.kind_ = Kind::box;
  r.lo_ = lo;
  r.hi_ = hi;
  return r;
}

SpecimenRegion SpecimenRegion::cylinder(const Vec3& base, const Vec3& axis, double radius, double height) {
  if (!(radius > 0.0) || !(height > 0.0) || axis.norm() == 0.0)
    throw std::invalid_argument("specimen region: cylinder needs a positive radius, height and a nonzero axis");
  SpecimenRegion r;
  r.kind_ = Kind::cylinder;
  r.base_ = base;
  r.axis_ = axis.normalized();
  r.radius_ = radius;
  r.height_ = height;
  // Bounding box of the two end discs: a disc of normal a spans r sqrt(1 - a_k^2) along axis k.
  const Vec3 top = base + height * r.axis_;
  for (int k = 0; k < 3; ++k) {
    const double ext = radius * std::sqrt(std::max(0.0, 1.0 - r.axis_[k] * r.axis_[k]));
    r.lo_[k] = std::min(base[k], top[k]) - ext;
    r.hi_[k] = std::max(base[k], top[k]) + ext;
  }
  return r;
}

SpecimenRegion SpecimenRegion::mesh(std::vector<std::array<Vec3, 3>> triangles) {
  if (triangles.empty()) throw std::invalid_argument("specimen region: mesh has no triangles");
  SpecimenRegion r;
  r.kind_ = Kind::mesh;
  r.lo_ = triangles[0][0];
  r.hi_ = triangles[0][0];
  for (const auto& t : triangles)
    for (const auto& v : t) {
      r.lo_ = r.lo_.cwiseMin(v);
      r.hi_ = r.hi_.cwiseMax(v);
    }
  r.triangles_ = std::move(triangles);
  return r;
}

SpecimenRegion SpecimenRegion::stl(const std::string& path, double scale, const Vec3& offset) {
  return mesh(read_stl(path, scale, offset));
}

bool SpecimenRegion::contains(const Vec3& x) const {
  switch (kind_) {
    case Kind::box:
      return (x.array() >= lo_.array()).all() && (x.array() <= hi_.array()).all();
    case Kind::cylinder: {
      const Vec3 d = x - base_;
      const double h = d.dot(axis_);
      return h >= 0.0 && h <= height_ && (d - h * axis_).squaredNorm() <= radius_ * radius_;
    }
    case Kind::mesh: {
      if ((x.array() < lo_.array()).any() || (x.array() > hi_.array()).any()) return false;
      // Parity of crossings along an irrational direction (no edge or vertex is hit in practice).
      const Vec3 d = Vec3(0.5773502691896258, 0.5773502691896257, 0.5773502691896259).normalized() +
                     Vec3(1e-7, -3e-7, 2e-7);
      int crossings = 0;
      for (const auto& t : triangles_) crossings += ray_crosses(x, d, t) ? 1 : 0;
      return (crossings % 2) == 1;
    }
  }
  return false;
}

double SpecimenRegion::volume() const {
  switch (kind_) {
    case Kind::box: {
      const Vec3 s = hi_ - lo_;
      return s.x() * s.y() * s.z();
    }
    case Kind::cylinder:
      return pi * radius_ * radius_ * height_;
    case Kind::mesh: {
      // Divergence theorem; the sign follows the orientation, so take the magnitude.
      double v = 0.0;
      for (const auto& t : triangles_) v += t[0].dot(t[1].cross(t[2]));
      return std::abs(v) / 6.0;
    }
  }
  return 0.0;
}

}  // namespace ballast
