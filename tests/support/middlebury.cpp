#include "support/middlebury.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "io/io.hpp"

namespace graspcell {

std::vector<MiddleburyPair> load_middlebury_pairs(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const fs::path stereo = fs::is_directory(root / "stereo") ? root / "stereo" : root;
  std::vector<fs::path> folders;
  if (fs::is_directory(stereo)) {
    for (const auto& entry : fs::directory_iterator(stereo)) {
      const fs::path& p = entry.path();
      if (fs::exists(p / "left.png") && fs::exists(p / "right.png") && fs::exists(p / "disp_left.pfm"))
        folders.push_back(p);
    }
  }
  std::sort(folders.begin(), folders.end());
  const auto grey = [](const cv::Mat& image) {
    if (image.channels() == 1) return image;
    cv::Mat out;
    cv::cvtColor(image, out, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return out;
  };
  std::vector<MiddleburyPair> pairs;
  for (const fs::path& folder : folders) {
    MiddleburyPair pair;
    pair.name = folder.filename().string();
    pair.left = grey(read_image(folder / "left.png"));
    pair.right = grey(read_image(folder / "right.png"));
    pair.ground_truth = read_pfm(folder / "disp_left.pfm");
    double max_d = 0.0;
    for (int v = 0; v < pair.ground_truth.rows; ++v) {
      const float* g = pair.ground_truth.ptr<float>(v);
      for (int u = 0; u < pair.ground_truth.cols; ++u)
        if (std::isfinite(g[u])) max_d = std::max(max_d, static_cast<double>(g[u]));
    }
    pair.num_disparities = (static_cast<int>(std::floor(max_d / 16.0)) + 1) * 16;
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

}  // namespace graspcell
