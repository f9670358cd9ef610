#include "engine/generate/cluster_template.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ballast {
namespace {

// Evenly spread unit vectors (Fibonacci spiral): a fixed quadrature, so results are deterministic.
std::vector<Vec3> fibonacci_directions(int n) {
  std::vector<Vec3> d;
  d.reserve(static_cast<std::size_t>(n));
  const double golden = pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    d.emplace_back(s * std::cos(phi), s * std::sin(phi), z);
  }
  return d;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// A point of the exposed surface of the union: position, outward normal, area weight.
struct SurfacePoint {
  Vec3 x;
  Vec3 n;
  double w;
};

std::vector<SurfacePoint> exposed_surface(const std::vector<SphereSeed>& s, int points_per_sphere) {
  const auto dirs = fibonacci_directions(points_per_sphere);
  std::vector<SurfacePoint> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double w = 4.0 * pi * s[i].radius * s[i].radius / points_per_sphere;
    for (const Vec3& u : dirs) {
      const Vec3 p = s[i].x + s[i].radius * u;
      bool buried = false;
      for (std::size_t j = 0; j < s.size() && !buried; ++j)
        if (j != i && (p - s[j].x).squaredNorm() < s[j].radius * s[j].radius) buried = true;
      if (!buried) out.push_back({p, u, w});
    }
  }
  return out;
}

// Outermost distance from o along unit u to the union's surface; negative if the ray misses.
double outer_radius(const std::vector<SphereSeed>& s, const Vec3& o, const Vec3& u) {
  double best = -1.0;
  for (const auto& b : s) {
    const Vec3 oc = b.x - o;
    const double proj = u.dot(oc);
    const double disc = proj * proj - (oc.squaredNorm() - b.radius * b.radius);
    if (disc >= 0.0) best = std::max(best, proj + std::sqrt(disc));
  }
  return best;
}

}  // namespace

ClusterTemplate read_template_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cluster template: cannot open " + path);
  ClusterTemplate t;
  t.name = std::filesystem::path(path).stem().string();
  std::string line;
  int line_no = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto where = [&] { return path + ":" + std::to_string(line_no) + ": "; };
    if (header_allowed && std::isalpha(static_cast<unsigned char>(s[0]))) {
      if (s != "x,y,z,r") throw std::runtime_error(where() + "expected header 'x,y,z,r', got '" + s + "'");
      header_allowed = false;
      continue;
    }
    header_allowed = false;
    double v[4];
    const char* p = s.c_str();
    for (int k = 0; k < 4; ++k) {
      char* end = nullptr;
      v[k] = std::strtod(p, &end);
      if (end == p) throw std::runtime_error(where() + "expected 4 numbers x,y,z,r, got '" + s + "'");
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (k < 3) {
        if (*p != ',')
          throw std::runtime_error(where() + "expected 4 comma-separated numbers, got '" + s + "'");
        ++p;
      }
    }
    if (*p != '\0') throw std::runtime_error(where() + "trailing text after 4 numbers in '" + s + "'");
    if (!(v[3] > 0.0) || !std::isfinite(v[0] + v[1] + v[2] + v[3]))
      throw std::runtime_error(where() + "radius must be positive and values finite in '" + s + "'");
    t.spheres.push_back({Vec3(v[0], v[1], v[2]), v[3]});
  }
  if (t.spheres.empty()) throw std::runtime_error("cluster template: no spheres in " + path);
  return t;
}

void write_template_csv(const std::string& path, const ClusterTemplate& t,
                        const std::vector<std::string>& comments) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cluster template: cannot write " + path);
  for (const auto& c : comments) out << "# " << c << '\n';
  out << "x,y,z,r\n" << std::setprecision(9);
  for (const auto& s : t.spheres)
    out << s.x.x() << ',' << s.x.y() << ',' << s.x.z() << ',' << s.radius << '\n';
}

