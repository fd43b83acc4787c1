// LiDAR obstacles beside the camera's detections (maize paper §4: detections of the stem
// detector are the main navigation information, LiDAR obstacles the auxiliary one). Each
// obstacle is placed in the robot frame (distance, bearing), projected into the image as a box,
// and paired with the detection box it overlaps most.
#pragma once
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/cloud/filters.h"
#include "core/io/yolo_file.h"

namespace furrow::cloud {

struct FusionOptions {
  camera::Pose robot_from_lidar;  // identity: the LiDAR frame is the robot frame
  double min_iou = 0.1;           // a pairing needs at least this overlap (intersection over union)
};

struct FusedObstacle {
  size_t cluster = 0;                      // index into the clusters given
  Eigen::Vector3d centroid_robot{0, 0, 0};  // metres, robot frame (x forward, y left, z up)
  double distance_m = 0;                    // horizontal, from the robot origin
  double bearing_deg = 0;                   // positive to the left
  bool in_image = false;                    // some of its points project inside the image
  double left = 0, top = 0, right = 0, bottom = 0;  // image box of its points, pixels (if in_image)
  int detection = -1;                       // index of the paired detection, -1 if none
  double iou = 0;
};

std::vector<FusedObstacle> fuse_obstacles(const PointCloud& cloud, const std::vector<Cluster>& clusters,
                                          const camera::Intrinsics& intrinsics, const camera::Pose& camera_from_lidar,
                                          const std::vector<io::Detection>& detections,
                                          const FusionOptions& options = {});

}  // namespace furrow::cloud
