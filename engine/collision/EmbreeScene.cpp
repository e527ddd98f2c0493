#include "taws/collision/EmbreeScene.h"

#include "taws/core/Error.h"

namespace taws {

EmbreeScene::EmbreeScene() {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw Error("embree: cannot create a device");
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

unsigned EmbreeScene::attach(RTCGeometry geometry) {
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  return id;
}

void EmbreeScene::commit() {
  rtcCommitScene(scene_);
  check("scene build");
}

void EmbreeScene::check(const char* what) const {
  const RTCError err = rtcGetDeviceError(device_);
  if (err != RTC_ERROR_NONE)
    throw Error(std::string("embree: ") + what + " failed (error " + std::to_string(int(err)) + ")");
}

}  // namespace taws
