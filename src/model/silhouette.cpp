/// Step 4a of build_model: object silhouettes in the left image re-drawn by a
/// colour graph cut (GrabCut's energy) inside a band around each one.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/imgproc/detail/gcgraph.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/model_internal.hpp"

namespace graspcell::model_detail {
namespace {

constexpr int kNoPoint = -2;           // label of a pixel without a cloud point
constexpr int kComponents = 5;         // per colour model, as GrabCut
constexpr int kKMeansIterations = 10;
constexpr double kRidge = 0.25;        // (grey level)^2 added to each covariance's diagonal
constexpr double kGamma = 50.0;        // GrabCut's smoothness weight
constexpr int kMinSamples = 20;        // per colour model, else the object is left as it is
/// An object the cut would keep less of than this share is left as it is (a
/// correction of the silhouette, not a verdict on the object).
constexpr double kMinKept = 0.5;
constexpr int kColourRing = 4;         // px: the colour models sample this far beyond the band
/// Colour feature of a BGR pixel: CIE Lab (OpenCV's 8-bit scaling) with the
/// lightness weighted by 1/4, so shading (a seen side darker than the top)
/// weighs less than hue.
constexpr float kLightnessWeight = 0.25f;

using Colour = Eigen::Vector3d;

/// The 8 neighbours, diagonals at odd k; the first 4 are the ones before a
/// pixel in row-major order (each pair once).
constexpr int kNeighbourRow[8] = {0, -1, -1, -1, 0, 1, 1, 1};
constexpr int kNeighbourCol[8] = {-1, -1, 0, 1, 1, 1, 0, -1};

/// A Gaussian mixture over colour features, fitted by k-means.
class ColourModel {
 public:
  /// Fits kComponents components to `samples` (deterministic: initial
  /// centres at the quantiles of the samples along their widest axis).
  explicit ColourModel(const std::vector<Colour>& samples) {
    Colour lo = samples.front(), hi = samples.front();
    for (const Colour& c : samples) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    std::vector<double> along;
    along.reserve(samples.size());
    for (const Colour& c : samples) along.push_back(c[axis]);
    std::array<Colour, kComponents> centre;
    size_t sorted_below = 0;  // along[0, sorted_below) holds no value above those after it
    for (int k = 0; k < kComponents; ++k) {
      const size_t q = (samples.size() * static_cast<size_t>(2 * k + 1)) / (2 * kComponents);
      // The q-th smallest value, as a full sort would place it.
      std::nth_element(along.begin() + static_cast<std::ptrdiff_t>(std::min(sorted_below, q)),
                       along.begin() + static_cast<std::ptrdiff_t>(q), along.end());
      sorted_below = q + 1;
      const double target = along[q];
      centre[static_cast<size_t>(k)] = *std::min_element(samples.begin(), samples.end(), [&](const Colour& a, const Colour& b) {
        return std::abs(a[axis] - target) < std::abs(b[axis] - target);
      });
    }
    std::vector<int> label(samples.size(), -1);
    for (int it = 0; it < kKMeansIterations; ++it) {
      bool moved = false;
      for (size_t i = 0; i < samples.size(); ++i) {
        double best = INFINITY;
        int nearest = 0;
        for (int k = 0; k < kComponents; ++k) {
          const double d = (samples[i] - centre[static_cast<size_t>(k)]).squaredNorm();
          if (d < best) best = d, nearest = k;
        }
        moved |= nearest != label[i];
        label[i] = nearest;
      }
      // Converged: the centres below would come out as they are.
      if (!moved) break;
      std::array<Colour, kComponents> sum;
      std::array<int, kComponents> n{};
      sum.fill(Colour::Zero());
      for (size_t i = 0; i < samples.size(); ++i) {
        sum[static_cast<size_t>(label[i])] += samples[i];
        ++n[static_cast<size_t>(label[i])];
      }
      for (size_t k = 0; k < kComponents; ++k)
        if (n[k] > 0) centre[k] = sum[k] / n[k];
    }
    std::array<Eigen::Matrix3d, kComponents> scatter;
    std::array<int, kComponents> n{};
    scatter.fill(Eigen::Matrix3d::Zero());
    for (size_t i = 0; i < samples.size(); ++i) {
      const Colour e = samples[i] - centre[static_cast<size_t>(label[i])];
      scatter[static_cast<size_t>(label[i])] += e * e.transpose();
      ++n[static_cast<size_t>(label[i])];
    }
    for (size_t k = 0; k < kComponents; ++k) {
      if (n[k] == 0) continue;
      const Eigen::Matrix3d cov = scatter[k] / n[k] + kRidge * Eigen::Matrix3d::Identity();
      Component c;
      c.mean = centre[k];
      c.inverse = cov.inverse();
      c.log_scale = std::log(static_cast<double>(n[k]) / static_cast<double>(samples.size())) -
                    0.5 * std::log(cov.determinant());
      components_.push_back(c);
    }
  }

