// The point-sampled structuring element: a small IMLS field of the element's own sampling (Eq. 8).
#include <pmorph/structuring_element/point_sampled_element.h>

#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pmorph {

struct Point_sampled_element::Data {
  Oriented_point_cloud unit;  // bounding radius 1, centred on its bounding box
  internal::Neighbor_search search;
  double h = 0;               // IMLS kernel width
  double inner = 0;           // min q . m
  double minimum = 0;         // I(0)

  double imls(const Vector3& y, Vector3* gradient) const {
    const std::size_t j0 = search.nearest(y);
    const double d0 = (unit.points[j0] - y).squaredNorm();
    const double inv_h2 = 1 / (h * h);
    double w_sum = 0, a_sum = 0;
    Vector3 m_sum = Vector3::Zero(), dw_a = Vector3::Zero(), dw_sum = Vector3::Zero();
    // Beyond 3 h past the nearest sample the weights are below e^-9 of the nearest one.
    search.for_each_in_ball(y, std::sqrt(d0 + 9 * h * h), [&](std::size_t j, double d2) {
      const double w = std::exp(-(d2 - d0) * inv_h2);
      const Vector3 r = y - unit.points[j];
      const double a = r.dot(unit.normals[j]);
      w_sum += w;
      a_sum += w * a;
      if (gradient) {
        m_sum += w * unit.normals[j];
        const Vector3 dw = (-2 * inv_h2 * w) * r;
        dw_a += a * dw;
        dw_sum += dw;
      }
    });
    const double f = a_sum / w_sum;
    if (gradient) *gradient = (m_sum + dw_a - f * dw_sum) / w_sum;
    return f;
  }
};

Point_sampled_element::Point_sampled_element(const Oriented_point_cloud& shape, double scale) : s_(scale) {
  if (!(scale > 0) || !std::isfinite(scale))
    throw Parameter_error("structuring element: the scale must be positive and finite (got " +
                          std::to_string(scale) + ")");
  if (shape.size() < 4) throw Input_error("point-sampled structuring element: needs at least 4 samples");
  if (!shape.has_normals()) throw Input_error("point-sampled structuring element: the samples need normals");
  auto data = std::make_shared<Data>();
  Vector3 lo = shape.points[0], hi = shape.points[0];
  for (const Vector3& p : shape.points) {
    if (!p.allFinite()) throw Input_error("point-sampled structuring element: non-finite sample");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vector3 centre = (lo + hi) / 2;
  double radius = 0;
  for (const Vector3& p : shape.points) radius = std::max(radius, (p - centre).norm());
  if (!(radius > 0)) throw Input_error("point-sampled structuring element: all samples coincide");
  data->unit.reserve(shape.size());
  for (std::size_t i = 0; i < shape.size(); ++i) {
    const double n = shape.normals[i].norm();
    if (!(n > 0) || !std::isfinite(n))
      throw Input_error("point-sampled structuring element: sample " + std::to_string(i) + " has a zero normal");
    data->unit.push_back((shape.points[i] - centre) / radius, shape.normals[i] / n);
  }
  data->search = internal::Neighbor_search(data->unit.points);
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  double spacing = 0;
  for (const Vector3& p : data->unit.points) {
    data->search.k_nearest(p, 2, idx, d2);
    spacing += std::sqrt(d2.back());
  }
  spacing /= double(data->unit.size());
  data->h = 1.5 * std::max(spacing, 1e-9);
  data->inner = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < data->unit.size(); ++i)
    data->inner = std::min(data->inner, data->unit.points[i].dot(data->unit.normals[i]));
  data->minimum = data->imls(Vector3::Zero(), nullptr);
  if (!(data->minimum < 0) || !(data->inner > 0))
    throw Parameter_error("point-sampled structuring element: the shape must enclose its bounding-box centre "
                          "with outward normals (its field is not negative there)");
  data_ = std::move(data);
}

double Point_sampled_element::value(const Vector3& y) const { return s_ * data_->imls(y / s_, nullptr); }

Vector3 Point_sampled_element::gradient(const Vector3& y) const {
  Vector3 g;
  data_->imls(y / s_, &g);
  return g;
}

double Point_sampled_element::extent(const Vector3& d) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vector3& q : data_->unit.points) best = std::max(best, q.dot(d));
  return s_ * best;
}

Vector3 Point_sampled_element::support_point(const Vector3& d) const {
  double best = -std::numeric_limits<double>::infinity();
  std::size_t arg = 0;
  for (std::size_t j = 0; j < data_->unit.size(); ++j) {
    const double t = data_->unit.points[j].dot(d);
    if (t > best) best = t, arg = j;
  }
  return s_ * data_->unit.points[arg];
}

double Point_sampled_element::inner_radius() const { return s_ * data_->inner; }
double Point_sampled_element::minimum() const { return s_ * data_->minimum; }
const Oriented_point_cloud& Point_sampled_element::unit_samples() const { return data_->unit; }

Point_sampled_element Point_sampled_element::reflection() const {
  auto data = std::make_shared<Data>(*data_);
  for (std::size_t i = 0; i < data->unit.size(); ++i) {
    data->unit.points[i] = -data->unit.points[i];
    data->unit.normals[i] = -data->unit.normals[i];
  }
  data->search = internal::Neighbor_search(data->unit.points);
  data->minimum = data->imls(Vector3::Zero(), nullptr);
  return Point_sampled_element(std::move(data), s_);
}

}  // namespace pmorph
