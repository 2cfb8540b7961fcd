// Loads the human model given on the command line and prints the palm of its resting posture.
#include <cstdio>

#include "reachcast/model/kinematics.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto model = reachcast::HumanModel::load(argv[1]);
  reachcast::KinematicsData fk;
  reachcast::forward_kinematics(model, model.resting_posture(), &fk);
  const auto& palm = fk.point(reachcast::Point::palm);
  std::printf("palm %.6f %.6f %.6f\n", palm.x(), palm.y(), palm.z());
  return palm.allFinite() ? 0 : 1;
}
