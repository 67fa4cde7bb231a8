// face/geometry.h -- rigid transforms, the pinhole camera and mesh normals.
//
// Coordinates: models and cameras use the graphics (OBJ / OpenGL)
// convention: x right, y up, z towards the viewer, millimetres.  The camera
// sits at the origin looking along -z, so a point in front of it has z < 0
// and its depth is -z.  Image pixels: u to the right, v down, (0, 0) the
// centre of the top-left pixel.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_GEOMETRY_H_
#define LIPKIT_FACE_GEOMETRY_H_

#include <array>
#include <string>
#include <vector>

#include "matrix/matrix-common.h"

namespace lipkit {

typedef Eigen::Vector3d Vec3;
typedef Eigen::Matrix3d Mat3;

/// Rotation matrix of a rotation vector (axis * angle, radians; Rodrigues).
Mat3 RotationFromVector(const Vec3 &rvec);
/// Rotation vector of a rotation matrix, angle in [0, pi].
Vec3 VectorFromRotation(const Mat3 &r);
/// Angle in radians of the rotation a^T b (the geodesic distance).
double RotationAngleBetween(const Mat3 &a, const Mat3 &b);

/// x_camera = R x_model + t.  As a 6-vector (head-pose archives): rotation
/// vector in radians, then translation in mm.
struct RigidTransform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 Apply(const Vec3 &p) const { return rotation * p + translation; }
  /// Left-multiplies a small update: new = exp([w]) * this, t' = exp(w) t + dt.
  void ComposeLeft(const Vec3 &w, const Vec3 &dt);
  std::array<double, 6> ToVector() const;
  static RigidTransform FromVector(const double *v6);
};

/// Pinhole intrinsics plus the depth-image encoding.  Stored as a text file
/// of "name value" lines (see ReadCameraFile).
struct Camera {
  int32 width = 640;
  int32 height = 480;
  double fx = 525.0, fy = 525.0;  // focal lengths, pixels
  double cx = 319.5, cy = 239.5;  // principal point, pixels
  /// Millimetres per depth-PNG unit (1.0: PNG values are mm; TUM's 5000
  /// units per metre is 0.2).
  double depth_scale = 1.0;

  /// Projects a camera-space point (z < 0) to pixel coordinates.
  void Project(const Vec3 &p, double *u, double *v) const {
    double inv = -1.0 / p.z();
    *u = cx + fx * p.x() * inv;
    *v = cy - fy * p.y() * inv;
  }
  /// The camera-space point at pixel (u, v) with depth d (mm, > 0).
  Vec3 Unproject(double u, double v, double d) const {
    return Vec3((u - cx) * d / fx, -(v - cy) * d / fy, -d);
  }
  /// 2 x 3 Jacobian of Project at p, rows du and dv.
  void ProjectJacobian(const Vec3 &p, double j[2][3]) const;
  void Check() const;  ///< Throws when a field is out of range.
  bool operator==(const Camera &o) const;
};

/// Reads "width 640\nheight 480\nfx 525\n..." (any order, '#' comments;
/// every field above is required).  Throws naming the file and field.
void ReadCameraFile(const std::string &rxfilename, Camera *cam);
void WriteCameraFile(const std::string &wxfilename, const Camera &cam);

typedef std::array<int32, 3> Triangle;

/// Area-weighted unit vertex normals of a mesh given as V x 3 positions.
void ComputeVertexNormals(const MatrixF &verts,
                          const std::vector<Triangle> &tris, MatrixF *normals);

}  // namespace lipkit

#endif  // LIPKIT_FACE_GEOMETRY_H_