SphereSeed enclosing_sphere(const std::vector<SphereSeed>& spheres) {
  if (spheres.empty()) return {};
  // Badoiu-Clarkson: step toward the farthest sphere with a shrinking step. It converges to the
  // minimax centre; the radius is then the exact farthest reach from that centre.
  Vec3 c = Vec3::Zero();
  for (const auto& s : spheres) c += s.x;
  c /= static_cast<double>(spheres.size());
  const auto farthest = [&](const Vec3& at, Vec3& point) {
    double best = -1.0;
    for (const auto& s : spheres) {
      const Vec3 d = s.x - at;
      const double n = d.norm();
      const double reach = n + s.radius;
      if (reach > best) {
        best = reach;
        point = n > 0.0 ? Vec3(s.x + d / n * s.radius) : Vec3(s.x + Vec3(s.radius, 0, 0));
      }
    }
    return best;
  };
  Vec3 p = Vec3::Zero();
  for (int k = 1; k <= 20000; ++k) {
    farthest(c, p);
    c += (p - c) / (k + 1.0);
  }
  return {c, farthest(c, p)};
}

std::vector<SphereSeed> place_cluster(const ClusterTemplate& t, double size, const Vec3& centre,
                                      const Quat& orientation) {
  if (!(size > 0.0)) throw std::invalid_argument("place_cluster: size must be positive");
  const SphereSeed hull = enclosing_sphere(t.spheres);
  const double scale = size / (2.0 * hull.radius);
  const Mat3 r = orientation.normalized().toRotationMatrix();
  std::vector<SphereSeed> out;
  out.reserve(t.spheres.size());
  for (const auto& s : t.spheres) out.push_back({centre + scale * (r * (s.x - hull.x)), scale * s.radius});
  return out;
}

namespace {

// Volume, surface, centroid and covariance of the union of spheres `s`, by the divergence theorem
// over the exposed-surface quadrature.
struct UnionMoments {
  double volume = 0.0;
  double area = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 covariance = Mat3::Zero();
};

UnionMoments union_moments(const std::vector<SphereSeed>& s) {
  const auto surf = exposed_surface(s, 2400);
  // Divergence theorem: div(x) = 3, div(x x_i) = 4 x_i, div(x x_i x_j) = 5 x_i x_j.
  UnionMoments m;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& p : surf) {
    const double xn = p.x.dot(p.n) * p.w;
    m.area += p.w;
    m.volume += xn / 3.0;
    first += p.x * (xn / 4.0);
    second += p.x * p.x.transpose() * (xn / 5.0);
  }
  m.centroid = first / m.volume;
  m.covariance = second / m.volume - m.centroid * m.centroid.transpose();
  return m;
}

// The spheres about their mean centre: the surface quadrature is exact only up to its error
// times |x|.
std::vector<SphereSeed> centred(const ClusterTemplate& t, Vec3& mean) {
  mean = Vec3::Zero();
  for (const auto& b : t.spheres) mean += b.x;
  mean /= static_cast<double>(t.spheres.size());
  std::vector<SphereSeed> s = t.spheres;
  for (auto& b : s) b.x -= mean;
  return s;
}

}  // namespace

PrincipalFrame principal_frame(const ClusterTemplate& t) {
  PrincipalFrame f;
  if (t.spheres.empty()) return f;
  Vec3 mean;
  const UnionMoments m = union_moments(centred(t, mean));
  Eigen::SelfAdjointEigenSolver<Mat3> eig(m.covariance);  // ascending eigenvalues
  f.centroid = m.centroid + mean;
  for (int k = 0; k < 2; ++k) {
    Vec3 a = eig.eigenvectors().col(2 - k);
    Eigen::Index big = 0;
    a.cwiseAbs().maxCoeff(&big);
    if (a[big] < 0.0) a = -a;  // a fixed sign, so the pose does not depend on the solver's choice
    f.axes.col(k) = a;
  }
  f.axes.col(2) = f.axes.col(0).cross(f.axes.col(1));
  return f;
}

Quat rest_orientation(const ClusterTemplate& t) {
  // R maps axis k onto unit vector k: R = axes^T (orthonormal, right-handed).
  return Quat(Mat3(principal_frame(t).axes.transpose())).normalized();
}

