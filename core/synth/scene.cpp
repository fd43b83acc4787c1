// Ray-primitive intersections (analytic) and point-to-surface distances for the field scene.
#include "core/synth/scene.h"

#include <cmath>
#include <limits>

namespace furrow::synth {

namespace {

using Vec3 = Eigen::Vector3d;

struct LocalHit {
  double t;
  Vec3 normal;
  double u = 0, v = 0;  // board coordinates when relevant
};

std::optional<LocalHit> hit_plane(const Plane& p, const Vec3& o, const Vec3& d, double t0, double t1) {
  const double den = p.normal.dot(d);
  if (std::abs(den) < 1e-12) return std::nullopt;
  const double t = p.normal.dot(p.point - o) / den;
  if (!(t > t0 && t < t1)) return std::nullopt;
  return LocalHit{t, p.normal};
}

// Hit of the local z = 0 plane of `world_from_local`, with local (x, y) of the hit.
std::optional<LocalHit> hit_local_plane(const camera::Pose& w_from_l, const Vec3& o, const Vec3& d, double t0,
                                        double t1) {
  const Vec3 n = w_from_l.rotation.col(2);
  const double den = n.dot(d);
  if (std::abs(den) < 1e-12) return std::nullopt;
  const double t = n.dot(w_from_l.translation - o) / den;
  if (!(t > t0 && t < t1)) return std::nullopt;
  const Vec3 local = w_from_l.rotation.transpose() * (o + t * d - w_from_l.translation);
  LocalHit h{t, n};
  h.u = local.x();
  h.v = local.y();
  return h;
}

std::optional<LocalHit> hit_box(const Box& b, const Vec3& o, const Vec3& d, double t0, double t1) {
  const Vec3 lo = b.world_from_local.rotation.transpose() * (o - b.world_from_local.translation);
  const Vec3 ld = b.world_from_local.rotation.transpose() * d;
  double tn = -std::numeric_limits<double>::infinity(), tf = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ld(a)) < 1e-15) {
      if (std::abs(lo(a)) > b.half_extents(a)) return std::nullopt;
      continue;
    }
    double ta = (-b.half_extents(a) - lo(a)) / ld(a), tb = (b.half_extents(a) - lo(a)) / ld(a);
    double s = -1;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1;
    }
    if (ta > tn) {
      tn = ta;
      axis = a;
      sign = s;
    }
    tf = std::min(tf, tb);
  }
  if (tn > tf || axis < 0 || !(tn > t0 && tn < t1)) return std::nullopt;  // inside-the-box origins are not used
  Vec3 ln = Vec3::Zero();
  ln(axis) = sign;
  return LocalHit{tn, b.world_from_local.rotation * ln};
}

std::optional<LocalHit> hit_cylinder(const Cylinder& c, const Vec3& o, const Vec3& d, double t0, double t1) {
  std::optional<LocalHit> best;
  const Vec3 w = o - c.base;
  const double dd = d.dot(c.axis), wd = w.dot(c.axis);
  const Vec3 dp = d - dd * c.axis, wp = w - wd * c.axis;
  const double a = dp.squaredNorm(), b = 2 * dp.dot(wp), cc = wp.squaredNorm() - c.radius * c.radius;
  if (a > 1e-15) {
    const double disc = b * b - 4 * a * cc;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / (2 * a);
      const double h = wd + t * dd;
      if (t > t0 && t < t1 && h >= 0 && h <= c.length) {
        const Vec3 radial = (wp + t * dp).normalized();
        best = LocalHit{t, radial};
      }
    }
  }
  // End caps.
  if (std::abs(dd) > 1e-15) {
    for (double h : {0.0, c.length}) {
      const double t = (h - wd) / dd;
      if (!(t > t0 && t < t1) || (best && t >= best->t)) continue;
      if ((wp + t * dp).squaredNorm() <= c.radius * c.radius) best = LocalHit{t, h == 0.0 ? Vec3(-c.axis) : c.axis};
    }
  }
  return best;
}

// Bounding sphere of a finite primitive (radius < 0: unbounded).
void bounding_sphere(const Shape& shape, Vec3* centre, double* radius) {
  *radius = -1;
  if (const auto* r = std::get_if<Rectangle>(&shape)) {
    *centre = r->world_from_local.translation;
    *radius = std::hypot(r->half_x, r->half_y);
  } else if (const auto* bp = std::get_if<BoardPrimitive>(&shape)) {
    const Eigen::Vector2d mid = (bp->board.paper_min() + bp->board.paper_max()) / 2;
    *centre = bp->world_from_board * Vec3(mid.x(), mid.y(), 0);
    *radius = (bp->board.paper_max() - bp->board.paper_min()).norm() / 2;
  } else if (const auto* b = std::get_if<Box>(&shape)) {
    *centre = b->world_from_local.translation;
    *radius = b->half_extents.norm();
  } else if (const auto* c = std::get_if<Cylinder>(&shape)) {
    *centre = c->base + c->axis * (c->length / 2);
    *radius = std::hypot(c->radius, c->length / 2);
  }
}

// False when the ray cannot touch the sphere within (t0, t1).
inline bool may_hit(const Vec3& centre, double radius, const Vec3& o, const Vec3& d, double t0, double t1) {
  const Vec3 oc = centre - o;
  const double tc = oc.dot(d);
  const double dist2 = oc.squaredNorm() - tc * tc;
  if (dist2 > radius * radius) return false;
  return tc + radius > t0 && tc - radius < t1;
}

}  // namespace

