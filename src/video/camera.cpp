#include "video/camera.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/output.hpp"

namespace wavetank::video {
namespace {

// A homography whose smallest singular value is this small relative to its largest maps the
// image onto a line: no metric information is left.
constexpr double kSingularRatio = 1e-12;
// Largest plausible image side: guards against garbage widths in hand-edited files.
constexpr int kMaxImageSidePx = 1 << 15;
// Largest matrix of a camera file: 3x3 homographies, up to 14 distortion coefficients.
constexpr double kMaxMatrixEntries = 64;

cv::FileNode find_node(const cv::FileStorage& fs, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    cv::FileNode n = fs[name];
    if (!n.empty() && !n.isNone()) return n;
  }
  return {};
}

int read_size(const cv::FileStorage& fs, const std::string& path, const std::string& key,
              const std::string& old_key) {
  cv::FileNode n = find_node(fs, {key, old_key});
  if (n.empty()) throw InputError(path, key, "required key is missing (image size in pixels)");
  if (!n.isInt()) throw InputError(path, key, "expected an integer number of pixels");
  const int v = static_cast<int>(n);
  if (v <= 0 || v > kMaxImageSidePx) {
    throw InputError(path, key, "expected a positive pixel count, got " + std::to_string(v));
  }
  return v;
}

cv::Mat read_matrix(const cv::FileNode& n, const std::string& path, const std::string& key) {
  // The declared size is checked before OpenCV allocates it (fuzz_camera: a garbled `rows:`
  // asked for 48 GB; a failed allocation is caught below, an overcommitted one is not).
  if (n.isMap()) {
    const cv::FileNode r = n["rows"], c = n["cols"];
    if (!r.isInt() || !c.isInt()) {
      throw InputError(path, key, "expected an opencv-matrix with integer rows and cols");
    }
    {
      const double entries = static_cast<double>(static_cast<int>(r)) * static_cast<int>(c);
      if (static_cast<int>(r) < 0 || static_cast<int>(c) < 0 || entries > kMaxMatrixEntries) {
        throw InputError(path, key,
                         "matrix of " + std::to_string(static_cast<int>(r)) + "x" +
                             std::to_string(static_cast<int>(c)) + " is not a camera matrix");
      }
    }
  }
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    throw InputError(path, key, "expected an opencv-matrix: " + std::string(e.what()));
  }
  if (m.empty()) throw InputError(path, key, "expected an opencv-matrix (rows, cols, dt, data)");
  m.convertTo(m, CV_64F);
  for (auto it = m.begin<double>(); it != m.end<double>(); ++it) {
    if (!std::isfinite(*it)) throw InputError(path, key, "matrix has a non-finite entry");
  }
  return m;
}

cv::Matx33d read_matx33(const cv::FileNode& n, const std::string& path, const std::string& key) {
  cv::Mat m = read_matrix(n, path, key);
  if (m.rows != 3 || m.cols != 3) {
    throw InputError(
        path, key,
        "expected a 3x3 matrix, got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
  }
  return cv::Matx33d(m);
}

void require_regular(const cv::Matx33d& h, const std::string& path, const std::string& key) {
  cv::Vec3d w;
  cv::SVD::compute(h, w, cv::SVD::NO_UV);
  if (!(w[0] > 0.0) || w[2] < kSingularRatio * w[0]) {
    throw InputError(path, key, "homography is singular (it maps the image onto a line)");
  }
}

}  // namespace

bool CameraModel::has_distortion() const {
  if (distortion.empty()) return false;
  return cv::countNonZero(distortion != 0.0) > 0;
}