ShapeDescriptors describe(const ClusterTemplate& t) {
  ShapeDescriptors d;
  if (t.spheres.empty()) return d;
  Vec3 mean;
  const std::vector<SphereSeed> s = centred(t, mean);
  const UnionMoments mom = union_moments(s);
  const double vol = mom.volume, area = mom.area;
  const Vec3 centroid = mom.centroid;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(mom.covariance);  // ascending eigenvalues
  const Mat3 axes = eig.eigenvectors();

  Vec3 extent;
  for (int k = 0; k < 3; ++k) {
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (const auto& b : s) {
      const double c = axes.col(k).dot(b.x);
      lo = std::min(lo, c - b.radius);
      hi = std::max(hi, c + b.radius);
    }
    extent[k] = hi - lo;
  }
  // Name the extents by size: the axis of largest variance need not be the longest extent.
  std::sort(extent.data(), extent.data() + 3);
  d.length = extent[2];
  d.intermediate = extent[1];
  d.shortest = extent[0];
  d.elongation = d.intermediate / d.length;
  d.flatness = d.shortest / d.intermediate;
  d.volume = vol;
  d.surface = area;
  d.sphericity = std::cbrt(pi) * std::pow(6.0 * vol, 2.0 / 3.0) / area;

  // A solid ellipsoid of semi-axis a has variance a^2 / 5 along it; rescale to the union's volume.
  Vec3 semi;
  for (int k = 0; k < 3; ++k) semi[k] = std::sqrt(5.0 * std::max(eig.eigenvalues()[k], 0.0));
  semi *= std::cbrt(vol / (4.0 / 3.0 * pi * semi.prod()));
  double sum = 0.0;
  int hits = 0;
  for (const Vec3& u : fibonacci_directions(4000)) {
    const double rho = outer_radius(s, centroid, u);
    if (rho <= 0.0) continue;
    const Vec3 q = axes.transpose() * u;
    const double rho_e = 1.0 / q.cwiseQuotient(semi).norm();
    sum += (rho / rho_e - 1.0) * (rho / rho_e - 1.0);
    ++hits;
  }
  d.angularity = hits > 0 ? std::sqrt(sum / hits) : 0.0;
  return d;
}

