// Fuzzes the scene reader (Scene::parse) and the signed distances of an accepted scene.
#include <cmath>

#include "fuzz_support.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace reachcast;
  fuzz::run([&] {
    const Scene scene = Scene::parse(fuzz::text_of(data, size), "fuzz.json");
    fuzz::require(scene.obstacles().size() <= std::size_t(kMaxObstacles), "too many obstacles");
    for (const Vector3& p : {Vector3(0, 0, 0), Vector3(2.0, 1.5, 0.8), Vector3(-50, 20, 3)}) {
      int nearest = -1;
      const double d = scene.signed_distance(p, -1, &nearest);
      fuzz::require(scene.empty() ? nearest == -1 : std::isfinite(d) && nearest >= 0,
                    "a non-finite distance");
    }
  });
  return 0;
}
