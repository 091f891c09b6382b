// What the fuzz targets share: a property check that stops the run like a crash, so that libFuzzer
// saves the input, and the input as text.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

// A property the target holds for every input; when it fails the input is a finding: the message
// is printed and the process aborts (libFuzzer writes the input to its crash-* artifact).
#define IMUPOS_FUZZ_CHECK(condition, ...)                                                     \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "imupos fuzz: %s:%d: property failed: %s\n  ", __FILE__, __LINE__, \
                   #condition);                                                               \
      std::fprintf(stderr, __VA_ARGS__);                                                      \
      std::fprintf(stderr, "\n");                                                             \
      std::abort();                                                                           \
    }                                                                                         \
  } while (false)

namespace imupos::fuzz {

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace imupos::fuzz
