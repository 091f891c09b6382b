#include "imupos/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fstream>

#include "imupos/dds/interfaces.hpp"

namespace imupos::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string DefaultQosFile() {
  const std::string source = IMUPOS_QOS_FILE_SOURCE;
  if (std::ifstream(source).good()) return source;
  return IMUPOS_QOS_FILE_INSTALLED;
}

void LoadQosProfiles(const std::string& path) {
  if (!std::ifstream(path).good()) {
    throw DdsError("QoS profile file " + path + ": cannot be opened");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // The environment's profiles first (FASTRTPS_DEFAULT_PROFILES_FILE), then ours over them.
  factory->load_profiles();
  if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("QoS profile file " + path + ": not a valid Fast DDS XML profile file");
  }
  // A missing writer or reader profile is reported when the entity is made (MakeWriter and
  // MakeReader name the profile).
}

std::string ParticipantProfileName(const std::string& dds_profile) {
  return kParticipantProfilePrefix + dds_profile;
}

namespace {

// Throws DdsError listing problems under heading ("DDS Security"), when there are any.
void ThrowIfAny(const char* heading, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string message = std::string(heading) + ":";
  for (const std::string& problem : problems)
    message += (problems.size() > 1 ? "\n  " : " ") + problem;
  throw DdsError(message);
}

}  // namespace

Participant::Participant(int domain_id, const std::string& dds_profile, const std::string& name,
                         const SecurityFiles& security, const std::vector<std::string>& interfaces,
                         fdds::DomainParticipantListener* listener) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // The participant profile of the loaded file, by name: Fast DDS makes a profile marked
  // is_default_profile the default only when it comes from load_profiles() (the environment's
  // file), not from load_XML_profiles_file(), so get_default_participant_qos() would silently
  // give the built-in defaults (512 KiB shared memory, every interface).
  const std::string profile = ParticipantProfileName(dds_profile);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("DDS profile " + dds_profile + ": no participant profile " + profile +
                   " in the loaded XML profiles");
  }
  qos.name(name);
  if (!interfaces.empty()) {
    ThrowIfAny("DDS interfaces",
               CheckInterfaceAllowList(interfaces, dds_profile, qos, HostIpv4Addresses()));
    ApplyInterfaceAllowList(interfaces, &qos);
  }
  if (security.enabled) {
    ThrowIfAny("DDS Security", CheckSecurityFiles(security));
    ThrowIfAny("DDS Security", VerifySecurityFiles(security));
    AddSecurityProperties(security, &qos);
    secured_ = true;
  }
  // Discovery is told to the listener whatever the mask; the mask none leaves every data and
  // status callback to the readers' and writers' own listeners.
  participant_ = factory->create_participant(domain_id, qos, listener, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create the DDS participant on domain " + std::to_string(domain_id) +
                   (security.enabled ? " with DDS Security (permissions " + security.permissions +
                                           ", governance " + security.governance +
                                           "): Fast DDS refused the documents' contents"
                                     : std::string()));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create the DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::MakeTopic(const std::string& topic_name, fdds::TopicDataType* type) {
  fdds::TypeSupport support(type);
  const std::string type_name = support.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register the DDS type " + type_name);
    }
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create the DDS topic " + topic_name);
  return topic;
}

fdds::DataWriterQos Participant::WriterQos(const std::string& profile) const {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("QoS profile " + profile + " not found in the loaded XML profiles");
  }
  return qos;
}

fdds::DataReaderQos Participant::ReaderQos(const std::string& profile) const {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("QoS profile " + profile + " not found in the loaded XML profiles");
  }
  return qos;
}

fdds::DataWriter* Participant::MakeWriter(fdds::Topic* topic, const std::string& profile,
                                          fdds::DataWriterListener* listener,
                                          const fdds::StatusMask& mask) {
  return MakeWriterWithQos(topic, WriterQos(profile), profile, listener, mask);
}

fdds::DataWriter* Participant::MakeWriterWithQos(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                                                 const std::string& profile,
                                                 fdds::DataWriterListener* listener,
                                                 const fdds::StatusMask& mask,
                                                 fdds::Publisher* publisher) {
  if (publisher == nullptr) publisher = publisher_;
  fdds::DataWriter* writer = publisher->create_datawriter(topic, qos, listener, mask);
  if (writer == nullptr) {
    throw DdsError("cannot create the DDS writer of " + topic->get_name() + " with QoS profile " +
                   profile +
                   (secured_ ? " (not granted by this participant's DDS Security "
                               "permissions, or inconsistent QoS)"
                             : " (inconsistent QoS?)"));
  }
  return writer;
}

fdds::DataReader* Participant::MakeReader(fdds::TopicDescription* topic, const std::string& profile,
                                          fdds::DataReaderListener* listener,
                                          const fdds::StatusMask& mask,
                                          fdds::Subscriber* subscriber) {
  if (subscriber == nullptr) subscriber = subscriber_;
  fdds::DataReader* reader =
      subscriber->create_datareader(topic, ReaderQos(profile), listener, mask);
  if (reader == nullptr) {
    throw DdsError("cannot create the DDS reader of " + topic->get_name() + " with QoS profile " +
                   profile +
                   (secured_ ? " (not granted by this participant's DDS Security "
                               "permissions, or inconsistent QoS)"
                             : " (inconsistent QoS?)"));
  }
  return reader;
}

namespace {

// "a, b" of the partitions, "" shown as <none>.
std::string PartitionsText(const std::vector<std::string>& partitions) {
  std::string text;
  for (const std::string& p : partitions) {
    if (!text.empty()) text += ", ";
    text += p.empty() ? "<none>" : p;
  }
  return text;
}

}  // namespace

fdds::Publisher* Participant::MakePublisher(const std::vector<std::string>& partitions) {
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  for (const std::string& p : partitions) qos.partition().push_back(p.c_str());
  fdds::Publisher* publisher = participant_->create_publisher(qos);
  if (publisher == nullptr) {
    throw DdsError("cannot create a DDS publisher in partitions " + PartitionsText(partitions));
  }
  return publisher;
}

fdds::Subscriber* Participant::MakeSubscriber(const std::vector<std::string>& partitions) {
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const std::string& p : partitions) qos.partition().push_back(p.c_str());
  fdds::Subscriber* subscriber = participant_->create_subscriber(qos);
  if (subscriber == nullptr) {
    throw DdsError("cannot create a DDS subscriber in partitions " + PartitionsText(partitions));
  }
  return subscriber;
}

}  // namespace imupos::dds