  /// -log of the mixture's density at `c` (up to a constant shared by all models).
  double cost(const Colour& c) const {
    double best = -INFINITY, sum = 0.0;
    std::array<double, kComponents> term{};
    for (size_t k = 0; k < components_.size(); ++k) {
      const Colour e = c - components_[k].mean;
      term[k] = components_[k].log_scale - 0.5 * e.dot(components_[k].inverse * e);
      best = std::max(best, term[k]);
    }
    for (size_t k = 0; k < components_.size(); ++k) sum += std::exp(term[k] - best);
    return -(best + std::log(sum));
  }

 private:
  struct Component {
    Colour mean;
    Eigen::Matrix3d inverse;
    double log_scale = 0.0;  // log weight - log sqrt(det cov)
  };
  std::vector<Component> components_;
};

/// sRGB (8-bit) to linear light, per level.
const std::array<float, 256>& linear_levels() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[static_cast<size_t>(i)] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table;
}

/// The colour feature image (CV_32FC3) of a BGR region: CIE Lab (D65) in
/// OpenCV's 8-bit scaling (L * 255 / 100, a + 128, b + 128), computed here
/// rather than by cv::cvtColor, whose 8-bit path builds lookup tables it
/// never frees (about 90 ms at a process's first call).
cv::Mat colour_features(const cv::Mat& bgr) {
  const std::array<float, 256>& linear = linear_levels();
  const auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
  cv::Mat features(bgr.size(), CV_32FC3);
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      const double b = linear[p[0]], g = linear[p[1]], r = linear[p[2]];
      const double x = (0.412453 * r + 0.357580 * g + 0.180423 * b) / 0.950456;
      const double y = 0.212671 * r + 0.715160 * g + 0.072169 * b;
      const double z = (0.019334 * r + 0.119193 * g + 0.950227 * b) / 1.088754;
      const double lightness = y > 0.008856 ? 116.0 * std::cbrt(y) - 16.0 : 903.3 * y;
      features.at<cv::Vec3f>(v, u) = cv::Vec3f(static_cast<float>(lightness * 2.55 * kLightnessWeight),
                                               static_cast<float>(500.0 * (f(x) - f(y)) + 128.0),
                                               static_cast<float>(200.0 * (f(y) - f(z)) + 128.0));
    }
  return features;
}

Colour at(const cv::Mat& features, int v, int u) {
  const cv::Vec3f f = features.at<cv::Vec3f>(v, u);
  return {f[0], f[1], f[2]};
}

/// GrabCut's n-link contrast scale: half the inverse mean squared colour
/// difference over the region's neighbour pairs (0 for a flat region).
double contrast_beta(const cv::Mat& features) {
  double sum_sq = 0.0;
  long pairs = 0;
  for (int v = 0; v < features.rows; ++v)
    for (int u = 0; u < features.cols; ++u)
      for (int k = 0; k < 4; ++k) {
        const int nv = v + kNeighbourRow[k], nu = u + kNeighbourCol[k];
        if (nv < 0 || nu < 0 || nu >= features.cols) continue;
        sum_sq += (at(features, v, u) - at(features, nv, nu)).squaredNorm();
        ++pairs;
      }
  return sum_sq > 0.0 ? 0.5 * static_cast<double>(pairs) / sum_sq : 0.0;
}

