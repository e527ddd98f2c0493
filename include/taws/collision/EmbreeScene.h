#pragma once
// RAII ownership of an Embree device and one committed scene, shared by the
// 2-D and 3-D back ends.
#include <embree3/rtcore.h>

#include <string>

namespace taws {

class EmbreeScene {
 public:
  EmbreeScene();
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCDevice device() const { return device_; }
  RTCScene scene() const { return scene_; }
  // Attaches a geometry (taking ownership) and returns its id.
  unsigned attach(RTCGeometry geometry);
  void commit();
  // Throws Error when Embree reported a failure since the last call.
  void check(const char* what) const;

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// True when the segment org + t * dir, t in [0, 1], hits nothing in `scene`.
inline bool embree_segment_clear(RTCScene scene, float ox, float oy, float oz, float dx, float dy, float dz) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = ox;
  ray.org_y = oy;
  ray.org_z = oz;
  ray.dir_x = dx;
  ray.dir_y = dy;
  ray.dir_z = dz;
  ray.tnear = 0.0f;
  ray.tfar = 1.0f;
  ray.time = 0.0f;
  ray.mask = 0xffffffffu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(scene, &context, &ray);
  return ray.tfar >= 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace taws
