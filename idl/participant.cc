#include "idl/participant.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "idl/convert.h"
#include "idl/endpoint_util.h"
#include "idl/qos.h"
#include "idl/receiver_filter.h"
#include "idl/security.h"
#include "otaformTypeObject.h"

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;

namespace {

constexpr int kMaxSwarm = 65535;  // ids travel as uint16

std::string joined(const std::vector<std::string>& list) {
  std::string text;
  for (const auto& entry : list) text += (text.empty() ? "" : ",") + entry;
  return text;
}

/// $ROS_DISCOVERY_SERVER, which Fast DDS would apply behind otaform's back to every participant
/// with simple discovery: it becomes options.discovery_servers (logged once per process), or
/// is refused when the options say otherwise. Then it is unset, so that Fast DDS never reads it.
void adopt_ros_discovery_server(ParticipantOptions& options) {
  const auto servers = ros_discovery_server_from_env();
  if (!servers) return;
  const std::string value = std::getenv("ROS_DISCOVERY_SERVER");
  const bool peers = !options.peers->empty();
  const bool other_servers = options.discovery_servers && *options.discovery_servers != *servers;
  if (peers || other_servers || !options.serve_discovery.empty()) {
    throw std::invalid_argument(
        "ROS_DISCOVERY_SERVER = '" + value + "' with " +
        (peers           ? "peers " + joined(*options.peers)
         : other_servers ? "discovery servers " + joined(*options.discovery_servers)
                         : "a discovery server served here (" + options.serve_discovery + ")") +
        ", expected one discovery setting: unset ROS_DISCOVERY_SERVER or drop the option");
  }
  static std::once_flag logged;
  std::call_once(logged, [&] {
    spdlog::info("discovery: ROS_DISCOVERY_SERVER={} -> discovery server client of {}", value,
                 joined(*servers));
  });
  options.discovery_servers = servers;
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

ParticipantOptions resolved(ParticipantOptions options) {
  if (options.name.empty()) {
    throw std::invalid_argument("ParticipantOptions.name is empty, expected a unique name");
  }
  if (options.swarm_size < 1 || options.swarm_size > kMaxSwarm) {
    throw std::invalid_argument(
        "ParticipantOptions.swarm_size = " + std::to_string(options.swarm_size) +
        ", expected 1 <= n <= " + std::to_string(kMaxSwarm));
  }
  if (!options.domain) options.domain = domain_from_env().value_or(0);
  if (*options.domain < 0 || *options.domain > kMaxDomain) {
    throw std::invalid_argument("ParticipantOptions.domain = " + std::to_string(*options.domain) +
                                ", expected 0 <= domain <= " + std::to_string(kMaxDomain));
  }
  if (!options.deployment) {
    options.deployment = derived_deployment_id(options.scenario_hash, *options.domain);
  }
  if (!options.transport) options.transport = transport_from_env();
  if (!options.security_dir) options.security_dir = security_dir_from_env();
  if (options.security_identity.empty()) options.security_identity = options.name;
  if (!options.peers) {
    options.peers =
        *options.transport == Transport::kUdp ? peers_from_env() : std::vector<std::string>{};
  }
  adopt_ros_discovery_server(options);
  return options;
}

template <class T>
T* require(T* entity, const std::string& what) {
  if (entity == nullptr) throw std::runtime_error("Fast DDS could not create " + what);
  return entity;
}

/// The latest Status per process name, fed by a Status reader.
struct StatusBoard {
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::string, StatusMsg> latest;

  void update(const StatusMsg& status) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      latest[status.name] = status;
    }
    changed.notify_all();
  }
};

std::string hex_of(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text;
  for (const auto octet : prefix.value) {
    text += kDigits[octet >> 4];
    text += kDigits[octet & 0xf];
  }
  return text;
}

std::string this_host() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) return "";
  return host.data();
}

/// The other otaform participants on the domain, fed by participant discovery (their user_data).
/// Every deployment other than this one is logged once: its samples never reach this one (other
/// partition), but a user who meant to run alone on the domain wants to know. Under DDS Security
/// a participant counts only once it has authenticated: anyone can announce anything in
/// discovery (participant announcements are not protected), and a stranger claiming to be an
/// older agent-1 or another deployment's orchestrator must not make ours step back or refuse.
class PeerBoard : public dds::DomainParticipantListener {
 public:
  PeerBoard(PeerIdentity self, int domain, bool secure)
      : self_(std::move(self)), domain_(domain), secure_(secure) {}