/// Labels the free pixels (`vertex` >= 0, `vertices` of them) of a region by
/// a minimum cut: t-links from the two colour models, n-links of GrabCut's
/// contrast weight; a fixed neighbour's n-link joins the free pixel's t-link
/// to that neighbour's side (the same minimum cut). Writes 1 (object side)
/// or 0 into `result` at the free pixels.
void cut_free_pixels(const cv::Mat& features, const cv::Mat& object, const cv::Mat& vertex, int vertices,
                     const ColourModel& object_model, const ColourModel& other_model, cv::Mat& result) {
  const double diagonal = 1.0 / std::sqrt(2.0);
  const double beta = contrast_beta(features);
  cv::detail::GCGraph<double> graph(static_cast<unsigned>(vertices), static_cast<unsigned>(8 * vertices));
  // Per vertex, the n-link weights to its neighbours 4-7 (after it in
  // row-major order): a later vertex's link to it is the same weight.
  std::vector<std::array<double, 4>> later_links(static_cast<size_t>(vertices));
  for (int v = 0; v < vertex.rows; ++v)
    for (int u = 0; u < vertex.cols; ++u) {
      const int self = vertex.at<int>(v, u);
      if (self < 0) continue;
      graph.addVtx();
      const Colour c = at(features, v, u);
      double to_object = other_model.cost(c), to_other = object_model.cost(c);
      for (int k = 0; k < 8; ++k) {
        const int nv = v + kNeighbourRow[k], nu = u + kNeighbourCol[k];
        if (nv < 0 || nu < 0 || nv >= vertex.rows || nu >= vertex.cols) continue;
        const int other = vertex.at<int>(nv, nu);
        // Neighbour k + 4 of neighbour k (k < 4) is this pixel.
        const double w = k < 4 && other >= 0 ? later_links[static_cast<size_t>(other)][static_cast<size_t>(k)]
                                             : (k % 2 == 1 ? diagonal : 1.0) * kGamma *
                                                   std::exp(-beta * (c - at(features, nv, nu)).squaredNorm());
        if (k >= 4) later_links[static_cast<size_t>(self)][static_cast<size_t>(k - 4)] = w;
        if (other >= 0) {
          if (other < self) graph.addEdges(self, other, w, w);
        } else if (object.at<uchar>(nv, nu)) {
          to_object += w;
        } else {
          to_other += w;
        }
      }
      graph.addTermWeights(self, to_object, to_other);
    }
  graph.maxFlow();
  for (int v = 0; v < vertex.rows; ++v)
    for (int u = 0; u < vertex.cols; ++u)
      if (vertex.at<int>(v, u) >= 0) result.at<uchar>(v, u) = graph.inSourceSegment(vertex.at<int>(v, u)) ? 1 : 0;
}

