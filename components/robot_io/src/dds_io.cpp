#include "vantage/robot_io/dds_io.hpp"

#include "vantage/robot_io/robot_io_config.hpp"

namespace vantage::robot_io {

RobotIoParticipant::RobotIoParticipant(int domain_id)
    : domain_id_(domain_id), participant_(telemetry::create_participant(domain_id, "robot io")) {}

dds_entity_t RobotIoParticipant::make_topic(const std::string& ros_name,
                                            const dds_topic_descriptor_t& type) {
  const std::string name = dds_topic_name(ros_name);
  const dds_entity_t t =
      dds_create_topic(participant_.get(), &type, name.c_str(), nullptr, nullptr);
  if (t < 0) telemetry::throw_start_error("robot io", domain_id_, "dds_create_topic " + name, t);
  return t;
}

namespace {
dds_qos_t* qos_for(Delivery delivery, int depth) {
  dds_qos_t* qos = dds_create_qos();
  if (delivery == Delivery::kReliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}
}  // namespace

dds_entity_t RobotIoParticipant::make_writer(const std::string& ros_name,
                                             const dds_topic_descriptor_t& type,
                                             Delivery delivery) {
  const dds_entity_t topic = make_topic(ros_name, type);
  dds_qos_t* qos = qos_for(delivery, 1);
  const dds_entity_t w = dds_create_writer(participant_.get(), topic, qos, nullptr);
  dds_delete_qos(qos);
  if (w < 0)
    telemetry::throw_start_error("robot io", domain_id_,
                                 "dds_create_writer " + dds_topic_name(ros_name), w);
  return w;
}

dds_entity_t RobotIoParticipant::make_reader(const std::string& ros_name,
                                             const dds_topic_descriptor_t& type, Delivery delivery,
                                             int depth) {
  const dds_entity_t topic = make_topic(ros_name, type);
  dds_qos_t* qos = qos_for(delivery, depth);
  const dds_entity_t r = dds_create_reader(participant_.get(), topic, qos, nullptr);
  dds_delete_qos(qos);
  if (r < 0)
    telemetry::throw_start_error("robot io", domain_id_,
                                 "dds_create_reader " + dds_topic_name(ros_name), r);
  return r;
}

}  // namespace vantage::robot_io
