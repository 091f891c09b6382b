// For the DDS benchmarks: waiting until a probe's writer and reader have both matched the target
// (the service or the relay) before the first reading is sent.
#pragma once

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <functional>

#include "proc.hpp"

namespace imupos::bench {

// True once writer and reader each have a match (and `also` holds), false after timeout.
inline bool WaitMatched(
    eprosima::fastdds::dds::DataWriter* writer, eprosima::fastdds::dds::DataReader* reader,
    std::chrono::milliseconds timeout, const std::function<bool()>& also = [] { return true; }) {
  return WaitUntil(
      [&] {
        eprosima::fastdds::dds::PublicationMatchedStatus pub;
        eprosima::fastdds::dds::SubscriptionMatchedStatus sub;
        writer->get_publication_matched_status(pub);
        reader->get_subscription_matched_status(sub);
        return pub.current_count > 0 && sub.current_count > 0 && also();
      },
      timeout);
}

}  // namespace imupos::bench