/// The graph cut for object `id` in `roi` of the label image: per pixel of
/// the region 1 if it ends on the object's side, else 0.
cv::Mat cut_object(const cv::Mat& labels, const cv::Mat& left, cv::Rect roi, int id, int band, int ring) {
  const cv::Mat object = labels(roi) == id;
  cv::Mat inside, outside;
  cv::distanceTransform(object, inside, cv::DIST_L1, 3);
  cv::distanceTransform(~object, outside, cv::DIST_L1, 3);
  double deepest = 0.0;
  cv::minMaxLoc(inside, nullptr, &deepest);
  band = std::min(band, static_cast<int>(deepest) / 2);  // a thin wall keeps its core
  if (band == 0) return object / 255;
  const cv::Mat features = colour_features(left(roi));

  std::vector<Colour> object_samples, other_samples;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      if (object.at<uchar>(v, u) && inside.at<float>(v, u) <= band + ring)
        object_samples.push_back(at(features, v, u));
      else if (!object.at<uchar>(v, u) && outside.at<float>(v, u) <= band + ring)
        other_samples.push_back(at(features, v, u));
    }
  if (static_cast<int>(object_samples.size()) < kMinSamples || static_cast<int>(other_samples.size()) < kMinSamples)
    return object / 255;
  const ColourModel object_model(object_samples), other_model(other_samples);

  // Only the free pixels are vertices: the object's within the band of its
  // edge, and the unlabelled ones within the band outside it.
  cv::Mat vertex(roi.size(), CV_32S, cv::Scalar(-1));
  int vertices = 0;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const bool mine = object.at<uchar>(v, u) != 0;
      const int label = labels.at<int>(v + roi.y, u + roi.x);
      if (mine ? inside.at<float>(v, u) <= band : label == -1 && outside.at<float>(v, u) <= band)
        vertex.at<int>(v, u) = vertices++;
    }
  cv::Mat result = object / 255;
  if (vertices == 0) return result;
  cut_free_pixels(features, object, vertex, vertices, object_model, other_model, result);
  return result;
}

}  // namespace

std::vector<int> refine_silhouettes(const PointCloudView& cloud, const cv::Mat& left, const std::vector<int>& point_object,
                                    int objects, const ModelParams& params) {
  if (left.type() != CV_8UC3) throw std::invalid_argument("build_model: the left image must be CV_8UC3 (BGR)");
  const cv::Mat labels = point_label_image(point_object, cloud, left.size(), kNoPoint);
  std::vector<cv::Rect> box(static_cast<size_t>(std::max(0, objects)));
  for (size_t i = 0; i < cloud.pixel.size(); ++i) {
    const int id = point_object[i];
    if (id >= 0 && id < objects)
      box[static_cast<size_t>(id)] |= cv::Rect(cloud.pixel[i] % left.cols, cloud.pixel[i] / left.cols, 1, 1);
  }
  const int band = params.colour_band, margin = params.colour_band + kColourRing;
  std::vector<cv::Rect> roi(box.size());
  std::vector<cv::Mat> side(box.size());
  cv::parallel_for_(cv::Range(0, objects), [&](const cv::Range& range) {
    for (int id = range.start; id < range.end; ++id) {
      const cv::Rect b = box[static_cast<size_t>(id)];
      if (b.area() == 0) continue;
      roi[static_cast<size_t>(id)] = cv::Rect(b.x - margin, b.y - margin, b.width + 2 * margin, b.height + 2 * margin) &
                                     cv::Rect(0, 0, left.cols, left.rows);
      side[static_cast<size_t>(id)] = cut_object(labels, left, roi[static_cast<size_t>(id)], id, band, kColourRing);
    }
  });
  // Applied in id order: a pixel of no object joins the first that claims it.
  cv::Mat refined = labels.clone();
  for (int id = 0; id < objects; ++id) {
    const cv::Rect r = roi[static_cast<size_t>(id)];
    const cv::Mat& s = side[static_cast<size_t>(id)];
    if (s.empty()) continue;
    const cv::Mat object = labels(r) == id;
    if (cv::countNonZero(s & object) < kMinKept * cv::countNonZero(object)) continue;
    for (int v = 0; v < r.height; ++v)
      for (int u = 0; u < r.width; ++u) {
        const int before = labels.at<int>(v + r.y, u + r.x);
        int& after = refined.at<int>(v + r.y, u + r.x);
        if (before == id && !s.at<uchar>(v, u)) after = -1;
        if (before == -1 && after == -1 && s.at<uchar>(v, u)) after = id;
      }
  }
  std::vector<int> out(point_object.size());
  const int* refined_at = refined.ptr<int>();
  cv::parallel_for_(cv::Range(0, static_cast<int>(out.size())), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) out[static_cast<size_t>(i)] = refined_at[cloud.pixel[static_cast<size_t>(i)]];
  }, 8);
  return out;
}

}  // namespace graspcell::model_detail
