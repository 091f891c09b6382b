#include "imupos/dds/guarded_type.hpp"

namespace imupos::dds {

std::atomic<std::uint64_t>& MalformedMessages() noexcept {
  static std::atomic<std::uint64_t> count{0};
  return count;
}

bool& LastDeserializeFailed() noexcept {
  thread_local bool failed = false;
  return failed;
}

}  // namespace imupos::dds
