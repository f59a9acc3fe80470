/// The model seen by a camera (project_model_labels) and its surface count.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "model/model.hpp"

namespace graspcell {

cv::Mat point_label_image(const std::vector<int>& labels, const PointCloudView& cloud, cv::Size size, int none) {
  const size_t n = cloud.points_W.size();
  if (cloud.pixel.size() != n)
    throw std::invalid_argument("point labels: the cloud has " + std::to_string(cloud.pixel.size()) +
                                " pixel indices for " + std::to_string(n) + " points");
  if (labels.size() != n)
    throw std::invalid_argument("point labels: " + std::to_string(labels.size()) + " labels for a cloud of " +
                                std::to_string(n) + " points");
  cv::Mat image(size, CV_32S, cv::Scalar(none));
  const long area = static_cast<long>(size.area());
  for (size_t i = 0; i < n; ++i) {
    const long p = cloud.pixel[i];
    if (p < 0 || p >= area)
      throw std::invalid_argument("point labels: point " + std::to_string(i) + " has pixel " + std::to_string(p) +
                                  " outside the " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                                  " image");
    image.ptr<int>()[p] = labels[i];
  }
  return image;
}

int surface_count(const ModelObject& object) {
  int surfaces = 0;
  for (const Extrusion& e : object.extrusions) surfaces += static_cast<int>(e.polygon.size()) + 2;
  return surfaces;
}

cv::Mat project_model_labels(const SurfaceModel& model, const CameraRig& rig) {
  cv::Mat labels(rig.height, rig.width, CV_32S, cv::Scalar(-1));
  const Eigen::Isometry3d X_LW = rig.X_WL.inverse();
  struct Item {
    double distance;
    int object;
    const Extrusion* extrusion;
  };
  std::vector<Item> items;
  for (const ModelObject& o : model.objects)
    for (const Extrusion& e : o.extrusions) {
      const Eigen::Vector2d c = polygon_centroid(e.polygon);
      items.push_back({(X_LW * Eigen::Vector3d(c.x(), c.y(), e.z_top)).norm(), o.id, &e});
    }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.distance > b.distance; });
  // Sub-pixel vertex positions (8 fractional bits) for cv::fillPoly.
  constexpr int kShift = 8;
  const auto project = [&](const Eigen::Vector2d& xy, double z, cv::Point* out) {
    const Eigen::Vector3d p_L = X_LW * Eigen::Vector3d(xy.x(), xy.y(), z);
    if (p_L.z() <= 1e-6) return false;
    const double u = rig.fx * p_L.x() / p_L.z() + rig.cx, v = rig.fy * p_L.y() / p_L.z() + rig.cy;
    *out = cv::Point(static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift))));
    return true;
  };
  for (const Item& item : items) {
    const Polygon2& polygon = item.extrusion->polygon;
    const size_t n = polygon.size();
    std::vector<cv::Point> top(n), bottom(n);
    bool visible = true;
    for (size_t i = 0; i < n && visible; ++i)
      visible = project(polygon[i], item.extrusion->z_top, &top[i]) &&
                project(polygon[i], item.extrusion->z_bottom, &bottom[i]);
    if (!visible) continue;
    std::vector<std::vector<cv::Point>> faces{top, bottom};
    for (size_t i = 0; i < n; ++i) faces.push_back({top[i], top[(i + 1) % n], bottom[(i + 1) % n], bottom[i]});
    for (const auto& face : faces)
      cv::fillPoly(labels, std::vector<std::vector<cv::Point>>{face}, cv::Scalar(item.object), cv::LINE_8, kShift);
  }
  return labels;
}

}  // namespace graspcell
