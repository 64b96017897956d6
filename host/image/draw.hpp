// The --draw picture of `lmhls refine IMG1 IMG2`: both images side by side, every inlier marked, and for an
// evenly spread sample of inliers the epipolar lines of the refined F (F x1 in image 2, F^T x2 in image 1),
// one colour per correspondence, so a reader sees at a glance whether each point sits on its partner's line.
#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace lmhls::image {

struct PairResult;

// Renders the picture (BGR, the loaded — possibly downscaled — images).
cv::Mat epipolar_picture(const PairResult& result, int lines);
// Renders it and writes it atomically as PNG (or any extension OpenCV encodes). Throws UserError.
void write_epipolar_picture(const std::string& path, const PairResult& result, int lines);

}  // namespace lmhls::image
