#pragma once
// The evaluated kinematics of one posture (scalar T = double or Dual): every
// file coordinate, the pose of every evaluated body and the frames of the
// wrap objects the muscles use. Filled by eval_kinematics and
// eval_wrap_frames (arm_eval.h); kept in HolzbaurData as reusable scratch so
// that an evaluation allocates nothing once the vectors have their sizes.
#include <vector>

#include "arm_models/holzbaur2005/spatial.h"

namespace fesarm {
namespace holz {

// One point of the current path: a (fixed/conditional/moving) path point, or a
// wrap tangent point (wrap = index of the PathWrap, second = r2).
template <class T>
struct PathNode {
  V3<T> p_T;          // in the thorax frame
  int wrap = -1;
  bool second = false;
  T arc = T(0.0);     // r2 nodes: surface length from r1
  int point = -1;     // index into the muscle's points (path points only)
};

template <class T>
struct Kinematics {
  std::vector<T> coord;            // every file coordinate
  std::vector<Xform<T>> X_TB;      // pose of every evaluated body in the thorax (= ground)
  // Wrap-object frames, per wrap object of the file (eval_wrap_frames):
  // X_TW and its inverse X_WT, as values, and in T for the wraps taken
  // (filled on first use, have_T).
  std::vector<Xform<double>> X_TW_value, X_WT_value;
  mutable std::vector<Xform<T>> X_TW, X_WT;
  mutable std::vector<char> have_T;
  std::vector<char> wrap_done;     // scratch of eval_wrap_frames
  // Scratch of muscle_length (one muscle at a time): the current path and
  // the active path points.
  mutable std::vector<PathNode<T>> path;
  mutable std::vector<char> active;
};

}  // namespace holz
}  // namespace fesarm