CameraModel read_camera(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "camera file does not exist");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", "not an OpenCV FileStorage YAML file: " + std::string(e.what()));
  }
  if (!fs.isOpened()) throw InputError(path, "", "cannot read as OpenCV FileStorage YAML");
  // Found by fuzz_camera: a top level that is not a map (a scalar, a list, a second
  // "%YAML:1.0" header, a list of maps) made fs[key] throw cv::Exception (isMap() assertion):
  // exit 1. fs[key] looks in root(), not in getFirstTopLevelNode() (root's first element).
  if (!fs.root().isMap()) {
    throw InputError(path, "",
                     "expected a map of keys (image_width, camera_matrix, ...) at the top level");
  }
  CameraModel c;
  c.image_width = read_size(fs, path, "image_width", "Image_Width");
  c.image_height = read_size(fs, path, "image_height", "Image_Height");
  cv::FileNode k = find_node(fs, {"camera_matrix", "Camera_Matrix"});
  if (k.empty())
    throw InputError(path, "camera_matrix", "required key is missing (3x3 intrinsics)");
  c.camera_matrix = read_matx33(k, path, "camera_matrix");
  if (!(c.camera_matrix(0, 0) > 0 && c.camera_matrix(1, 1) > 0 && c.camera_matrix(2, 2) == 1.0)) {
    throw InputError(path, "camera_matrix", "expected fx > 0, fy > 0 and a last row [0 0 1]");
  }
  cv::FileNode d = find_node(fs, {"distortion_coefficients", "Distortion_Coefficients"});
  if (d.empty()) {
    throw InputError(path, "distortion_coefficients", "required key is missing (k1 k2 p1 p2 [k3])");
  }
  c.distortion = read_matrix(d, path, "distortion_coefficients").reshape(1, 1);
  const int n = c.distortion.cols;
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14) {
    throw InputError(path, "distortion_coefficients",
                     "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(n));
  }
  cv::FileNode e = find_node(fs, {"avg_reprojection_error", "Avg_Reprojection_Error"});
  if (!e.empty()) {
    if (!e.isReal() && !e.isInt())
      throw InputError(path, "avg_reprojection_error", "expected a number");
    c.avg_reprojection_error_px = static_cast<double>(e);
  }
  cv::FileNode h = fs["window_homography"];
  if (h.empty() || h.isNone()) {
    throw InputError(
        path, "window_homography",
        "required key is missing (3x3: undistorted pixel -> (x_m, z_m) on the window)");
  }
  c.window_homography = read_matx33(h, path, "window_homography");
  require_regular(c.window_homography, path, "window_homography");
  cv::FileNode w = fs["water_homography"];
  if (!w.empty() && !w.isNone()) {
    c.water_homography = read_matx33(w, path, "water_homography");
    require_regular(*c.water_homography, path, "water_homography");
  }
  return c;
}

std::string camera_yaml(const CameraModel& c) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << c.image_width;
  fs << "image_height" << c.image_height;
  fs << "camera_matrix" << cv::Mat(c.camera_matrix);
  fs << "distortion_coefficients"
     << (c.distortion.empty() ? cv::Mat::zeros(1, 5, CV_64F) : c.distortion);
  fs << "avg_reprojection_error" << c.avg_reprojection_error_px;
  fs << "window_homography" << cv::Mat(c.window_homography);
  if (c.water_homography) fs << "water_homography" << cv::Mat(*c.water_homography);
  return fs.releaseAndGetString();
}

void write_camera(const std::string& path, const CameraModel& camera) {
  write_text_atomic(path, camera_yaml(camera));
}

cv::Point2d apply_homography(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

cv::Point2d distort_pixel(const CameraModel& camera, cv::Point2d undistorted) {
  if (!camera.has_distortion()) return undistorted;
  const cv::Matx33d& k = camera.camera_matrix;
  // Normalised ray of the undistorted pixel, then the full lens model via projectPoints.
  const double xn =
      (undistorted.x - k(0, 2) - k(0, 1) * (undistorted.y - k(1, 2)) / k(1, 1)) / k(0, 0);
  const double yn = (undistorted.y - k(1, 2)) / k(1, 1);
  std::vector<cv::Point3d> ray{{xn, yn, 1.0}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(ray, cv::Vec3d::all(0), cv::Vec3d::all(0), cv::Mat(k), camera.distortion, out);
  return out[0];
}

cv::Point2d undistort_pixel(const CameraModel& camera, cv::Point2d raw) {
  if (!camera.has_distortion()) return raw;
  std::vector<cv::Point2d> in{raw}, out;
  cv::undistortPoints(in, out, cv::Mat(camera.camera_matrix), camera.distortion, cv::noArray(),
                      cv::Mat(camera.camera_matrix));
  return out[0];
}

cv::Point2d world_to_pixel(const CameraModel& camera, cv::Point2d world_m, bool below_water) {
  const cv::Matx33d& h =
      below_water && camera.water_homography ? *camera.water_homography : camera.window_homography;
  return distort_pixel(camera, apply_homography(h.inv(), world_m));
}

}  // namespace wavetank::video