  /// The participant's own guid, known once Fast DDS has made it (discovery may be under way).
  void set_guid(const std::string& guid) {
    std::lock_guard<std::mutex> lock(mutex_);
    self_.guid = guid;
  }

  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string guid = hex_of(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      const auto same = [&](const PeerIdentity& p) { return p.guid == guid; };
      peers_.erase(std::remove_if(peers_.begin(), peers_.end(), same), peers_.end());
      announced_.erase(std::remove_if(announced_.begin(), announced_.end(), same),
                       announced_.end());
      authenticated_.erase(guid);
      return;
    }
    if (info.status != Status::DISCOVERED_PARTICIPANT &&
        info.status != Status::CHANGED_QOS_PARTICIPANT) {
      return;
    }
    auto peer = decode_identity(info.info.m_userData.dataVec());
    if (!peer) {  // not an otaform participant: nothing of ours matches it but ROS 2 topics
      spdlog::debug("dds: participant {} ('{}') on domain {} is not otaform's", guid,
                    info.info.m_participantName.to_string(), domain_);
      return;
    }
    peer->guid = guid;
    if (auto known = find(peers_, guid); known != peers_.end()) {
      *known = *peer;
      return;
    }
    if (secure_ && authenticated_.count(guid) == 0) {  // admitted once it authenticates
      if (auto known = find(announced_, guid); known != announced_.end()) {
        *known = *peer;
      } else {
        announced_.push_back(*peer);
      }
      return;
    }
    admit(*peer);
  }

  void onParticipantAuthentication(
      dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    if (info.status != Status::AUTHORIZED_PARTICIPANT) return;
    const std::string guid = hex_of(info.guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    authenticated_.insert(guid);
    if (auto known = find(announced_, guid); known != announced_.end()) {
      const PeerIdentity peer = *known;
      announced_.erase(known);
      admit(peer);
    }
  }

  std::vector<PeerIdentity> peers() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return peers_;
  }
  std::vector<PeerIdentity> foreign() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return foreign_;
  }
  std::uint64_t foreign_participants() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return foreign_participants_;
  }
  bool older_namesake_seen() const { return older_namesake_seen_.load(); }

 private:
  static std::vector<PeerIdentity>::iterator find(std::vector<PeerIdentity>& list,
                                                  const std::string& guid) {
    return std::find_if(list.begin(), list.end(),
                        [&](const PeerIdentity& p) { return p.guid == guid; });
  }

  /// A participant that counts (mutex_ held): listed, and logged when it matters.
  void admit(const PeerIdentity& peer) {
    peers_.push_back(peer);
    if (peer.deployment == self_.deployment) {
      if (!namesake_of(peer, self_)) return;
      if (joined_before(peer, self_)) {
        older_namesake_seen_.store(true);
      } else {
        spdlog::warn(
            "dds: {} joined deployment {} on domain {} under this process's name, after "
            "it: the later one must step back",
            describe(peer), deployment_id_hex(self_.deployment), domain_);
      }
      return;
    }
    // An inject client's scout has an id of its own (it looks for the deployment to talk to):
    // a passer-by, not another deployment on the domain.
    if (peer.role == kRoleInject) return;
    ++foreign_participants_;
    const bool fresh = std::none_of(foreign_.begin(), foreign_.end(), [&](const PeerIdentity& p) {
      return p.deployment == peer.deployment;
    });
    if (!fresh) return;
    foreign_.push_back(peer);
    spdlog::info(
        "dds: ignoring deployment {} on domain {} (first seen: {}, pid {} on host {}, "
        "scenario hash {}): its samples do not reach deployment {}",
        deployment_id_hex(peer.deployment), domain_, peer.name, peer.pid, peer.host,
        peer.scenario_hash, deployment_id_hex(self_.deployment));
  }

  PeerIdentity self_;
  const int domain_;
  const bool secure_;
  mutable std::mutex mutex_;
  std::vector<PeerIdentity> peers_;      // present now and counted, in discovery order
  std::vector<PeerIdentity> announced_;  // secure: discovered, not (yet) authenticated
  std::set<std::string> authenticated_;  // secure: guids that authenticated
  std::vector<PeerIdentity> foreign_;    // the first seen of each other deployment
  std::uint64_t foreign_participants_ = 0;
  std::atomic<bool> older_namesake_seen_{false};
};

}  // namespace

struct Participant::Impl {
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  /// Runs also when the Participant constructor throws half-way. Deleting the readers stops
  /// their listeners; only then are the listeners (endpoints, destroyed after this body) freed.
  ~Impl() {
    if (participant == nullptr) return;
    leave_readers();
    if (participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
      spdlog::warn("dds: could not delete every entity of participant '{}'", options.name);
    }
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }

  /// Before the writers are deleted, they leave every reader: the publisher moves to a partition
  /// of its own, so each writer unmatches its readers on the spot (EDP re-pairs it; 2 ms here)
  /// and, with no reader left, its periodic heartbeat is cancelled. In Fast DDS 2.9 a periodic
  /// heartbeat that runs while a writer releases its history (RTPSWriter::deinit releases the
  /// changes one at a time, each under the writer's lock) builds the GAPs of the history's holes
  /// from changes already released, and never ends: gdb on a 250-agent process of a 10 000-agent
  /// deployment that its teardown guard then ended showed the main thread in release_change and
  /// the event thread in add_gaps_for_holes_in_history_ -> RTPSGapBuilder::add, holding the lock.
  /// (Putting the heartbeat off by set_qos does not do it: 2.9 answers OK and keeps the period.)
  /// Under DDS Security the grant names the publisher's partitions: it stays where it is.
  void leave_readers() {
    if (publisher == nullptr || (options.security_dir && !options.security_dir->empty())) return;
    dds::PublisherQos qos = publisher->get_qos();
    qos.partition().clear();
    qos.partition().push_back(("otaform-leaving-" + self.guid).c_str());
    if (publisher->set_qos(qos) != ReturnCode_t::RETCODE_OK) {
      spdlog::debug("dds: the writers of '{}' could not leave their readers", options.name);
      return;
    }
    std::vector<dds::DataWriter*> writers;
    if (!publisher->get_datawriters(writers)) return;
    const auto matched = [&writers] {
      return std::any_of(writers.begin(), writers.end(), [](dds::DataWriter* w) {
        dds::PublicationMatchedStatus status;
        return w->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
               status.current_count > 0;
      });
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    while (matched() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  /// Why Fast DDS may have refused an endpoint: under DDS Security, a topic outside the grant.
  std::string security_hint() const {
    if (!options.security_dir || options.security_dir->empty()) return "";
    return " (DDS Security: is the topic in the grant of '" + options.security_identity + "' in " +
           *options.security_dir + "/permissions.xml?)";
  }

  ParticipantOptions options;
  PeerIdentity self;
  std::unique_ptr<PeerBoard> peer_board;  // the participant's listener: outlives it
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Subscriber*> identity_subscribers;  // ReaderOptions.from_identity
  std::array<dds::Topic*, kTopicCount> topics{};
  TrafficCounter traffic;
  std::mutex mutex;                              // guards endpoints and filtered_topics
  std::vector<std::shared_ptr<void>> endpoints;  // Writer<Msg> / Reader<Msg>, type-erased
  std::array<std::vector<dds::DataReader*>, kTopicCount> readers;  // by topic, for matches
  int filtered_topics = 0;
  std::once_flag status_once;  // creates status_writer
  Writer<StatusMsg>* status_writer = nullptr;
  std::once_flag board_once;  // creates the Status reader feeding board
  StatusBoard board;

  template <class Msg>
  void register_topic() {
    dds::TypeSupport type(new typename WireTraits<Msg>::PubSub());
    if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("Fast DDS could not register type " + type.get_type_name());
    }
    const std::string name(topic_name(Msg::kTopic));
    topics[topic_index(Msg::kTopic)] =
        require(participant->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT),
                "topic " + name);
  }

  /// The topic a reader subscribes to: the topic itself or a per-receiver filtered view of it.
  dds::TopicDescription* reader_topic(Topic topic, const ReaderOptions& filter) {
    dds::Topic* related = topics[topic_index(topic)];
    if (filter.agent_ticks) {
      if (topic != Topic::kTick || filter.receiver || filter.receivers) {
        throw std::invalid_argument("ReaderOptions.agent_ticks set on " +
                                    std::string(topic_name(topic)) +
                                    (topic == Topic::kTick ? " with a receiver filter" : "") +
                                    ", expected only on the tick topic, alone");
      }
      const std::string name =
          std::string(topic_name(topic)) + "/agents/" + std::to_string(filtered_topics++);
      return require(participant->create_contentfilteredtopic(
                         name, related, kAgentTickFilterExpression, {}, kReceiverFilterClass),
                     "content-filtered topic " + name);
    }
    if (!filter.receiver && !filter.receivers) return related;
    const char* option = filter.receiver ? "ReaderOptions.receiver" : "ReaderOptions.receivers";
    if (topic != Topic::kAggregate && topic != Topic::kLink) {
      throw std::invalid_argument(std::string(option) + " set on " +
                                  std::string(topic_name(topic)) +
                                  ", expected only on the aggregate and link topics");
    }
    if (filter.receiver && filter.receivers) {
      throw std::invalid_argument(
          "ReaderOptions.receiver and ReaderOptions.receivers both set, expected one of them");
    }
    std::vector<std::string> ids;
    const char* expression = kReceiverFilterExpression;
    if (filter.receiver) {
      ids = {std::to_string(*filter.receiver)};
    } else {
      ids = {std::to_string(filter.receivers->first), std::to_string(filter.receivers->second)};
      expression = kReceiverRangeFilterExpression;
    }
    std::string name = std::string(topic_name(topic)) + "/receiver_" + ids.front();
    if (ids.size() > 1) name += "-" + ids.back();
    name += "/" + std::to_string(filtered_topics++);
    // Our filter class, not DDSSQL: see receiver_filter.h.
    return require(participant->create_contentfilteredtopic(name, related, expression, ids,
                                                            kReceiverFilterClass),
                   "content-filtered topic " + name);
  }
};

Participant::Participant(ParticipantOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = resolved(std::move(options));
  const DdsLog dds_log = dds_log_from_env();
  if (dds_log != DdsLog::kError) {
    // Fast DDS's log on stderr, every kind of entry: stdout stays the process's own (otaform
    // inject --json writes its answer there).
    static std::once_flag to_stderr;
    std::call_once(to_stderr, [] {
      auto consumer = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
      consumer->stderr_threshold(eprosima::fastdds::dds::Log::Kind::Info);
      eprosima::fastdds::dds::Log::ClearConsumers();
      eprosima::fastdds::dds::Log::RegisterConsumer(std::move(consumer));
    });
  }
  switch (dds_log) {  // process-wide in Fast DDS: the latest participant's says
    case DdsLog::kError:
      eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Error);
      break;
    case DdsLog::kWarning:
      eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Warning);
      break;
    case DdsLog::kInfo:
      eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Info);
      break;
  }
  // Type objects let the participant parse content filters on these types.
  registerotaformTypes();
  const bool secure = !d.options.security_dir->empty();
  const std::string where =
      "the DDS participant '" + d.options.name + "' on domain " +
      std::to_string(*d.options.domain) + " (transport " + transport_name(*d.options.transport) +
      (secure ? ", DDS Security as '" + d.options.security_identity + "'" : std::string()) + ")";
  dds::DomainParticipantQos qos = participant_qos(d.options, default_participant_qos());
  if (secure) apply_security(*d.options.security_dir, d.options.security_identity, qos);
  const DeploymentId deployment = *d.options.deployment;
  d.self.deployment = deployment;
  d.self.name = d.options.name;
  d.self.role = d.options.role;
  d.self.pid = static_cast<std::uint32_t>(::getpid());
  d.self.host = this_host();
  d.self.scenario_hash = d.options.scenario_hash;
  d.self.agents = d.options.agents;
  d.self.joined_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
  qos.user_data().data_vec(encode_identity(d.self));
  d.peer_board = std::make_unique<PeerBoard>(d.self, *d.options.domain, secure);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const auto domain_id = static_cast<dds::DomainId_t>(*d.options.domain);
  if (d.options.fresh_participant_id && uses_shared_memory(*d.options.transport)) {
    // An id another process may take between the look and the creation: then the next one.
    for (auto id = unused_shm_participant_id(*d.options.domain, 0); id && !d.participant;
         id = unused_shm_participant_id(*d.options.domain, *id + 1)) {
      qos.wire_protocol().participant_id = *id;
      d.participant =
          factory->create_participant(domain_id, qos, d.peer_board.get(), dds::StatusMask::none());
    }
    qos.wire_protocol().participant_id = -1;  // none left: Fast DDS's choice
    if (d.participant == nullptr) {
      spdlog::warn(
          "dds: every shared-memory participant id of DDS domain {} (0..{}) has port files in "
          "/dev/shm, held by the processes that reached their earlier holders: this participant "
          "takes Fast DDS's choice, which they may never reach (a late joiner over shm, e.g. an "
          "inject, joins again when not matched; deployments with many late joiners: transport "
          "udp_loopback, docs/limits.md)",
          *d.options.domain, kMaxParticipantId);
    }
  }
  if (d.participant == nullptr) {
    d.participant = require(
        factory->create_participant(domain_id, qos, d.peer_board.get(), dds::StatusMask::none()),
        where);
  }
  if (!d.options.serve_discovery.empty()) {
    spdlog::info("discovery: the discovery server (id 0), listening on {}",
                 d.options.serve_discovery);
  } else if (d.options.discovery_servers && !d.options.discovery_servers->empty()) {
    spdlog::info("discovery: a discovery-server client of {}",
                 joined(*d.options.discovery_servers));
  }
  d.self.guid = hex_of(d.participant->guid().guidPrefix);
  d.peer_board->set_guid(d.self.guid);
  // Every endpoint is in its deployment's partition: another deployment's never match. Under
  // security every publisher writes in the partition of its identity within it (its grant allows
  // no other), and readers read every identity's but those that ask for one identity's.
  // A profile's partitions would put the endpoints beside other deployments': replaced.
  dds::PublisherQos publisher_qos = d.participant->get_default_publisher_qos();
  dds::SubscriberQos subscriber_qos = d.participant->get_default_subscriber_qos();
  publisher_qos.partition().clear();
  subscriber_qos.partition().clear();
  if (secure) {
    publisher_qos.partition().push_back(
        deployment_partition(deployment, d.options.security_identity).c_str());
    subscriber_qos.partition().push_back(deployment_partition(deployment, "*").c_str());
  } else {
    publisher_qos.partition().push_back(deployment_partition(deployment).c_str());
    subscriber_qos.partition().push_back(deployment_partition(deployment).c_str());
  }
  d.publisher = require(d.participant->create_publisher(publisher_qos), "publisher");
  d.subscriber = require(d.participant->create_subscriber(subscriber_qos), "subscriber");
  if (d.participant->register_content_filter_factory(
          kReceiverFilterClass, &ReceiverFilterFactory::instance()) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS could not register the content filter " +
                             std::string(kReceiverFilterClass));
  }
