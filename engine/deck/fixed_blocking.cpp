#include "deck/fixed_blocking.hpp"

#include <Eigen/Core>
#include <mutex>

namespace bridgemc::internal {

void PinEigenBlocking() {
  // Set again if anything changed them since (Eigen::setCpuCacheSizes is global); under the
  // mutex two threads that build their first decks at once do not both write.
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  if (Eigen::l1CacheSize() != kEigenL1Bytes || Eigen::l2CacheSize() != kEigenL2Bytes ||
      Eigen::l3CacheSize() != kEigenL3Bytes)
    Eigen::setCpuCacheSizes(kEigenL1Bytes, kEigenL2Bytes, kEigenL3Bytes);
}

}  // namespace bridgemc::internal