ClusterTemplate generate_template(const TemplateBody& body) {
  if (body.plane_normals.size() != body.plane_offsets.size())
    throw std::invalid_argument("generate_template: one offset per plane normal");
  if (body.sphere_count < 2 || !(body.radius_ratio >= 1.0))
    throw std::invalid_argument("generate_template: need at least two spheres and ratio >= 1");
  const Vec3 a = body.semi_axes;
  const auto inside = [&](const Vec3& x) {
    const Vec3 q = x.cwiseQuotient(a);
    if (q.squaredNorm() > 1.0) return false;
    for (std::size_t k = 0; k < body.plane_normals.size(); ++k)
      if (body.plane_normals[k].dot(q) > body.plane_offsets[k]) return false;
    return true;
  };
  // The body is convex and holds the origin, so its surface is found exactly along rays.
  std::vector<Vec3> surface;
  for (const Vec3& u : fibonacci_directions(6000)) {
    const Vec3 ua = u.cwiseQuotient(a);
    double tmax = 1.0 / ua.norm();
    for (std::size_t k = 0; k < body.plane_normals.size(); ++k) {
      const double c = body.plane_normals[k].dot(ua);
      if (c > 0.0) tmax = std::min(tmax, body.plane_offsets[k] / c);
    }
    surface.push_back(tmax * u);
  }
  const auto inscribed = [&](const Vec3& x) {
    double best = std::numeric_limits<double>::max();
    for (const Vec3& p : surface) best = std::min(best, (p - x).squaredNorm());
    return std::sqrt(best);
  };

  // Voxels of the body measure coverage and are the candidate centres. About 16,000 cells over
  // the bounding box: fine enough to seat a sphere on two or three others within the pair rules.
  const double h = std::cbrt(8.0 * a.prod() / 16000.0);
  const Eigen::Vector3i n = (2.0 * a / h).array().ceil().cast<int>();
  std::vector<Vec3> voxels;
  std::vector<Vec3> cand;
  std::vector<double> cand_r;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const Vec3 x = Vec3(i + 0.5, j + 0.5, k + 0.5) * h - n.cast<double>() * (0.5 * h);
        if (!inside(x)) continue;
        voxels.push_back(x);
        cand.push_back(x);
        cand_r.push_back(inscribed(x));
      }
  if (cand.empty()) throw std::runtime_error("generate_template: body too small for its grid: " + body.name);
  const double r_max = *std::max_element(cand_r.begin(), cand_r.end());
  const double r_min = r_max / body.radius_ratio;
  for (double& r : cand_r) r = std::clamp(r, r_min, r_max);

  std::vector<char> covered(voxels.size(), 0);
  std::vector<SphereSeed> chosen;
  // Overlap depth of a sphere of radius r at x with chosen sphere c, over the smaller radius.
  const auto depth = [](const Vec3& x, double r, const SphereSeed& c) {
    return (r + c.radius - (c.x - x).norm()) / std::min(r, c.radius);
  };
  // Each chosen pair is either bonded (depth in [min_overlap, max_overlap]) or clearly apart
  // (depth <= -clearance), so the bond count does not hang on a near-touch.
  const auto admissible = [&](const Vec3& x, double r) {
    bool joined = chosen.empty();
    for (const auto& c : chosen) {
      const double d = depth(x, r, c);
      if (d > body.max_overlap + 1e-12) return false;
      if (d >= body.min_overlap) joined = true;
      else if (d > 1e-12 - body.clearance) return false;
    }
    return joined;
  };
  // Largest admissible radius in [r_min, r0] at x, or 0. Each depth grows with r, so the largest
  // admissible radius is r0 or a radius at which some pair sits at the upper end of an allowed
  // band (depth max_overlap or -clearance): try those from the top down.
  std::vector<double> trial;
  const auto largest_radius = [&](const Vec3& x, double r0) {
    trial.assign(1, r0);
    for (const auto& c : chosen) {
      const double dist = (c.x - x).norm();
      for (const double f : {body.max_overlap, -body.clearance}) {
        // r + rc - dist = f min(r, rc): solve on the branch r <= rc, then on r >= rc.
        const double below = (dist - c.radius) / (1.0 - f);
        const double above = dist - c.radius * (1.0 - f);
        const double r = below <= c.radius ? below : above;
        if (r < r0 && r >= r_min * (1.0 - 1e-12)) trial.push_back(r);
      }
    }
    std::sort(trial.begin(), trial.end(), std::greater<>());
    for (const double r : trial)
      if (admissible(x, std::max(r, r_min))) return std::max(r, r_min);
    return 0.0;
  };
  const auto gain = [&](const Vec3& x, double r) {
    int g = 0;
    for (std::size_t v = 0; v < voxels.size(); ++v)
      if (!covered[v] && (voxels[v] - x).squaredNorm() < r * r) ++g;
    return g;
  };
  const auto bonds_with_chosen = [&](const Vec3& x, double r) {
    int k = 0;
    for (const auto& c : chosen) k += depth(x, r, c) >= body.min_overlap ? 1 : 0;
    return k;
  };
  int bonds = 0;
  for (int pick = 0; pick < body.sphere_count; ++pick) {
    const bool last = pick + 1 == body.sphere_count;
    bool need_small = last;
    for (const auto& c : chosen) need_small = need_small && c.radius > r_min * (1.0 + 1e-9);
    // Bonds this sphere should add to keep the running total on target_bonds * pick / (n - 1).
    const int want = body.target_bonds > 0
                         ? std::max(1, static_cast<int>(std::lround(body.target_bonds * pick /
                                                                    (body.sphere_count - 1.0))) - bonds)
                         : 0;
    int best_miss = std::numeric_limits<int>::max(), best_gain = -1, best_new = 0;
    std::size_t best = 0;
    double best_r = 0.0;
    for (std::size_t c = 0; c < cand.size(); ++c) {
      // The first sphere is the largest inscribed one: it fixes r_max.
      if (pick == 0 && cand_r[c] < r_max) continue;
      const double r = need_small ? (admissible(cand[c], r_min) ? r_min : 0.0) : largest_radius(cand[c], cand_r[c]);
      if (r <= 0.0) continue;
      const int added = bonds_with_chosen(cand[c], r);
      const int miss = body.target_bonds > 0 ? std::abs(added - want) : 0;
      if (miss > best_miss) continue;
      const int g = gain(cand[c], r);
      if (miss < best_miss || g > best_gain) {
        best_miss = miss;
        best_gain = g;
        best = c;
        best_r = r;
        best_new = added;
      }
    }
    if (best_gain < 0)
      throw std::runtime_error("generate_template: no admissible candidate for sphere " + std::to_string(pick + 1) +
                               " of " + body.name);
    chosen.push_back({cand[best], best_r});
    bonds += best_new;
    for (std::size_t v = 0; v < voxels.size(); ++v)
      if ((voxels[v] - cand[best]).squaredNorm() < best_r * best_r) covered[v] = 1;
  }

  const SphereSeed hull = enclosing_sphere(chosen);
  ClusterTemplate t;
  t.name = body.name;
  for (const auto& c : chosen)
    t.spheres.push_back({(c.x - hull.x) / (2.0 * hull.radius), c.radius / (2.0 * hull.radius)});
  return t;
}

}  // namespace ballast