#define OTAFORM_REGISTER_TOPIC(Msg, Wire, topic, name) d.register_topic<Msg>();
  OTAFORM_MESSAGE_TYPES(OTAFORM_REGISTER_TOPIC)
#undef OTAFORM_REGISTER_TOPIC
  spdlog::debug("dds: joined as {}", where);
}

Participant::~Participant() = default;

template <class Msg>
Writer<Msg>& Participant::create_writer() {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  const int n = d.options.swarm_size;
  dds::DataWriter* writer =
      require(d.publisher->create_datawriter(d.topics[topic_index(Msg::kTopic)],
                                             writer_qos(Msg::kTopic, n, *d.options.transport,
                                                        d.publisher->get_default_datawriter_qos())),
              "a writer on " + std::string(topic_name(Msg::kTopic)) + d.security_hint());
  auto endpoint = std::make_shared<Writer<Msg>>(writer, d.traffic);
  d.endpoints.push_back(endpoint);
  return *endpoint;
}

template <class Msg>
Reader<Msg>& Participant::create_reader(typename Reader<Msg>::Callback on_sample,
                                        ReaderOptions options) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  const int n = d.options.swarm_size;
  dds::TopicDescription* topic = d.reader_topic(Msg::kTopic, options);
  dds::Subscriber* subscriber = d.subscriber;
  if (options.from_identity && !d.options.security_dir->empty()) {
    dds::Subscriber*& own = d.identity_subscribers[*options.from_identity];
    if (own == nullptr) {
      dds::SubscriberQos qos = d.participant->get_default_subscriber_qos();
      qos.partition().clear();
      qos.partition().push_back(
          deployment_partition(*d.options.deployment, *options.from_identity).c_str());
      own = require(d.participant->create_subscriber(qos),
                    "a subscriber for partition " + *options.from_identity);
    }
    subscriber = own;
  }
  auto endpoint = std::make_shared<Reader<Msg>>(std::move(on_sample), d.traffic);
  dds::DataReader* reader =
      require(subscriber->create_datareader(topic,
                                            reader_qos(Msg::kTopic, n, *d.options.transport,
                                                       subscriber->get_default_datareader_qos()),
                                            endpoint->listener()),
              "a reader on " + std::string(topic_name(Msg::kTopic)) + d.security_hint());
  endpoint->attach(reader);
  d.endpoints.push_back(endpoint);
  d.readers[topic_index(Msg::kTopic)].push_back(reader);
  return *endpoint;
}

