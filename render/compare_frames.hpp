// The frames of `trayseg compare`: two backends' frames side by side (or
// stacked), and one backend's discs drawn as rings over another's frame.
#pragma once

#include "render/renderer.hpp"

#include <opencv2/core.hpp>

namespace trayseg {

// a beside b (stacked = false) or a above b, with a dark line between them.
cv::Mat side_by_side(const cv::Mat& a, const cv::Mat& b, bool stacked);

// The discs of s as rings of `colour` over a frame drawn with layout L (the
// same tray, rows and scale), periodic images included.
void draw_rings(cv::Mat& frame, const FrameLayout& L, const DiscState& s, const cv::Scalar& colour);

// The ink of the rings and the dividing line (BGR).
inline const cv::Scalar kCompareInk(30, 30, 30);

}  // namespace trayseg
