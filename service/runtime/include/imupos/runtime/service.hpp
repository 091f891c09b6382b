// The imupos service runtime (imupos::runtime, over the client library imupos::dds): subscribes
// to imupos/imu and imupos/imu_batch, runs one core::DeviceEstimator per device_id on a worker
// thread of its own, and publishes imupos/pose, imupos/bias, imupos/stillness and imupos/status.
//
// Threads: Fast DDS's receive threads run the reader listeners, which only take samples and hand
// them to a bounded, preallocated SampleQueue (full: dropped and counted). The worker thread
// owns every estimator, decides and writes the outputs, and publishes the status. Nothing is
// shared between the two but the queue and a few atomic counters.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

#include "imupos/config/config.hpp"

namespace imupos::runtime {

// A configuration that the loaded QoS profile cannot honour (e.g. more devices than the profile's
// max_instances). main() maps it to the configuration exit code.
class ConfigConflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServiceOptions {
  std::string service_id = "imupos";  // key of imupos/status
};

class Service {
 public:
  // Loads nothing: dds::LoadQosProfiles must have been called. Creates every DDS entity; throws
  // dds::DdsError (DDS set-up failed) or ConfigConflict.
  Service(const config::Config& config, const ServiceOptions& options);
  ~Service();  // Stop(), then every entity deleted
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Starts the worker thread (once).
  void Start();
  // Stops the worker after it has processed what is queued and published a last status.
  void Stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace imupos::runtime