int Scene::add(Shape shape, Surface surface) {
  Primitive p{std::move(shape), std::move(surface)};
  bounding_sphere(p.shape, &p.bound_centre, &p.bound_radius);
  primitives.push_back(std::move(p));
  return static_cast<int>(primitives.size()) - 1;
}

std::optional<Hit> Scene::cast(const Vec3& o, const Vec3& d, double t_min, double t_max) const {
  std::optional<Hit> best;
  double limit = t_max;
  for (size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& prim = primitives[i];
    if (prim.bound_radius >= 0 && !may_hit(prim.bound_centre, prim.bound_radius, o, d, t_min, limit)) continue;
    std::optional<LocalHit> h;
    int region = 0;
    double reflect = prim.surface.reflectivity;
    cv::Vec3f colour = prim.surface.colour;
    if (const auto* p = std::get_if<Plane>(&prim.shape)) {
      h = hit_plane(*p, o, d, t_min, limit);
    } else if (const auto* r = std::get_if<Rectangle>(&prim.shape)) {
      h = hit_local_plane(r->world_from_local, o, d, t_min, limit);
      if (h && (std::abs(h->u) > r->half_x || std::abs(h->v) > r->half_y)) h.reset();
    } else if (const auto* bp = std::get_if<BoardPrimitive>(&prim.shape)) {
      h = hit_local_plane(bp->world_from_board, o, d, t_min, limit);
      if (h) {
        const double r = bp->board.reflectance(h->u, h->v);
        if (r < 0) {
          h.reset();
        } else {
          region = bp->board.region(h->u, h->v);
          // Printed reflectance drives both sensors: black ink returns weakly to the LiDAR too.
          reflect = r;
          colour = cv::Vec3f(static_cast<float>(r), static_cast<float>(r), static_cast<float>(r));
        }
      }
    } else if (const auto* b = std::get_if<Box>(&prim.shape)) {
      h = hit_box(*b, o, d, t_min, limit);
    } else if (const auto* c = std::get_if<Cylinder>(&prim.shape)) {
      h = hit_cylinder(*c, o, d, t_min, limit);
    }
    if (!h) continue;
    limit = h->t;
    Hit hit;
    hit.t = h->t;
    hit.primitive = static_cast<int>(i);
    hit.point = o + h->t * d;
    hit.normal = h->normal.dot(d) > 0 ? Vec3(-h->normal) : h->normal;
    hit.reflectivity = reflect;
    hit.colour = colour;
    hit.region = region;
    best = hit;
  }
  return best;
}

double Scene::distance_to(int index, const Vec3& p) const {
  const Primitive& prim = primitives.at(static_cast<size_t>(index));
  if (const auto* pl = std::get_if<Plane>(&prim.shape)) return std::abs(pl->normal.dot(p - pl->point));
  if (const auto* r = std::get_if<Rectangle>(&prim.shape)) {
    const Vec3 l = r->world_from_local.inverse() * p;
    const double dx = std::max(0.0, std::abs(l.x()) - r->half_x), dy = std::max(0.0, std::abs(l.y()) - r->half_y);
    return std::sqrt(dx * dx + dy * dy + l.z() * l.z());
  }
  if (const auto* bp = std::get_if<BoardPrimitive>(&prim.shape)) {
    const Vec3 l = bp->world_from_board.inverse() * p;
    const Eigen::Vector2d a = bp->board.paper_min(), b = bp->board.paper_max();
    const double dx = std::max({0.0, a.x() - l.x(), l.x() - b.x()});
    const double dy = std::max({0.0, a.y() - l.y(), l.y() - b.y()});
    return std::sqrt(dx * dx + dy * dy + l.z() * l.z());
  }
  if (const auto* b = std::get_if<Box>(&prim.shape)) {
    const Vec3 l = b->world_from_local.inverse() * p;
    const Vec3 q = l.cwiseAbs() - b->half_extents;
    const double outside = q.cwiseMax(0.0).norm();
    const double inside = std::min(0.0, q.maxCoeff());
    return std::abs(outside + inside);
  }
  const auto& c = std::get<Cylinder>(prim.shape);
  const Vec3 w = p - c.base;
  const double h = w.dot(c.axis);
  const double radial = (w - h * c.axis).norm();
  const double dr = radial - c.radius;
  const double dh = std::max(-h, h - c.length);
  if (dh <= 0) return std::abs(dr) < -dh ? std::abs(dr) : (dr <= 0 ? -dh : dr);
  return dr <= 0 ? dh : std::sqrt(dr * dr + dh * dh);
}

int add_board_on_stand(Scene& scene, const Chessboard& board, const camera::Pose& world_from_board, bool stand) {
  Surface paper{"board", board.white_reflectance, {0.8f, 0.8f, 0.8f}, 0};
  const int index = scene.add(BoardPrimitive{board, world_from_board}, paper);
  if (stand) {
    // Two legs from the lower paper corners down to the ground, 2 cm behind the paper so they
    // never poke through it.
    const Eigen::Vector2d a = board.paper_min(), b = board.paper_max();
    for (double u : {a.x() + 0.15 * (b.x() - a.x()), a.x() + 0.85 * (b.x() - a.x())}) {
      Eigen::Vector3d top = world_from_board * Eigen::Vector3d(u, b.y(), 0.02);
      if (top.z() <= 0.01) continue;
      Cylinder leg;
      leg.base = {top.x(), top.y(), 0.0};
      leg.axis = Eigen::Vector3d::UnitZ();
      leg.radius = 0.015;
      leg.length = top.z();
      scene.add(leg, Surface{"stand", 0.15, {0.08f, 0.08f, 0.09f}, 0});
    }
  }
  return index;
}

}  // namespace furrow::synth