int Participant::matched_writers(Topic topic) const {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  int matched = 0;
  for (const dds::DataReader* reader : d.readers[topic_index(topic)]) {
    matched += detail::matched_writers(*reader);
  }
  return matched;
}

void Participant::watch_statuses() {
  Impl& d = *impl_;
  std::call_once(d.board_once, [this, &d] {
    create_reader<StatusMsg>([&board = d.board](const StatusMsg& s) { board.update(s); });
  });
}

std::size_t Participant::await_acknowledgments(std::chrono::milliseconds budget) {
  std::vector<dds::DataWriter*> writers;
  if (impl_->publisher == nullptr || !impl_->publisher->get_datawriters(writers)) return 0;
  const auto deadline = std::chrono::steady_clock::now() + budget;
  std::size_t waiting = 0;
  for (dds::DataWriter* writer : writers) {
    if (writer->get_qos().reliability().kind != dds::RELIABLE_RELIABILITY_QOS) continue;
    const auto left =
        std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                  deadline - std::chrono::steady_clock::now()));
    const eprosima::fastrtps::Duration_t wait(
        static_cast<std::int32_t>(left.count() / 1'000'000'000),
        static_cast<std::uint32_t>(left.count() % 1'000'000'000));
    if (writer->wait_for_acknowledgments(wait) != ReturnCode_t::RETCODE_OK) ++waiting;
  }
  if (waiting > 0) {
    spdlog::info("dds: {} of {} writers of '{}' still unacknowledged after {} ms: leaving anyway",
                 waiting, writers.size(), impl_->options.name, budget.count());
  }
  return waiting;
}

bool Participant::publish_status(const std::string& state, const std::string& detail) {
  return publish_status_as(impl_->options.name, impl_->options.id, state, detail);
}

bool Participant::publish_status_as(const std::string& name, int id, const std::string& state,
                                    const std::string& detail) {
  Impl& d = *impl_;
  std::call_once(d.status_once, [this, &d] { d.status_writer = &create_writer<StatusMsg>(); });
  StatusMsg status;
  status.name = name;
  status.role = d.options.role;
  status.id = id;
  status.scenario_hash = d.options.scenario_hash;
  status.pid = static_cast<std::uint32_t>(::getpid());
  status.state = state;
  status.detail = detail;
  return d.status_writer->write(status);
}

std::vector<std::string> Participant::wait_for_statuses(
    const std::vector<std::string>& expected, std::chrono::milliseconds timeout,
    const std::function<bool(const StatusMsg&)>& accept) {
  watch_statuses();
  StatusBoard& board = impl_->board;
  auto missing = [&] {
    std::vector<std::string> names;
    for (const std::string& name : expected) {
      auto it = board.latest.find(name);
      if (it == board.latest.end() || (accept && !accept(it->second))) names.push_back(name);
    }
    return names;
  };
  std::unique_lock<std::mutex> lock(board.mutex);
  board.changed.wait_for(lock, timeout, [&] { return missing().empty(); });
  return missing();
}

std::map<std::string, StatusMsg> Participant::statuses() {
  watch_statuses();
  StatusBoard& board = impl_->board;
  std::lock_guard<std::mutex> lock(board.mutex);
  return board.latest;
}

const PeerIdentity& Participant::identity() const { return impl_->self; }
std::vector<PeerIdentity> Participant::peers() const { return impl_->peer_board->peers(); }
std::vector<PeerIdentity> Participant::foreign_deployments() const {
  return impl_->peer_board->foreign();
}
std::uint64_t Participant::foreign_participants() const {
  return impl_->peer_board->foreign_participants();
}
bool Participant::older_namesake_seen() const { return impl_->peer_board->older_namesake_seen(); }
const TrafficCounter& Participant::traffic() const { return impl_->traffic; }
const ParticipantOptions& Participant::options() const { return impl_->options; }
int Participant::domain() const { return *impl_->options.domain; }
Transport Participant::transport() const { return *impl_->options.transport; }
DeploymentId Participant::deployment() const { return *impl_->options.deployment; }
bool Participant::secure() const { return !impl_->options.security_dir->empty(); }
dds::DomainParticipant* Participant::dds_participant() const { return impl_->participant; }

#define OTAFORM_IDL_INSTANTIATE(Msg, Wire, topic, name)    \
  template Writer<Msg>& Participant::create_writer<Msg>(); \
  template Reader<Msg>& Participant::create_reader<Msg>(Reader<Msg>::Callback, ReaderOptions);
OTAFORM_MESSAGE_TYPES(OTAFORM_IDL_INSTANTIATE)
#undef OTAFORM_IDL_INSTANTIATE

}  // namespace otaform::idl
